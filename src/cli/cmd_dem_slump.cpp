// `pumpsim dem slump`: the slump test in the DEM for one mix, a list, or all nine (models/dem/slump),
// with the comparison against the measured slump (Table 5) and the paper's DEM (Table 8).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/dem/slump/comparison.hpp"
#include "models/dem/slump/slump_case.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/dem_flags.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::cli {

namespace {

using namespace pumpsim::dem;

std::vector<std::string> mix_ids(const std::string& text, const std::vector<Mix>& mixes) {
  std::vector<std::string> ids;
  if (text == "all") {
    for (const auto& m : mixes) ids.push_back(m.id);
    return ids;
  }
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) ids.push_back(find_mix(mixes, item).id);  // unknown ids fail here, listing the known
  if (ids.empty()) throw UsageError("--mix: expected a mix id (A1 ... C3), a comma-separated list, or 'all'");
  return ids;
}

double mm(double m) { return units::m_to_mm(m); }

nlohmann::json summary_json(const SlumpResult& r, const SlumpSpec& spec, const std::vector<SlumpComparisonRow>& rows) {
  nlohmann::json j;
  j["mix_id"] = r.mix_id;
  j["slump_mm"] = mm(r.slump_m);
  j["slump_flow_mm"] = mm(r.flow.mean_m);
  j["largest_diameter_mm"] = mm(r.flow.largest_m);
  j["perpendicular_diameter_mm"] = mm(r.flow.perpendicular_m);
  j["largest_diameter_angle_deg"] = units::rad_to_deg(r.flow.largest_angle_rad);
  // GB/T 50080: the result is valid when the two diameters differ by less than 50 mm.
  j["diameters_within_50_mm"] = std::fabs(r.flow.largest_m - r.flow.perpendicular_m) < 0.050;
  j["fill_height_mm"] = mm(r.fill_height_m);
  j["final_top_height_mm"] = mm(r.top_height_m);
  j["particles"] = r.particles;
  j["cap_particles"] = r.cap_particles;
  j["mp_particles"] = r.mp_particles;
  j["generated_particles"] = r.generated;
  j["struck_off_particles"] = r.struck_off;
  j["particles_at_end"] = r.particles_at_end;
  j["off_plate_particles"] = r.off_plate;
  j["below_plate_particles"] = r.below_plate;
  j["carried_by_cone_particles"] = r.carried_by_cone;
  j["particle_mass_kg"] = r.particle_mass_kg;
  j["mass_at_end_kg"] = r.mass_at_end_kg;
  j["fill_bulk_density_kg_m3"] = r.concrete_density_kg_m3;
  j["wall_time_s"] = r.wall_time_s;
  j["particle_steps_per_s"] = r.particle_steps_per_s;
  j["cpu_time_s"] = r.cpu_time_s;
  j["wall_time_by_stage_s"] = {{"packing", r.packing_wall_s}, {"settle", r.settle_wall_s}, {"lift_and_flow", r.flow_wall_s}};
  j["settle_steps"] = r.settle_steps;
  j["threads"] = r.reduction.threads;
  j["time_step_s"] = r.time_step_s;
  j["steps"] = r.steps;
  j["settled"] = r.settled;
  j["flow_stopped"] = r.flow_stopped;
  j["times_s"] = {{"settle_end", r.settle_end_s}, {"lift_start", r.lift_start_s},
                  {"cone_cleared", r.cone_cleared_s}, {"end", r.end_s}};
  if (r.stages.found)
    j["stages_s"] = {{"slow_start", {r.stages.lift_start_s, r.stages.rapid_start_s}},
                     {"rapid_flow", {r.stages.rapid_start_s, r.stages.rapid_end_s}},
                     {"slowing_down", {r.stages.rapid_end_s, r.stages.end_s}},
                     {"peak_kinetic_energy_J", r.stages.peak_kinetic_energy_J},
                     {"peak_time", r.stages.peak_time_s}};
  j["reduction"] = {{"mp_diameter_mm", mm(r.reduction.mp_diameter_m)},
                    {"shear_modulus_scale", r.reduction.shear_modulus_scale},
                    {"seed", r.reduction.seed},
                    {"threads", r.reduction.threads},
                    {"describe", r.reduction.describe()}};
  j["contact_model"] = r.contact_model;
  j["cone_mm"] = {{"bottom_diameter", mm(2 * r.cone.bottom_radius_m)},
                  {"top_diameter", mm(2 * r.cone.top_radius_m)},
                  {"height", mm(r.cone.height_m)}};
  j["lift_speed_m_s"] = spec.lift_speed_m_s;
  j["stop_criterion"] = {{"rms_speed_m_s", spec.flow_stop.speed_m_s}, {"hold_s", spec.flow_stop.hold_s},
                         {"max_flow_time_s", spec.max_flow_time_s}};
  j["fill"] = {{"solid_fraction_asked", spec.fill_solid_fraction},
               {"solid_fraction", r.fill_solid_fraction},
               {"height_factor", spec.fill_height_factor}};
  for (const auto& row : rows) {
    nlohmann::json q = {{"measured_mm", mm(row.measured_m)},
                        {"pumpsim_dem_mm", mm(row.pumpsim_dem_m)},
                        {"pumpsim_error_percent", row.pumpsim_error_percent()}};
    if (row.paper_dem_m) {
      q["paper_dem_mm"] = mm(*row.paper_dem_m);
      q["paper_dem_error_percent"] = *row.paper_dem_error_percent();
    }
    j["comparison"][row.quantity] = q;
  }
  j["notes"] = r.notes;
  return j;
}

std::string profile_csv(const SlumpResult& r) {
  std::string out = "s_mm,fill_height_mm,final_largest_mm,final_perpendicular_mm\n";
  // The fill profile has its own bins; the two final ones share theirs.
  const auto& a = r.final_profile_largest;
  const auto& b = r.final_profile_perpendicular;
  auto cell = [](double v) { return std::isnan(v) ? std::string() : fmt::format("{:.2f}", mm(v)); };
  for (std::size_t i = 0; i < a.s_m.size(); ++i) {
    double fill = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < r.fill_profile.s_m.size(); ++k)
      if (std::fabs(r.fill_profile.s_m[k] - a.s_m[i]) < 1e-9) fill = r.fill_profile.height_m[k];
    out += fmt::format("{:.2f},{},{},{}\n", mm(a.s_m[i]), cell(fill), cell(a.height_m[i]), cell(b.height_m[i]));
  }
  return out;
}

PlotSeries profile_series(const std::string& title, const HeightProfile& p, int point_type) {
  PlotSeries s;
  s.title = title;
  s.style = "linespoints";
  s.point_type = point_type;
  for (std::size_t i = 0; i < p.s_m.size(); ++i)
    if (!std::isnan(p.height_m[i])) {
      s.x.push_back(mm(p.s_m[i]));
      s.y.push_back(mm(p.height_m[i]));
    }
  return s;
}

void write_plots(const SlumpResult& r, const std::string& folder) {
  PlotSpec profile;
  profile.title = fmt::format("Slump test {}: surface of the concrete, slump {:.0f} mm, slump-flow {:.0f} mm", r.mix_id,
                              mm(r.slump_m), mm(r.flow.mean_m));
  profile.x_label = "distance from the cone's axis along the diameter (mm)";
  profile.y_label = "height of the highest particle top (mm)";
  PlotSeries cone;
  cone.title = "cone before the lift";
  cone.style = "lines";
  const double rb = mm(r.cone.bottom_radius_m), rt = mm(r.cone.top_radius_m), h = mm(r.cone.height_m);
  cone.x = {-rb, -rt, rt, rb};
  cone.y = {0, h, h, 0};
  profile.series = {cone, profile_series("fill at the lift (along x)", r.fill_profile, 6),
                    profile_series(fmt::format("final, largest diameter {:.0f} mm", mm(r.flow.largest_m)),
                                   r.final_profile_largest, 7),
                    profile_series(fmt::format("final, perpendicular {:.0f} mm", mm(r.flow.perpendicular_m)),
                                   r.final_profile_perpendicular, 5)};
  profile.y_min = 0;
  profile.y_max = std::max(h, mm(r.fill_height_m)) * 1.15;
  profile.key_position = "top right";
  render_plot(profile, join_path(folder, "profile"));

  PlotSpec history;
  history.title = fmt::format("Slump test {}: time history (stages from the kinetic energy)", r.mix_id);
  history.x_label = "time (s)";
  history.y_label = "mm";
  PlotSeries slump, flow, lift;
  slump.title = "slump";
  flow.title = "slump-flow";
  lift.title = "cone rim above the plate";
  for (auto* s : {&slump, &flow, &lift}) s->style = "lines";
  for (const auto& s : r.history) {
    if (s.stage == SlumpStage::Settle) continue;
    slump.x.push_back(s.time_s);
    slump.y.push_back(mm(s.slump_m));
    flow.x.push_back(s.time_s);
    flow.y.push_back(mm(s.slump_flow_m));
    lift.x.push_back(s.time_s);
    lift.y.push_back(mm(s.cone_lift_m));
  }
  history.series = {slump, flow, lift};
  double top = 0;
  for (double v : flow.y) top = std::max(top, v);
  if (r.stages.found)
    for (const auto& [name, t] : {std::pair<const char*, double>{"rapid flow starts", r.stages.rapid_start_s},
                                  {"rapid flow ends", r.stages.rapid_end_s}}) {
      PlotSeries mark;
      mark.title = fmt::format("{} ({:.2f} s)", name, t);
      mark.style = "lines";
      mark.x = {t, t};
      mark.y = {0, top};
      history.series.push_back(mark);
    }
  history.y_min = 0;
  history.key_position = "top left";
  render_plot(history, join_path(folder, "history"));

  PlotSpec energy;
  energy.title = fmt::format("Slump test {}: kinetic energy of the particles", r.mix_id);
  energy.x_label = "time (s)";
  energy.y_label = "kinetic energy (J)";
  PlotSeries e;
  e.title = "translational + rotational";
  e.style = "lines";
  for (const auto& s : r.history) {
    e.x.push_back(s.time_s);
    e.y.push_back(s.kinetic_energy_J);
  }
  energy.series = {e};
  energy.key_position = "top right";
  render_plot(energy, join_path(folder, "energy"));
}

}  // namespace

int cmd_dem_slump(const Args& args) {
  po::options_description options("options");
  const SlumpSpec d;
  options.add_options()
      ("mix", po::value<std::string>(), "mix id (A1 ... C3), a comma-separated list, or 'all' (required)")
      ("out", po::value<std::string>(), "output folder (required); with several mixes one subfolder per mix")
      ("lift-speed-m-s", po::value<std::string>()->default_value(fmt::format("{:g}", d.lift_speed_m_s)),
       "speed of the cone's lift, m/s (the paper: 0.06)")
      ("stop-speed-mm-s", po::value<std::string>()->default_value(fmt::format("{:g}", units::m_to_mm(d.flow_stop.speed_m_s))),
       "the flow has stopped when the particles' rms speed stays below this for 0.1 s, mm/s")
      ("max-flow-time-s", po::value<std::string>()->default_value(fmt::format("{:g}", d.max_flow_time_s)),
       "longest simulated time after the lift starts, s")
      ("fill-solid-fraction", po::value<std::string>()->default_value(fmt::format("{:g}", d.fill_solid_fraction)),
       "solid fraction of the generated filling, before it settles")
      ("cone-scale", po::value<std::string>()->default_value("1"),
       "geometric scale of the cone for quick checks (1 = GB/T 50080: 100/200/300 mm)")
      ("snapshot-interval-s", po::value<std::string>()->default_value(fmt::format("{:g}", d.snapshot_interval_s)),
       "simulated time between VTK snapshots, s (0: only the final one)")
      ("merge-table", po::bool_switch(),
       "keep the rows of other mixes already in DIR/slump_table.csv (to finish an interrupted batch); the mixes run "
       "now replace theirs")
      ("source-note", po::value<std::string>()->default_value(""),
       "text added to the source column of slump_table.csv after the command line and the reduction (e.g. the git "
       "commit; scripts/slump_batch.sh puts it there)")
      ("quiet", po::bool_switch(), "no progress lines");
  add_reduction_options(options);
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim dem slump --mix ID|LIST|all --out DIR [options]",
                  "The slump test in the DEM (Hao et al. 2021, sections 3.4.1, 4.1): the GB/T 50080 cone (100 mm top,\n"
                  "200 mm base, 300 mm high) filled with the mix's CAP and MP (Excess Paste Theory), on a steel plate.\n"
                  "The filling is generated in the cone and settles under gravity with the cone fixed; what stands above\n"
                  "the rim is struck off; the cone is lifted at 0.06 m/s; the run ends when the flow has stopped (rms\n"
                  "speed of the particles below --stop-speed-mm-s for 0.1 s once the cone has cleared the concrete).\n"
                  "Reports the slump (drop of the top at the axis) and the slump-flow (mean of the largest spread\n"
                  "diameter and the one perpendicular to it), beside the measured (Table 5) and the paper's DEM (Table 8).\n"
                  "Reduced as `pumpsim dem pump` is (MP diameter, shear-modulus scale: docs/dem-pump.md and\n"
                  "docs/dem-slump.md).\n\n"
                  "Writes, per mix: summary.json, history.csv, profile.csv, profile/history/energy plots (.svg, .png, .gp),\n"
                  "vtk/slump_*.vtk; and DIR/slump_table.csv (the comparison, schema in docs/dem-slump.md) and slump_table.md.",
                  "  pumpsim dem slump --mix B1 --out out/slump-B1\n"
                  "  pumpsim dem slump --mix all --out out/slump --threads 2\n"
                  "  pumpsim dem slump --mix B1 --cone-scale 0.4 --out /tmp/slump-small"))
    return kExitOk;
  if (!vm.count("mix")) throw UsageError("--mix is required (a mix id, a comma-separated list, or 'all')");
  if (!vm.count("out")) throw UsageError("--out DIR is required");
  const std::vector<Mix> mixes = load_mixes(data_path("mixes.csv"));
  const std::vector<SlumpReference> paper = load_slump_references(data_path("reference_slump.csv"));
  const std::vector<std::string> ids = mix_ids(vm["mix"].as<std::string>(), mixes);
  SlumpSpec spec;
  spec.reduction = read_reduction(vm);
  spec.lift_speed_m_s = quantity(vm, "lift-speed-m-s", "m/s", 1e-3, 10);
  spec.flow_stop.speed_m_s = units::mm_to_m(quantity(vm, "stop-speed-mm-s", "mm/s", 1e-3, 1000));
  spec.max_flow_time_s = quantity(vm, "max-flow-time-s", "s", 0.01, 1000);
  spec.fill_solid_fraction = quantity(vm, "fill-solid-fraction", "", 0.05, 0.62);
  const double cone_scale = quantity(vm, "cone-scale", "", 0.1, 3);
  spec.cone = SlumpCone{}.scaled(cone_scale);
  spec.snapshot_interval_s = quantity(vm, "snapshot-interval-s", "s", 0, 100);
  spec.progress = !vm["quiet"].as<bool>();
  const std::string out = vm["out"].as<std::string>();
  const std::string source_note = vm["source-note"].as<std::string>();
  if (source_note.find('"') != std::string::npos) throw UsageError("--source-note must not hold a double quote");
  // The run control (checkpoints, resume: models/dem/io/checkpoint.hpp); its command words, those
  // of the run without --resume and --stop-at-step (one session's), are the provenance.
  dem::RunControl control(checkpoint_options(vm, "slump", args, out));
  std::string command = "pumpsim";
  for (const auto& a : control.options().command) command += " " + a;
  const std::string provenance =
      fmt::format("`{}` ({}){}", command, spec.reduction.describe(),
                  source_note.empty() ? "" : "; " + source_note);
  if (provenance.find('"') != std::string::npos)
    throw UsageError("the command line must not hold a double quote (it goes into the table's quoted source column)");
  // The rows already in the table, read (and checked) before any run so that a bad table stops here.
  std::vector<SlumpComparisonRow> kept;
  const std::string table_path = join_path(out, "slump_table.csv");
  if (vm["merge-table"].as<bool>() && std::ifstream(table_path).good()) kept = load_slump_comparison(table_path);

  std::vector<SlumpComparisonRow> table;
  // Resuming a batch: the mixes before the checkpointed one have finished and are in the table.
  std::size_t first = 0;
  if (control.resuming() && ids.size() > 1) {
    const auto at = std::find(ids.begin(), ids.end(), control.resumed_label());
    if (at == ids.end())
      throw InputError(join_path(dem::checkpoint_folder(out), "checkpoint.json"), 0, 0,
                       fmt::format("the checkpoint is of mix '{}', which is not in --mix", control.resumed_label()));
    first = static_cast<std::size_t>(at - ids.begin());
    if (first > 0) kept = load_slump_comparison(table_path);
  }
  for (std::size_t k = first; k < ids.size(); ++k) {
    const std::string& id = ids[k];
    control.set_label(id);
    SlumpSpec s = spec;
    s.mix_id = id;
    const std::string folder = ids.size() == 1 ? out : join_path(out, id);
    s.snapshot_folder = join_path(folder, "vtk");
    if (spec.progress)
      std::fprintf(stderr, "%s\n", fmt::format("slump {}: {}, cone {:.0f}/{:.0f}/{:.0f} mm", id, s.reduction.describe(),
                                               mm(2 * s.cone.top_radius_m), mm(2 * s.cone.bottom_radius_m),
                                               mm(s.cone.height_m)).c_str());
    const SlumpResult r = run_slump(s, control);
    control.resumed_case_done();  // the next mixes start fresh
    SlumpRunFigures figures;
    figures.mix_id = id;
    figures.slump_m = r.slump_m;
    figures.slump_flow_m = r.flow.mean_m;
    figures.particles = r.particles;
    figures.mp_diameter_m = r.reduction.mp_diameter_m;
    figures.shear_modulus_scale = r.reduction.shear_modulus_scale;
    figures.seed = static_cast<long>(r.reduction.seed);
    figures.cone_scale = cone_scale;
    figures.flow_stopped = r.flow_stopped;
    figures.provenance = provenance;
    const auto rows = comparison_rows(figures, find_mix(mixes, id), paper);
    table.insert(table.end(), rows.begin(), rows.end());
    ensure_directory(folder);
    write_file_atomic(join_path(folder, "summary.json"), summary_json(r, s, rows).dump(2) + "\n");
    write_file_atomic(join_path(folder, "history.csv"), slump_history_csv(r));
    write_file_atomic(join_path(folder, "profile.csv"), profile_csv(r));
    write_plots(r, folder);
    // The table after every mix, so that an interrupted batch keeps what it finished.
    const auto merged = merge_comparison_rows(kept, table);
    write_file_atomic(table_path, comparison_csv(merged));
    write_file_atomic(join_path(out, "slump_table.md"), comparison_markdown(merged));
    fmt::print("{}: slump {:.0f} mm (measured {:.0f}), slump-flow {:.0f} mm (measured {:.0f}; diameters {:.0f} and "
               "{:.0f}), {} particles, {:.0f} s wall, {:.0f} s CPU (packing {:.0f} s, settle {:.0f} s, flow {:.0f} s){}\n",
               id, mm(r.slump_m), mm(rows[0].measured_m), mm(r.flow.mean_m), mm(rows[1].measured_m),
               mm(r.flow.largest_m), mm(r.flow.perpendicular_m), r.particles, r.wall_time_s, r.cpu_time_s,
               r.packing_wall_s, r.settle_wall_s, r.flow_wall_s,
               r.flow_stopped ? "" : " (flow not stopped at the time limit)");
    for (const auto& note : r.notes) fmt::print("  note: {}\n", note);
    std::fflush(stdout);
  }
  control.finished();  // every output is written: a checkpoint would be stale
  fmt::print("\n{}", comparison_markdown(merge_comparison_rows(kept, table)));
  fmt::print("written: {}\n", table_path);
  return kExitOk;
}

}  // namespace pumpsim::cli
