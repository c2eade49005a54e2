// Plots through gnuplot: SVG always, PNG as well (pngcairo). Data is embedded in the script, so
// the .gp file beside each plot reproduces it (`gnuplot name.gp`).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace pumpsim {

struct PlotSeries {
  std::string title;
  std::vector<double> x, y;  // a non-finite point is a gap: lines are not drawn across it
  std::string style = "points";  // "points", "lines", "linespoints"
  int point_type = 7;
};

struct PlotSpec {
  std::string title;
  std::string x_label, y_label;
  std::vector<PlotSeries> series;
  bool parity_line = false;  // draw y = x over the data's range
  std::optional<double> x_min, x_max, y_min, y_max;
  bool log_x = false, log_y = false;
  std::string key_position = "top left";
  int width_px = 900, height_px = 650;
};

// Writes base_path.gp, base_path.svg and base_path.png (each atomically). Returns false with a
// message on stderr when gnuplot is not installed or failed (the caller says which plot is missing).
bool render_plot(const PlotSpec& spec, const std::string& base_path);

// Whether `gnuplot --version` runs (started without a shell, found on PATH).
bool gnuplot_available();

// `s` as a single-quoted gnuplot string (nothing inside is expanded; control characters become
// spaces): every title, label and file name goes into a script through it.
std::string gnuplot_quote(const std::string& s);

// A series longer than this is thinned to every k-th point. Assumption (not from the paper): a
// plot's purpose is the shape of the cloud, which 20,000 evenly spaced points keep; more only
// makes the SVG large (a million rows gave 312 MB).
inline constexpr std::size_t kMaxPlotPoints = 20000;

}  // namespace pumpsim
