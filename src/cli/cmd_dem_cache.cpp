// `pumpsim dem cache`: what the DEM result cache holds (models/dem/cache/result_cache.hpp).
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "models/dem/cache/result_cache.hpp"
#include "models/dem/pump/pump_model.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/core/errors.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::cli {

namespace {
// Copies the cache's results for every row of the bundled pumping test (the default dem model) to
// the bundled folder, replacing it whole; refuses, writing nothing, when a row has no result.
int bundle_results(const dem::DemResultCache& cache, std::shared_ptr<const dem::DemTables> tables) {
  const auto model =
      dem::DemPressureModel::make_with_cache({}, std::move(tables), std::make_shared<dem::DemResultCache>(cache.dir(), ""));
  std::vector<std::string> files, missing;
  for (const auto& row : load_measurements(data_path("pumping_test.csv"))) {
    const auto key = model->cache_key(row.to_case());
    const auto found = cache.find(key);
    if (found.hit && found.hit->path == cache.path_of(key))
      files.push_back(found.hit->path);
    else
      missing.push_back(row.test_id);
  }
  if (!missing.empty())
    throw InfeasibleError(fmt::format("{} of {} rows have no result in {} ({}): run scripts/dem_pump_batch.sh first; "
                                      "nothing written", missing.size(), missing.size() + files.size(), cache.dir(),
                                      fmt::format("{}", fmt::join(missing, ", "))));
  const std::string& target = cache.bundled_dir();
  const std::string staging = target + ".tmp";
  std::filesystem::remove_all(staging);
  ensure_directory(staging);
  for (const auto& f : files)
    std::filesystem::copy_file(f, staging + "/" + std::filesystem::path(f).filename().string());
  std::filesystem::remove_all(target);
  std::filesystem::rename(staging, target);
  fmt::print("bundled {} results (every row of data/pumping_test.csv) from {} into {}\n", files.size(), cache.dir(),
             target);
  return kExitOk;
}
}  // namespace

int cmd_dem_cache(const Args& args) {
  po::options_description options("options");
  options.add_options()
      ("list", po::bool_switch(), "print every cached result: mix, speed, reduction, horizontal loss, date")
      ("clear", po::bool_switch(), "remove every cached result (and left-over temporary files)")
      ("bundle", po::bool_switch(),
       "copy the cached results of every row of the bundled pumping test (the dem model's defaults) to "
       "data/dem/pump_results, replacing what is there (refused, nothing written, if a row has none)")
      ("bundled", po::bool_switch(),
       "with --list: list the results that come with pumpsim (data/dem/pump_results, read-only, used when the "
       "cache has no file for a case) instead of the cache")
      ("dir", po::value<std::string>()->value_name("DIR"),
       "the cache folder (default: $PUMPSIM_CACHE_DIR if set, else out/cache/dem under the working directory)");
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim dem cache --list [--bundled] | --clear | --bundle [--dir DIR]",
                  "The cache of DEM results that the `dem` model (pumpsim predict/validate --models dem) fills:\n"
                  "one JSON file per result, named by a hash of everything that determines it (the mix's data\n"
                  "rows and contact parameters, the piston speed, the reduction, the plug and span settings, the\n"
                  "cache schema), holding the pump summary JSON and the key in clear. A changed input is a new\n"
                  "file; a file that does not match its key or does not parse is reported and recomputed.\n"
                  "Folder: --dir, else $PUMPSIM_CACHE_DIR, else out/cache/dem (docs/dem-model.md). When the\n"
                  "folder has no file for a case, the bundled results (data/dem/pump_results, written by\n"
                  "scripts/dem_pump_batch.sh --bundle) are read; --clear never touches them.",
                  "  pumpsim dem cache --list\n"
                  "  pumpsim dem cache --list --bundled\n"
                  "  pumpsim dem cache --list --dir /tmp/dem-cache\n"
                  "  pumpsim dem cache --clear"))
    return kExitOk;
  const bool list = vm["list"].as<bool>(), clear = vm["clear"].as<bool>(), bundle = vm["bundle"].as<bool>();
  if (int(list) + int(clear) + int(bundle) != 1) throw UsageError("give one of --list, --clear or --bundle");
  const bool bundled = vm["bundled"].as<bool>();
  if (bundled && !list) throw UsageError("--bundled goes with --list (the bundled results are never cleared)");
  const dem::DemResultCache cache(vm.count("dir") ? vm["dir"].as<std::string>() : dem::default_dem_cache_dir());
  if (bundle) return bundle_results(cache, dem_tables(vm));
  if (clear) {
    const std::size_t removed = cache.clear();
    fmt::print("removed {} file{} from {}\n", removed, removed == 1 ? "" : "s", cache.dir());
    return kExitOk;
  }
  const auto entries = bundled ? cache.list_bundled() : cache.list();
  const std::string& folder = bundled ? cache.bundled_dir() : cache.dir();
  const std::size_t bundled_count = bundled ? 0 : cache.list_bundled().size();
  const std::string bundled_line =
      bundled_count ? fmt::format("bundled: {} file{} in {} (read when the cache has none for a case; "
                                  "`pumpsim dem cache --list --bundled`)\n",
                                  bundled_count, bundled_count == 1 ? "" : "s", cache.bundled_dir())
                    : std::string();
  if (entries.empty()) {
    fmt::print("no {} DEM results in {}\n{}", bundled ? "bundled" : "cached", folder, bundled_line);
    return kExitOk;
  }
  fmt::print("DEM results {} {}:\n", bundled ? "bundled in" : "cached in", folder);
  fmt::print("{:<16}  {:<4} {:>9} {:>8} {:>7} {:>10} {:>12}  {:<20}  {}\n", "key", "mix", "speed m/s", "plug m",
             "end s", "particles", "loss MPa/m", "date (UTC)", "reduction");
  std::size_t bad = 0;
  for (const auto& e : entries) {
    const std::string name = e.path.substr(e.path.find_last_of('/') + 1);
    if (!e.problem.empty()) {
      ++bad;
      fmt::print("{:<16}  not used: {}\n", name, e.problem);
      continue;
    }
    fmt::print("{:<16}  {:<4} {:>9.4f} {:>8.3f} {:>7.3f} {:>10} {:>12.5f}  {:<20}  {}\n", name.substr(0, 16), e.mix_id,
               e.piston_speed_m_s, e.plug_length_m, e.end_time_s, e.particles, e.horizontal_loss_MPa_per_m,
               e.created_utc, e.reduction);
  }
  fmt::print("{} result{}", entries.size() - bad, entries.size() - bad == 1 ? "" : "s");
  if (bad) fmt::print(", {} file{} not used (recomputed when asked for)", bad, bad == 1 ? "" : "s");
  fmt::print("\n{}", bundled_line);
  return kExitOk;
}

}  // namespace pumpsim::cli
