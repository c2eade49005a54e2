// `pumpsim export liggghts`: the pump case as a LIGGGHTS 3.8 deck, full scale by default.
#include <fmt/format.h>

#include "models/dem/export/liggghts.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/cli/dem_flags.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::cli {

int cmd_export_liggghts_slump(const Args& args);  // cmd_export_slump.cpp

int cmd_export(const Args& args) {
  const std::string usage =
      "pumpsim export liggghts --mix ID --speed-m-s V --out DIR [options]\n"
      "       pumpsim export liggghts-slump --mix ID --out DIR [options]   (the slump test: see its --help)";
  const std::string description =
      "Writes the DEM pumping case of Hao et al. (2021, section 3.4.2) as a LIGGGHTS 3.8 input\n"
      "deck: in.pump, plug.data (the plug from pumpsim's seeded generator), pipe.stl and\n"
      "piston.stl, README.txt. Full scale by default (4 mm mortar particles, the glass's real\n"
      "modulus): meant for a cluster, `mpirun -np N liggghts -in in.pump`. Same pipe, plug and\n"
      "contact coefficients (data/contact_parameters.csv) as `pumpsim dem pump`; sjkr cohesion\n"
      "stands in for JKR (LIGGGHTS 3.8 has none), matched to EDEM's pull-off (docs/dem-pump.md).";
  const std::string examples =
      "  pumpsim export liggghts --mix B1 --speed-m-s 0.53 --out out/liggghts-B1\n"
      "  pumpsim export liggghts --mix B1 --speed-m-s 0.53 --out /tmp/small --mp-diameter-mm 10 "
      "--shear-modulus-scale 0.01 --plug-length-m 0.2 --end-time-s 0.002";
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    fmt::print("usage: {}\n\n{}\n\nexamples:\n{}\n", usage, description, examples);
    return args.empty() ? kExitUsage : kExitOk;
  }
  if (args[0] == "liggghts-slump") return cmd_export_liggghts_slump(args);
  if (args[0] != "liggghts")
    throw UsageError(fmt::format("unknown export format '{}'; expected: liggghts, liggghts-slump", args[0]));
  const dem::LiggghtsExportSpec defaults = dem::default_liggghts_export();
  po::options_description options("options");
  options.add_options()
      ("mix", po::value<std::string>()->required(), "mix id of data/mixes.csv (A1..C3)")
      ("speed-m-s", po::value<std::string>()->required(), "piston speed (the paper: 0.53 or 0.71)")
      ("out", po::value<std::string>()->required(), "output folder")
      ("mp-diameter-mm", po::value<std::string>()->default_value("4"), "mortar particle diameter (the paper: 4)")
      ("shear-modulus-scale", po::value<std::string>()->default_value("1"),
       "factor on the glass and steel moduli (1: the real glass, 1.97 GPa)")
      ("seed", po::value<std::string>()->default_value("1"), "random seed of the plug generator")
      ("plug-length-m", po::value<std::string>()->default_value("0.935"), "plug length (section 3.4.2)")
      ("piston-start-m", po::value<std::string>()->default_value("0"),
       "piston's starting position along the horizontal pipe (0: the inlet, as the paper)")
      ("solid-fraction", po::value<std::string>()->default_value(fmt::format("{}", defaults.setup.solid_fraction)),
       "share of the plug's volume filled by particles")
      ("end-time-s", po::value<std::string>(),
       "simulated time (default: until the plug's front reaches the top of the vertical pipe)")
      ("piston-ramp-s", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.piston_ramp_s)),
       "the piston's start-up speed ramp (as `dem pump`; 0: a step start)")
      ("rayleigh-fraction", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.rayleigh_fraction)),
       "time step as a fraction of the smallest particle's Rayleigh step (`dem pump`: 0.35)");
  add_wall_law_options(options, defaults.setup.layer);
  add_dem_table_options(options);
  po::variables_map vm;
  const Args rest(args.begin() + 1, args.end());
  if (!parse_args(rest, options, vm, usage, description, examples)) return kExitOk;
  dem::LiggghtsExportSpec spec = defaults;
  spec.setup.tables = dem_tables(vm);
  spec.setup.mix_id = vm["mix"].as<std::string>();
  spec.setup.piston_speed_m_s = quantity(vm, "speed-m-s", "m/s", 0.01, 10);
  spec.setup.reduction.mp_diameter_m = units::mm_to_m(quantity(vm, "mp-diameter-mm", "mm", 1, 50));
  spec.setup.reduction.shear_modulus_scale = quantity(vm, "shear-modulus-scale", "", 1e-6, 1);
  const double seed = quantity(vm, "seed", "", 0, 1e15);
  if (seed != static_cast<double>(static_cast<std::uint64_t>(seed)))
    throw UsageError(fmt::format("--seed: expected a whole number, got {}", seed));
  spec.setup.reduction.seed = static_cast<std::uint64_t>(seed);
  spec.setup.plug_length_m = quantity(vm, "plug-length-m", "m", 0.02, 3.2);
  spec.setup.piston_start_m = quantity(vm, "piston-start-m", "m", 0, 3.2);
  spec.setup.solid_fraction = quantity(vm, "solid-fraction", "", 0.05, 0.62);
  if (auto t = optional_quantity(vm, "end-time-s", "s", 1e-9, 100)) spec.end_time_s = *t;
  spec.piston_ramp_s = quantity(vm, "piston-ramp-s", "s", 0, 10);
  spec.rayleigh_fraction = quantity(vm, "rayleigh-fraction", "", 0.01, 1);
  spec.setup.layer = read_wall_law(vm);
  spec.out_dir = vm["out"].as<std::string>();
  const auto r = dem::export_liggghts(spec);
  fmt::print("wrote {} ({} particles, dt {:.3e} s, {} steps to {:.3f} s)\n", r.deck_path, r.particles,
             r.time_step_s, r.total_steps, r.end_time_s);
  return kExitOk;
}

}  // namespace pumpsim::cli
