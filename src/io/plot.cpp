#include "src/io/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <unistd.h>

#include "src/io/output.hpp"
#include "src/io/process.hpp"

namespace pumpsim {

bool gnuplot_available() {
  static const bool available = [] {
    const ProcessResult r = run_process({"gnuplot", "--version"});
    return r.started && r.exit_code == 0;
  }();
  return available;
}

std::string gnuplot_quote(const std::string& s) {
  // A single-quoted gnuplot string: nothing inside is expanded (no backquoted command, no @macro,
  // no backslash escape); a quote is doubled. A line break would end the command: a space instead.
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) out += ' ';
    else out += c;
  }
  return out + "'";
}

static std::string quote(const std::string& s) { return gnuplot_quote(s); }

// Every k-th point of a series, so that no series has more than kMaxPlotPoints (a plot of a million
// rows is unreadable and its SVG hundreds of MB; evenly spaced rows keep the cloud's shape).
static std::size_t thinning_step(std::size_t n) {
  return n <= kMaxPlotPoints ? 1 : (n + kMaxPlotPoints - 1) / kMaxPlotPoints;
}

static std::string script_body(const PlotSpec& spec) {
  std::string s;
  s += fmt::format("set title {} noenhanced\n", quote(spec.title));
  s += fmt::format("set xlabel {} noenhanced\nset ylabel {} noenhanced\n", quote(spec.x_label),
                   quote(spec.y_label));
  s += fmt::format("set key {} box opaque noenhanced\nset grid\n", spec.key_position);
  // gnuplot's fifth default colour, yellow #f0e442, is unreadable on white: Okabe-Ito's
  // reddish purple instead (the rest of the default sequence is Okabe-Ito already).
  s += "set linetype 5 lc rgb '#cc79a7'\n";
  if (spec.log_x) s += "set logscale x\n";
  if (spec.log_y) s += "set logscale y\n";
  const auto bound = [](const std::optional<double>& v) {
    return v ? fmt::format("{}", *v) : std::string("*");
  };
  s += fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", bound(spec.x_min), bound(spec.x_max),
                   bound(spec.y_min), bound(spec.y_max));
  for (size_t i = 0; i < spec.series.size(); ++i) {
    s += fmt::format("$d{} << EOD\n", i);
    const auto& ser = spec.series[i];
    const std::size_t n = std::min(ser.x.size(), ser.y.size());
    for (size_t k = 0; k < n; k += thinning_step(n))
      s += std::isfinite(ser.x[k]) && std::isfinite(ser.y[k]) ? fmt::format("{:.10g} {:.10g}\n", ser.x[k], ser.y[k])
                                                                : std::string("\n");  // a gap: lines break here
    s += "EOD\n";
  }
  std::string plot = "plot ";
  bool first = true;
  if (spec.parity_line) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& ser : spec.series)
      for (size_t k = 0; k < std::min(ser.x.size(), ser.y.size()); ++k) {
        if (!std::isfinite(ser.x[k]) || !std::isfinite(ser.y[k])) continue;
        lo = std::min({lo, ser.x[k], ser.y[k]});
        hi = std::max({hi, ser.x[k], ser.y[k]});
      }
    if (std::isfinite(lo)) {
      s += fmt::format("$parity << EOD\n{:.10g} {:.10g}\n{:.10g} {:.10g}\nEOD\n", lo, lo, hi, hi);
      plot += "$parity with lines dt 2 lc rgb 'gray40' title 'measured = predicted'";
      first = false;
    }
  }
  for (size_t i = 0; i < spec.series.size(); ++i) {
    const auto& ser = spec.series[i];
    if (!first) plot += ", \\\n     ";
    first = false;
    std::string style = ser.style;
    if (style == "points" || style == "linespoints")
      style += fmt::format(" pt {} ps 1.2", ser.point_type);
    if (style.rfind("lines", 0) == 0) style += " lw 2";
    plot += fmt::format("$d{} with {} title {}", i, style, quote(ser.title));
  }
  if (first) plot += "NaN notitle";
  return s + plot + "\n";
}

bool render_plot(const PlotSpec& spec, const std::string& base_path) {
  const std::string body = script_body(spec);
  const std::filesystem::path base(base_path);
  const std::string name = base.filename().string();
  std::string folder = base.parent_path().string();
  if (folder.empty()) folder = ".";
  // The saved script renders an SVG next to itself when re-run by hand.
  write_file_atomic(base_path + ".gp",
                    fmt::format("set terminal svg size {},{} dynamic background rgb 'white' font 'Sans,13'\n"
                                "set output {}\n{}",
                                spec.width_px, spec.height_px, quote(name + ".svg"), body));
  if (!gnuplot_available()) {
    std::fprintf(stderr, "warning: gnuplot is not installed; wrote %s.gp but no SVG/PNG\n",
                 base_path.c_str());
    return false;
  }
  bool ok = true;
  const std::string terminals[2][2] = {
      {"svg", fmt::format("set terminal svg size {},{} background rgb 'white' font 'Sans,13'",
                          spec.width_px, spec.height_px)},
      {"png", fmt::format("set terminal pngcairo size {},{} background rgb 'white' font 'Sans,11'",
                          spec.width_px, spec.height_px)}};
  for (const auto& [ext, terminal] : terminals) {
    // gnuplot writes the image into a fresh file of this process (mkstemp: O_EXCL, never a planted
    // link), renamed into place once gnuplot has succeeded: an interrupted or failed plot never
    // leaves a half-written image under the final name. gnuplot runs in the plot's folder and
    // reads the script on its stdin: no path and no name of ours is ever parsed by a shell.
    const std::string out = base_path + "." + ext;
    TemporaryFile tmp(out);
    const std::string tmp_name = std::filesystem::path(tmp.path()).filename().string();
    ProcessOptions options;
    options.merge_stderr = true;
    options.working_directory = folder;
    options.input = fmt::format("{}\nset output {}\n{}", terminal, quote(tmp_name), body);
    const ProcessResult r = run_process({"gnuplot"}, options);
    if (!r.started || r.exit_code != 0) {
      std::fprintf(stderr, "warning: gnuplot failed on %s:\n%s%s\n", out.c_str(), r.out.c_str(), r.error.c_str());
      ok = false;
      continue;
    }
    try {
      tmp.commit();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: %s\n", e.what());
      ok = false;
    }
  }
  return ok;
}

}  // namespace pumpsim
