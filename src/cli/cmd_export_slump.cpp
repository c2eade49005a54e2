// `pumpsim export liggghts-slump`: the slump test as a LIGGGHTS 3.8 deck, full scale by default;
// `pumpsim import liggghts-slump DIR`: its run measured with pumpsim's gauge.
#include <fmt/format.h>

#include "models/dem/export/liggghts_slump.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::cli {

int cmd_export_liggghts_slump(const Args& args) {
  const std::string usage = "pumpsim export liggghts-slump --mix ID --out DIR [options]";
  const std::string description =
      "Writes the DEM slump test of Hao et al. (2021, sections 3.4.1, 4.1) as a LIGGGHTS 3.8 input\n"
      "deck: in.slump, fill.data (the cone's filling from pumpsim's seeded generator: the particles\n"
      "`pumpsim dem slump` starts from with the same options), cone.stl and plate.stl, README.txt,\n"
      "pumpsim_case.json. Full scale by default (4 mm mortar particles, the glass's real modulus):\n"
      "meant for a cluster, `mpirun -np N liggghts -in in.slump`. The deck settles the filling with the\n"
      "cone fixed, strikes off what stands above the rim, lifts the cone at 0.06 m/s and runs until the\n"
      "flow stops, by pumpsim's rules (docs/liggghts.md); `pumpsim import liggghts-slump DIR` measures\n"
      "its slump and slump-flow.";
  const std::string examples =
      "  pumpsim export liggghts-slump --mix B1 --out out/lig-slump-B1\n"
      "  pumpsim export liggghts-slump --mix B1 --out /tmp/small --cone-scale 0.4 --mp-diameter-mm 8 "
      "--shear-modulus-scale 0.01";
  const dem::LiggghtsSlumpExportSpec defaults = dem::default_liggghts_slump_export();
  const dem::SlumpSpec& d = defaults.slump;
  po::options_description options("options");
  options.add_options()
      ("mix", po::value<std::string>()->required(), "mix id of data/mixes.csv (A1..C3)")
      ("out", po::value<std::string>()->required(), "output folder")
      ("mp-diameter-mm", po::value<std::string>()->default_value("4"), "mortar particle diameter (the paper: 4)")
      ("shear-modulus-scale", po::value<std::string>()->default_value("1"),
       "factor on the glass and steel moduli (1: the real glass, 1.97 GPa)")
      ("seed", po::value<std::string>()->default_value(std::to_string(d.reduction.seed)),
       "random seed of the filling's generator (as `dem slump --seed`)")
      ("cone-scale", po::value<std::string>()->default_value("1"),
       "geometric scale of the cone (1 = GB/T 50080: 100/200/300 mm; as `dem slump --cone-scale`)")
      ("fill-solid-fraction", po::value<std::string>()->default_value(fmt::format("{:g}", d.fill_solid_fraction)),
       "solid fraction of the generated filling, before it settles")
      ("lift-speed-m-s", po::value<std::string>()->default_value(fmt::format("{:g}", d.lift_speed_m_s)),
       "speed of the cone's lift (the paper: 0.06)")
      ("stop-speed-mm-s", po::value<std::string>()->default_value(fmt::format("{:g}", units::m_to_mm(d.flow_stop.speed_m_s))),
       "the flow has stopped when the particles' rms speed stays below this for 0.1 s")
      ("settle-max-s", po::value<std::string>()->default_value(fmt::format("{:g}", d.settle_max_s)),
       "longest settling with the cone fixed (as `dem slump`; it ends earlier once the fill is at rest, not before "
       "0.1 s)")
      ("max-flow-time-s", po::value<std::string>()->default_value(fmt::format("{:g}", d.max_flow_time_s)),
       "longest simulated time after the lift starts")
      ("rayleigh-fraction", po::value<std::string>()->default_value(fmt::format("{:g}", d.rayleigh_safety)),
       "time step as a fraction of the smallest particle's Rayleigh step (as `dem slump`)")
      ("dump-interval-s", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.dump_interval_s)),
       "simulated time between the deck's dumps of the particles and the cone");
  add_dem_table_options(options);
  po::variables_map vm;
  const Args rest(args.begin() + 1, args.end());
  if (!parse_args(rest, options, vm, usage, description, examples)) return kExitOk;
  dem::LiggghtsSlumpExportSpec spec = defaults;
  dem::SlumpSpec& s = spec.slump;
  s.tables = dem_tables(vm);
  s.mix_id = vm["mix"].as<std::string>();
  s.reduction.mp_diameter_m = units::mm_to_m(quantity(vm, "mp-diameter-mm", "mm", 1, 50));
  s.reduction.shear_modulus_scale = quantity(vm, "shear-modulus-scale", "", 1e-6, 1);
  const double seed = quantity(vm, "seed", "", 0, 1e15);
  if (seed != static_cast<double>(static_cast<std::uint64_t>(seed)))
    throw UsageError(fmt::format("--seed: expected a whole number, got {}", seed));
  s.reduction.seed = static_cast<std::uint64_t>(seed);
  s.cone = dem::SlumpCone{}.scaled(quantity(vm, "cone-scale", "", 0.1, 3));
  s.fill_solid_fraction = quantity(vm, "fill-solid-fraction", "", 0.05, 0.62);
  s.lift_speed_m_s = quantity(vm, "lift-speed-m-s", "m/s", 1e-3, 10);
  s.flow_stop.speed_m_s = units::mm_to_m(quantity(vm, "stop-speed-mm-s", "mm/s", 1e-3, 1000));
  s.settle_max_s = quantity(vm, "settle-max-s", "s", 1e-3, 100);
  s.max_flow_time_s = quantity(vm, "max-flow-time-s", "s", 0.01, 1000);
  s.rayleigh_safety = quantity(vm, "rayleigh-fraction", "", 0.01, 1);
  spec.dump_interval_s = quantity(vm, "dump-interval-s", "s", 1e-6, 100);
  spec.out_dir = vm["out"].as<std::string>();
  const auto r = dem::export_liggghts_slump(spec);
  fmt::print("wrote {} ({} particles, dt {:.3e} s, lift {:.3f} s, at most {} steps)\n", r.deck_path, r.particles,
             r.time_step_s, r.lift_time_s, r.max_steps);
  return kExitOk;
}

int cmd_import_liggghts_slump(const Args& args) {
  const std::string usage = "pumpsim import liggghts-slump DIR [--out OUT]";
  const std::string description =
      "Reads the run of a deck written by `pumpsim export liggghts-slump` (DIR/pumpsim_case.json,\n"
      "DIR/post/lift_start.txt and the last dump: post/final.txt, or the latest post/dump*.txt of a run\n"
      "still going) and measures the slump (the fill height at the axis after the strike-off minus the\n"
      "final top) and the slump-flow with the gauge of `pumpsim dem slump`; writes OUT/slump_summary.json\n"
      "(default OUT: DIR) with the mix's measured values (data/mixes.csv). Bad or truncated input: exit 3\n"
      "with file:line and what was expected, nothing written.";
  const std::string examples =
      "  pumpsim export liggghts-slump --mix B1 --out out/lig-slump-B1\n"
      "  (cd out/lig-slump-B1 && mpirun -np 16 liggghts -in in.slump)\n"
      "  pumpsim import liggghts-slump out/lig-slump-B1";
  po::options_description options("options");
  options.add_options()
      ("dir", po::value<std::string>()->required(), "the exported deck's folder, after its run")
      ("out", po::value<std::string>(), "where to write slump_summary.json (default: DIR)")
      ("mixes", po::value<std::string>()->value_name("FILE"),
       "mix table with the mix's measured slump and slump-flow (default: the bundled data/mixes.csv)");
  po::positional_options_description positional;
  positional.add("dir", 1);
  po::variables_map vm;
  const Args rest(args.begin() + 1, args.end());
  if (!parse_args(rest, options, vm, usage, description, examples, &positional)) return kExitOk;
  const std::string dir = vm["dir"].as<std::string>();
  const std::string out = vm.count("out") ? vm["out"].as<std::string>() : dir;
  const auto r = dem::import_liggghts_slump(dir, out, *dem_tables(vm));
  fmt::print("wrote {} ({}, t = {:.4f} s{}): slump {:.1f} mm, slump-flow {:.1f} mm, {} particles\n", r.summary_path,
             r.dump_path, r.time_s, r.finished ? "" : ", the run had not finished", units::m_to_mm(r.slump_m),
             units::m_to_mm(r.slump_flow_m), r.particles);
  return kExitOk;
}

}  // namespace pumpsim::cli
