// `pumpsim import liggghts-slump DIR`: an exported slump deck's run (DIR/pumpsim_case.json, the
// dumps in DIR/post) measured with pumpsim's own gauge (liggghts_slump.hpp).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/dem/export/deck_parts.hpp"
#include "models/dem/export/liggghts_slump.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::dem {

namespace {

struct DumpFrame {
  std::int64_t step = 0;
  std::vector<Vec3> positions;
  std::vector<double> radii;
};

// One frame of a LIGGGHTS `dump custom` / `write_dump custom` file: ITEM: TIMESTEP, NUMBER OF ATOMS,
// BOX BOUNDS (3 lines), ATOMS with the columns named (id, type, radius, x, y, z among them), then
// one line per atom.
DumpFrame read_dump(const std::string& path) {
  const std::string text = read_run_file(path);
  if (text.empty()) throw InputError(path, 1, 0, "expected a LIGGGHTS dump (ITEM: TIMESTEP ...), the file is empty");
  if (text.back() != '\n')
    throw InputError(path, line_of_offset(text, text.size()), 0,
                     "the last line is cut (no newline): the run is still writing or was stopped mid-line");
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  const auto next = [&](const char* expected) {
    if (!std::getline(in, line)) throw InputError(path, lineno + 1, 0, fmt::format("expected {}, the file ends", expected));
    ++lineno;
    return line;
  };
  const auto item = [&](const std::string& name) {
    if (next(("'ITEM: " + name + "'").c_str()).rfind("ITEM: " + name, 0) != 0)
      throw InputError(path, lineno, 0, fmt::format("expected 'ITEM: {}', got '{}'", name, line));
  };
  const auto whole = [&](const char* what) {
    const auto x = numbers_of_line(next(what), path, lineno);
    if (x.size() != 1 || x[0] < 0 || x[0] != std::floor(x[0]))
      throw InputError(path, lineno, 0, fmt::format("expected {} (one whole number), got '{}'", what, line));
    return static_cast<std::int64_t>(x[0]);
  };
  DumpFrame f;
  item("TIMESTEP");
  f.step = whole("the time step");
  item("NUMBER OF ATOMS");
  const std::int64_t n = whole("the number of atoms");
  item("BOX BOUNDS");
  for (int i = 0; i < 3; ++i)
    if (numbers_of_line(next("a line of box bounds"), path, lineno).size() < 2)
      throw InputError(path, lineno, 0, fmt::format("expected a box bound's low and high, got '{}'", line));
  item("ATOMS");
  std::vector<std::string> columns;
  {
    std::istringstream cells(line.substr(std::string("ITEM: ATOMS").size()));
    for (std::string c; cells >> c;) columns.push_back(c);
  }
  const auto col = [&](const char* name) {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    throw InputError(path, lineno, 0, fmt::format("expected a column '{}' in '{}'", name, line));
  };
  const std::size_t cr = col("radius"), cx = col("x"), cy = col("y"), cz = col("z");
  f.positions.reserve(static_cast<std::size_t>(n));
  f.radii.reserve(static_cast<std::size_t>(n));
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (static_cast<std::int64_t>(f.radii.size()) == n)
      throw InputError(path, lineno, 0,
                       fmt::format("expected {} atom lines (ITEM: NUMBER OF ATOMS) and then the end, got more", n));
    const auto x = numbers_of_line(line, path, lineno);
    if (x.size() != columns.size())
      throw InputError(path, lineno, 0,
                       fmt::format("expected {} numbers (the columns {}), got {}", columns.size(),
                                   fmt::join(columns, " "), x.size()));
    if (!(x[cr] > 0)) throw InputError(path, lineno, 0, fmt::format("expected a radius > 0, got {}", x[cr]));
    f.radii.push_back(x[cr]);
    f.positions.push_back({x[cx], x[cy], x[cz]});
  }
  if (static_cast<std::int64_t>(f.radii.size()) != n)
    throw InputError(path, lineno, 0,
                     fmt::format("expected {} atom lines (ITEM: NUMBER OF ATOMS), the file ends after {}", n,
                                 f.radii.size()));
  return f;
}

// The run's last dump: final.txt when the run finished, else the highest-step interval dump.
std::string last_dump(const std::string& run_dir, const std::string& final_rel, bool& finished) {
  std::string final_path = join_path(run_dir, final_rel);
  finished = std::filesystem::exists(final_path);
  if (finished) return final_path;
  const std::filesystem::path post = std::filesystem::path(final_path).parent_path();
  std::int64_t best = -1;
  std::string best_path;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(post, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() <= 8 || name.rfind("dump", 0) != 0 || name.substr(name.size() - 4) != ".txt") continue;
    const std::string digits = name.substr(4, name.size() - 8);
    if (digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::int64_t step = std::stoll(digits);
    if (step > best) best = step, best_path = e.path().string();
  }
  if (best < 0)
    throw InputError(final_path, 0, 0,
                     "expected the run's final dump (or an interval dump post/dump*.txt): the deck has not run");
  return best_path;
}

}  // namespace

LiggghtsSlumpImportResult import_liggghts_slump(const std::string& run_dir, const std::string& out_dir,
                                                const DemTables& tables) {
  const std::string case_path = join_path(run_dir, "pumpsim_case.json");
  const nlohmann::json cj =
      read_case_file(case_path, "pumpsim liggghts slump export 1", "pumpsim export liggghts-slump");
  const std::string mix_id = field<std::string>(cj, case_path, "mix");
  const double dt = field<double>(cj, case_path, "time_step_s");
  SlumpGauge gauge;  // run_slump's, as the export wrote it
  gauge.axis_radius_m = field<double>(cj, case_path, "gauge.axis_radius_m");
  gauge.column_m = field<double>(cj, case_path, "gauge.column_m");
  gauge.strip_half_width_m = field<double>(cj, case_path, "gauge.strip_half_width_m");
  gauge.gap_m = field<double>(cj, case_path, "gauge.gap_m");
  gauge.angle_step_deg = field<double>(cj, case_path, "gauge.angle_step_deg");
  if (!(gauge.column_m > 0) || !(gauge.angle_step_deg > 0) || !(dt > 0))
    throw InputError(case_path, 1, 0, "expected gauge.column_m, gauge.angle_step_deg and time_step_s > 0");

  // The fill height at the axis after the strike-off (run_slump's fill_height_m), then the last dump.
  const std::string start_path = join_path(run_dir, field<std::string>(cj, case_path, "lift_start_dump"));
  const DumpFrame start = read_dump(start_path);
  bool finished = false;
  const std::string end_path = last_dump(run_dir, field<std::string>(cj, case_path, "final_dump"), finished);
  const DumpFrame end = read_dump(end_path);
  if (end.step < start.step)
    throw InputError(end_path, 2, 0,
                     fmt::format("expected a dump after the lift's start (step {}), got step {}", start.step, end.step));
  const double fill_height = top_height_m(start.positions, start.radii, gauge);
  const double top = top_height_m(end.positions, end.radii, gauge);
  const SlumpFlow flow = slump_flow(end.positions, end.radii, gauge);

  // The mix's measured slump and slump-flow (Table 5), when the mix table gives them.
  nlohmann::json measured = {{"slump_mm", nullptr}, {"slump_flow_mm", nullptr}, {"source", tables.mixes_table.file}};
  for (const auto& m : tables.mixes)
    if (m.id == mix_id) {
      if (m.slump_m) measured["slump_mm"] = units::m_to_mm(*m.slump_m);
      if (m.slump_flow_m) measured["slump_flow_mm"] = units::m_to_mm(*m.slump_flow_m);
    }

  LiggghtsSlumpImportResult r;
  r.slump_m = field<double>(cj, case_path, "cone.height_m") - top;  // GB/T 50080: cone height - highest point
  r.slump_flow_m = flow.mean_m;
  r.time_s = static_cast<double>(end.step) * dt;
  r.particles = end.radii.size();
  r.finished = finished;
  r.dump_path = end_path;
  const nlohmann::json j = {
      {"format", "pumpsim liggghts slump import 1"},
      {"mix", mix_id},
      {"reduction", field<std::string>(cj, case_path, "reduction") + ", LIGGGHTS 3.8"},
      {"slump_mm", units::m_to_mm(r.slump_m)},
      {"slump_flow_mm", units::m_to_mm(r.slump_flow_m)},
      {"slump_flow_largest_mm", units::m_to_mm(flow.largest_m)},
      {"slump_flow_perpendicular_mm", units::m_to_mm(flow.perpendicular_m)},
      {"fill_height_mm", units::m_to_mm(fill_height)},
      {"top_height_mm", units::m_to_mm(top)},
      {"particles", r.particles},
      {"particles_at_lift_start", start.radii.size()},
      {"particles_generated", field<std::size_t>(cj, case_path, "particles")},
      {"time_s", r.time_s},
      {"step", end.step},
      {"measured", measured},
      {"source", {{"engine", "LIGGGHTS 3.8"},
                  {"run_dir", run_dir},
                  {"dump", end_path},
                  {"lift_start_dump", start_path},
                  {"run_finished", finished},
                  {"gauge", "run_slump's (measure.hpp), from pumpsim_case.json"}}}};
  ensure_directory(out_dir);
  r.summary_path = join_path(out_dir, "slump_summary.json");
  write_file_atomic(r.summary_path, j.dump(2) + "\n");
  return r;
}

}  // namespace pumpsim::dem
