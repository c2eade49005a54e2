// `pumpsim dem resume DIR`: continues a DEM run (dem pump, dem slump) from DIR/checkpoint. The
// checkpoint names the command that started the run; it runs again with --resume, so the same
// parser rebuilds the case (spec, walls' motions, observers) and the case loads the saved state in
// place of its fresh one (models/dem/output/checkpoint.hpp). The outputs are those of the
// uninterrupted run, bit for bit (same seed, same thread count: the thread count is in the state).
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

#include "models/dem/output/checkpoint.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/dem_flags.hpp"
#include "src/core/errors.hpp"
#include "src/io/output.hpp"

namespace pumpsim::cli {

int cmd_dem_resume(const Args& args) {
  po::options_description options("options");
  options.add_options()
      ("dir", po::value<std::string>(), "the output folder of the stopped run (holds checkpoint/)")
      ("checkpoint-minutes", po::value<std::string>(), "a new checkpoint interval (default: the run's own)")
      ("stop-at-step", po::value<std::string>(), "write a checkpoint at this step and stop again (exit 5)");
  po::positional_options_description positional;
  positional.add("dir", 1);
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim dem resume DIR [options]",
                  "Continues a `pumpsim dem pump` or `pumpsim dem slump` run that was stopped (SIGINT, SIGTERM,\n"
                  "--stop-at-step) or killed, from the checkpoint in DIR/checkpoint (written every\n"
                  "--checkpoint-minutes of wall time and when stopped), and finishes it, writing the same\n"
                  "outputs as an uninterrupted run with the same seed and thread count. The run's command is\n"
                  "read from DIR/checkpoint/checkpoint.json and run again in its working directory, with\n"
                  "--out DIR and --resume.",
                  "  pumpsim dem resume out/dem-pump-B1\n"
                  "  pumpsim dem resume out/slump-B1 --checkpoint-minutes 10",
                  &positional))
    return kExitOk;
  if (!vm.count("dir")) throw UsageError("the output folder of the run to resume is required: pumpsim dem resume DIR");
  const std::string dir = std::filesystem::absolute(vm["dir"].as<std::string>()).lexically_normal().string();
  const dem::CheckpointManifest m = dem::read_checkpoint_manifest(dem::checkpoint_folder(dir));
  const std::string manifest_path = join_path(dem::checkpoint_folder(dir), "checkpoint.json");
  if (m.command[0] != "dem" || (m.command[1] != "pump" && m.command[1] != "slump"))
    throw InputError(manifest_path, 0, 0,
                     fmt::format("\"command\" must start with \"dem\", \"pump\" or \"dem\", \"slump\"; it starts with "
                                 "\"{}\", \"{}\"",
                                 m.command[0], m.command[1]));
  // --out as the run had it when it still names DIR from the run's working directory (so that the
  // words, which go into the outputs' provenance, stay the same), else DIR (the folder moved).
  Args words = m.command;
  std::string saved_out;
  for (std::size_t i = 0; i + 1 < words.size(); ++i)
    if (words[i] == "--out") saved_out = words[i + 1];
  std::error_code ec;
  const std::filesystem::path saved_path = std::filesystem::path(m.working_directory) / saved_out;
  if (saved_out.empty() || !std::filesystem::equivalent(saved_path, dir, ec)) words = with_flag_value(words, "out", dir);
  words.emplace_back("--resume");
  for (const char* flag : {"checkpoint-minutes", "stop-at-step"})
    if (vm.count(flag)) words = with_flag_value(words, flag, vm[flag].as<std::string>());
  // Relative paths among the run's flags mean what they meant when it started.
  if (!m.working_directory.empty() && std::filesystem::is_directory(m.working_directory) &&
      ::chdir(m.working_directory.c_str()) != 0)
    throw std::runtime_error(fmt::format("cannot enter the run's working directory '{}'", m.working_directory));
  std::string shown;
  for (std::size_t i = 0; i < words.size(); ++i) shown += (i ? " " : "") + words[i];
  std::fprintf(stderr, "%s\n",
               fmt::format("resuming from step {} (t = {:.6g} s, {:.0f} s of wall time so far, checkpoint "
                           "written on: {}): pumpsim {}",
                           m.step, m.time_s, m.wall_seconds, m.reason, shown)
                   .c_str());
  return run(words);
}

}  // namespace pumpsim::cli
