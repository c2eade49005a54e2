// `pumpsim import liggghts DIR`: a LIGGGHTS run of an exported deck back into pumpsim's summary.json.
#include <fmt/format.h>

#include "models/dem/export/liggghts.hpp"
#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::cli {

int cmd_import_liggghts_slump(const Args& args);  // cmd_export_slump.cpp

int cmd_import(const Args& args) {
  const std::string usage =
      "pumpsim import liggghts DIR [--out OUT]\n"
      "       pumpsim import liggghts-slump DIR [--out OUT]   (a run of `export liggghts-slump`: see its --help)";
  const std::string description =
      "Reads the run of a deck written by `pumpsim export liggghts` (DIR/pumpsim_case.json and the\n"
      "record DIR/post/pump.txt that the deck writes as it runs) and writes what `pumpsim dem pump`\n"
      "writes: summary.json (stage means of the piston pressure, the horizontal loss per metre, the\n"
      "layer's forces, particle-particle contacts), pressure.csv and the plots, into OUT (default: DIR).\n"
      "Bad or truncated input: exit 3 with file:line and what was expected, nothing written.";
  const std::string examples =
      "  pumpsim export liggghts --mix B1 --speed-m-s 0.53 --out out/lig-B1\n"
      "  (cd out/lig-B1 && mpirun -np 16 liggghts -in in.pump)\n"
      "  pumpsim import liggghts out/lig-B1";
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    fmt::print("usage: {}\n\n{}\n\nexamples:\n{}\n", usage, description, examples);
    return args.empty() ? kExitUsage : kExitOk;
  }
  if (args[0] == "liggghts-slump") return cmd_import_liggghts_slump(args);
  if (args[0] != "liggghts")
    throw UsageError(fmt::format("unknown import format '{}'; expected: liggghts, liggghts-slump", args[0]));
  po::options_description options("options");
  options.add_options()
      ("dir", po::value<std::string>()->required(), "the exported deck's folder, after its run")
      ("out", po::value<std::string>(), "where to write summary.json and the plots (default: DIR)");
  po::positional_options_description positional;
  positional.add("dir", 1);
  po::variables_map vm;
  const Args rest(args.begin() + 1, args.end());
  if (!parse_args(rest, options, vm, usage, description, examples, &positional)) return kExitOk;
  const std::string dir = vm["dir"].as<std::string>();
  const std::string out = vm.count("out") ? vm["out"].as<std::string>() : dir;
  const auto r = dem::import_liggghts(dir, out);
  fmt::print("wrote {} ({} rows to t = {:.4f} s): horizontal stage {:.5f} MPa, {:.5f} MPa/m\n", r.summary_path, r.rows,
             r.last_time_s, units::pa_to_mpa(r.horizontal_mean_pressure_Pa),
             units::pa_to_mpa(r.horizontal_loss_Pa_per_m));
  return kExitOk;
}

}  // namespace pumpsim::cli
