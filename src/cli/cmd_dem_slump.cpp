// `pumpsim dem slump`: the slump test in the DEM for one mix, a list, or all nine (models/dem/slump),
// with the comparison against the measured slump (Table 5) and the paper's DEM (Table 8); each
// mix's files are written by models/dem/slump/slump_outputs.hpp, the table by comparison.hpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/dem/slump/comparison.hpp"
#include "models/dem/slump/measure.hpp"
#include "models/dem/slump/slump_case.hpp"
#include "models/dem/slump/slump_outputs.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/cli/dem_flags.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/csv.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::cli {

namespace {

using namespace pumpsim::dem;

double mm(double m) { return units::m_to_mm(m); }

// Fills of the cone a mix's figures average by default. An assumption of the reduced model's
// protocol, not a table of the paper's: at 8 mm MP a heap of about 9,000 spheres fails in a few
// blocks, and one fill's slump-flow moves by up to 6 % with its packing (two seeds of the nine
// mixes, docs/dem-slump.md); the mean of two halves the variance and stays within 10 minutes a
// mix on one core (two fills 418-541 CPU-s).
constexpr int kDefaultFills = 2;

// A fill's folder within its mix's, when a mix has several.
std::string fill_folder_name(long seed) { return fmt::format("seed-{}", seed); }

// A fill's figures as its summary.json gives them (a fill finished before a resumed one); InputError
// when it is not the summary of the fill at `seed`.
SlumpFill fill_from_summary(const std::string& folder, long seed) {
  const std::string path = join_path(folder, "summary.json");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_input_file(path));
    SlumpFill f;
    f.seed = j.at("reduction").at("seed").get<long>();
    f.slump_m = units::mm_to_m(j.at("slump_mm").get<double>());
    f.slump_flow_m = units::mm_to_m(j.at("slump_flow_mm").get<double>());
    f.particles = j.at("particles").get<long>();
    f.flow_stopped = j.at("flow_stopped").get<bool>();
    f.largest_diameter_m = units::mm_to_m(j.at("largest_diameter_mm").get<double>());
    f.perpendicular_diameter_m = units::mm_to_m(j.at("perpendicular_diameter_mm").get<double>());
    if (f.seed != seed)
      throw InputError(path, 0, 0, fmt::format("the summary of the fill at seed {}, expected seed {}", f.seed, seed));
    return f;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, 0, fmt::format("not the summary.json of a finished slump fill ({})", e.what()));
  }
}

// The fills of a mix in DIR[/MIX]/fills.json: each fill's figures and folder (beside fills.json),
// their mean and range.
nlohmann::json fills_json(const std::string& mix_id, const std::vector<SlumpFill>& fills, const SlumpRunFigures& mean) {
  nlohmann::json j;
  j["mix_id"] = mix_id;
  j["fills"] = nlohmann::json::array();
  for (std::size_t k = 0; k < fills.size(); ++k)
    j["fills"].push_back({{"seed", fills[k].seed},
                          {"folder", fill_folder_name(fills[k].seed)},
                          {"slump_mm", mm(fills[k].slump_m)},
                          {"slump_flow_mm", mm(fills[k].slump_flow_m)},
                          {"largest_diameter_mm", mm(fills[k].largest_diameter_m)},
                          {"perpendicular_diameter_mm", mm(fills[k].perpendicular_diameter_m)},
                          {"diameters_within_50_mm",
                           diameters_agree_gbt(fills[k].largest_diameter_m, fills[k].perpendicular_diameter_m)},
                          {"particles", fills[k].particles},
                          {"flow_stopped", fills[k].flow_stopped}});
  j["slump_mm"] = mm(mean.slump_m);
  j["slump_flow_mm"] = mm(mean.slump_flow_m);
  j["slump_range_mm"] = mm(mean.slump_range_m);
  j["slump_flow_range_mm"] = mm(mean.slump_flow_range_m);
  j["flow_stopped"] = mean.flow_stopped;
  return j;
}

// The run control's label of a fill: the mix id alone for a single fill (as before fills), else
// MIX/seed-N.
std::string fill_label(const std::string& id, int fills, long seed) {
  return fills == 1 ? id : id + "/" + fill_folder_name(seed);
}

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
      ("dense-fill", po::bool_switch(),
       "settle the fill with no friction, rolling resistance or adhesion between particles (a dense fill, as the "
       "standard's rodding gives), the mix's coefficients from the strike-off on; without it the fill settles with them")
      ("rest-bond-scale", po::value<std::string>()->default_value(fmt::format("{:g}", SlumpSpec{}.rest_bond_scale)),
       "structural build-up at rest: the particle contacts touching when the cone starts to rise keep this x the "
       "mix's surface energy until they break (1: none; docs/dem-slump.md)")
      ("plate-friction-scale", po::value<std::string>()->default_value(fmt::format("{:g}", SlumpPlate{}.friction_scale)),
       "static friction of the particles on the plate x this (the mix's MP-wall and CAP-wall rows; the cone keeps them)")
      ("plate-surface-energy-scale", po::value<std::string>()->default_value("1"),
       "surface energy (JKR adhesion) of the particles on the plate x this (0: no adhesion to the plate)")
      ("plate-layer", po::bool_switch(),
       "the moistened plate as a lubricating layer: the mix's tribometer law (tau0_ll_Pa + mu_ll_Pas / e x slip speed, "
       "data/mixes.csv; e = 3 mm) on the particles within e of the plate, in place of its Coulomb friction")
      ("fills", po::value<std::string>()->default_value(std::to_string(kDefaultFills)),
       "fills of the cone a mix's figures are the mean of, packed at --seed, --seed + 1, ... (one fill's slump-flow "
       "moves by up to 6 % with its packing: docs/dem-slump.md); each fill's outputs in DIR[/MIX]/seed-N when more "
       "than one")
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
  add_dem_table_options(options);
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
                  "A mix's figures are the mean of --fills fills of the cone (2: packings drawn at --seed and --seed + 1).\n\n"
                  "Writes, per fill: summary.json, history.csv, profile.csv, profile/history/energy plots (.svg, .png, .gp),\n"
                  "vtk/slump_*.vtk (slump_fill.vtk: the struck-off fill as the lift starts; slump_final.vtk), in\n"
                  "DIR[/MIX]/seed-N (in DIR[/MIX] itself with --fills 1); per mix fills.json (each fill's figures, their\n"
                  "mean and range); and DIR/slump_table.csv (the comparison, schema in docs/dem-slump.md) and slump_table.md.",
                  "  pumpsim dem slump --mix B1 --out out/slump-B1\n"
                  "  pumpsim dem slump --mix all --out out/slump          # one thread: a bonded fill gains little from two\n"
                  "  pumpsim dem slump --mix B1 --fills 1 --cone-scale 0.4 --out /tmp/slump-small"))
    return kExitOk;
  if (!vm.count("mix")) throw UsageError("--mix is required (a mix id, a comma-separated list, or 'all')");
  if (!vm.count("out")) throw UsageError("--out DIR is required");
  const auto tables = dem_tables(vm);
  const std::vector<Mix>& mixes = tables->mixes;
  const std::vector<SlumpReference> paper = load_slump_references(data_path("reference_slump.csv"));
  const std::vector<std::string> ids = mix_ids(vm["mix"].as<std::string>(), mixes);
  SlumpSpec spec;
  spec.tables = tables;
  spec.reduction = read_reduction(vm);
  spec.lift_speed_m_s = quantity(vm, "lift-speed-m-s", "m/s", 1e-3, 10);
  spec.flow_stop.speed_m_s = units::mm_to_m(quantity(vm, "stop-speed-mm-s", "mm/s", 1e-3, 1000));
  spec.max_flow_time_s = quantity(vm, "max-flow-time-s", "s", 0.01, 1000);
  spec.fill_solid_fraction = quantity(vm, "fill-solid-fraction", "", 0.05, 0.62);
  spec.dense_fill = vm["dense-fill"].as<bool>();
  spec.rest_bond_scale = quantity(vm, "rest-bond-scale", "", 1, 1000);
  spec.plate.friction_scale = quantity(vm, "plate-friction-scale", "", 0, 100);
  spec.plate.surface_energy_scale = quantity(vm, "plate-surface-energy-scale", "", 0, 100);
  spec.plate.lubricating_layer = vm["plate-layer"].as<bool>();
  const double cone_scale = quantity(vm, "cone-scale", "", 0.1, 3);
  spec.cone = SlumpCone{}.scaled(cone_scale);
  spec.snapshot_interval_s = quantity(vm, "snapshot-interval-s", "s", 0, 100);
  spec.progress = !vm["quiet"].as<bool>();
  const std::string out = vm["out"].as<std::string>();
  const std::string source_note = vm["source-note"].as<std::string>();
  if (source_note.find('"') != std::string::npos) throw UsageError("--source-note must not hold a double quote");
  // The run control (checkpoints, resume: models/dem/output/checkpoint.hpp); its command words, those
  // of the run without --resume and --stop-at-step (one session's), are the provenance.
  dem::RunControl control(checkpoint_options(vm, "slump", args, out));
  std::string command = "pumpsim";
  for (const auto& a : control.options().command) command += " " + a;
  const int fills = static_cast<int>(whole_number(vm, "fills", kDefaultFills, 1, 100));
  const long first_seed = static_cast<long>(spec.reduction.seed);
  const std::string provenance =
      fmt::format("`{}` ({}{}){}", command, spec.reduction.describe(),
                  fills == 1 ? "" : fmt::format("; the mean of {} fills, seeds {}-{}", fills, first_seed,
                                                first_seed + fills - 1),
                  source_note.empty() ? "" : "; " + source_note);
  if (provenance.find('"') != std::string::npos)
    throw UsageError("the command line must not hold a double quote (it goes into the table's quoted source column)");
  // The rows already in the table, read (and checked) before any run so that a bad table stops here.
  std::vector<SlumpComparisonRow> kept;
  const std::string table_path = join_path(out, "slump_table.csv");
  if (vm["merge-table"].as<bool>() && std::ifstream(table_path).good()) kept = load_slump_comparison(table_path);

  std::vector<SlumpComparisonRow> table;
  // Resuming a batch: the mixes before the checkpointed one have finished and are in the table; of
  // the checkpointed mix, the fills before its checkpointed one are in their folders.
  std::size_t first = 0;
  int first_fill = 0;
  if (control.resuming()) {
    const std::string& label = control.resumed_label();
    const std::string mix_of_label = label.substr(0, label.find('/'));
    const auto at = std::find(ids.begin(), ids.end(), mix_of_label);
    const auto bad_label = [&](const std::string& why) {
      return InputError(join_path(dem::checkpoint_folder(out), "checkpoint.json"), 0, 0,
                        fmt::format("the checkpoint is of '{}', {}", label, why));
    };
    if (at == ids.end()) throw bad_label("whose mix is not in --mix");
    if (fills > 1)
      for (int f = 0; f < fills; ++f)
        if (label == fill_label(mix_of_label, fills, first_seed + f)) first_fill = f;
    if (label != fill_label(mix_of_label, fills, first_seed + first_fill))
      throw bad_label(fmt::format("not a fill of {} fills from seed {}", fills, first_seed));
    first = static_cast<std::size_t>(at - ids.begin());
    if (first > 0) kept = load_slump_comparison(table_path);
  }
  for (std::size_t k = first; k < ids.size(); ++k) {
    const std::string& id = ids[k];
    const std::string folder = ids.size() == 1 ? out : join_path(out, id);
    std::vector<SlumpFill> done;
    SlumpRunFigures figures;
    figures.mix_id = id;
    figures.cone_scale = cone_scale;
    figures.provenance = provenance;
    for (int f = 0; f < fills; ++f) {
      const long seed = first_seed + f;
      const std::string fill_folder = fills == 1 ? folder : join_path(folder, fill_folder_name(seed));
      if (k == first && f < first_fill) {  // finished before the resumed fill
        done.push_back(fill_from_summary(fill_folder, seed));
        continue;
      }
      control.set_label(fill_label(id, fills, seed));
      SlumpSpec s = spec;
      s.mix_id = id;
      s.reduction.seed = static_cast<std::uint64_t>(seed);
      s.snapshot_folder = join_path(fill_folder, "vtk");
      const std::string which = fills == 1 ? id : fmt::format("{} seed {}", id, seed);
      if (spec.progress)
        std::fprintf(stderr, "%s\n", fmt::format("slump {}: {}, cone {:.0f}/{:.0f}/{:.0f} mm", which,
                                                 s.reduction.describe(), mm(2 * s.cone.top_radius_m),
                                                 mm(2 * s.cone.bottom_radius_m), mm(s.cone.height_m)).c_str());
      const SlumpResult r = run_slump(s, control);
      control.resumed_case_done();  // the next fills and mixes start fresh
      figures.slump_m = r.slump_m;
      figures.slump_flow_m = r.flow.mean_m;
      figures.particles = r.particles;
      figures.mp_diameter_m = r.reduction.mp_diameter_m;
      figures.shear_modulus_scale = r.reduction.shear_modulus_scale;
      figures.seed = seed;
      figures.flow_stopped = r.flow_stopped;
      const auto rows = comparison_rows(figures, find_mix(mixes, id), tables->mixes_table.file, paper);
      write_slump_outputs(r, s, rows, fill_folder);
      done.push_back({seed, r.slump_m, r.flow.mean_m, r.particles, r.flow_stopped, r.flow.largest_m,
                      r.flow.perpendicular_m});
      fmt::print("{}: slump {:.0f} mm (measured {:.0f}), slump-flow {:.0f} mm (measured {:.0f}; diameters {:.0f} "
                 "and {:.0f}), {} particles, {:.0f} s wall, {:.0f} s CPU (packing {:.0f} s, settle {:.0f} s, flow "
                 "{:.0f} s){}\n",
                 which, mm(r.slump_m), mm(rows[0].measured_m), mm(r.flow.mean_m), mm(rows[1].measured_m),
                 mm(r.flow.largest_m), mm(r.flow.perpendicular_m), r.particles, r.wall_time_s, r.cpu_time_s,
                 r.packing_wall_s, r.settle_wall_s, r.flow_wall_s,
                 r.flow_stopped ? "" : " (flow not stopped at the time limit)");
      for (const auto& note : r.notes) fmt::print("  note: {}\n", note);
      std::fflush(stdout);
    }
    // One fill: its figures as run (the table as before fills); several: their mean.
    if (fills > 1) {
      figures.mp_diameter_m = spec.reduction.mp_diameter_m;
      figures.shear_modulus_scale = spec.reduction.shear_modulus_scale;
      figures = figures_over_fills(done, figures);
    }
    const auto rows = comparison_rows(figures, find_mix(mixes, id), tables->mixes_table.file, paper);
    table.insert(table.end(), rows.begin(), rows.end());
    if (fills > 1) {
      write_file_atomic(join_path(folder, "fills.json"), fills_json(id, done, figures).dump(2) + "\n");
      fmt::print("{}, mean of {} fills: slump {:.1f} mm (range {:.1f}; measured {:.0f}), slump-flow {:.1f} mm (range "
                 "{:.1f}; measured {:.0f})\n",
                 id, fills, mm(figures.slump_m), mm(figures.slump_range_m), mm(rows[0].measured_m),
                 mm(figures.slump_flow_m), mm(figures.slump_flow_range_m), mm(rows[1].measured_m));
    }
    // The table after every mix, so that an interrupted batch keeps what it finished.
    const auto merged = merge_comparison_rows(kept, table);
    write_file_atomic(table_path, comparison_csv(merged));
    write_file_atomic(join_path(out, "slump_table.md"), comparison_markdown(merged));
  }
  control.finished();  // every output is written: a checkpoint would be stale
  fmt::print("\n{}", comparison_markdown(merge_comparison_rows(kept, table)));
  fmt::print("written: {}\n", table_path);
  return kExitOk;
}

}  // namespace pumpsim::cli
