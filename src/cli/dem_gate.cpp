#include "src/cli/dem_gate.hpp"

#include <algorithm>
#include <cstdio>
#include <fmt/format.h>

#include "models/dem/pump/pump_model.hpp"
#include "src/core/errors.hpp"

namespace pumpsim::cli {

int dem_runs_needed(const ModelOptions& dem_options, const DataTables& tables, const std::vector<Case>& cases) {
  ModelOptions options = dem_options;
  options.erase("cached_only");
  const auto model = ModelRegistry::global().make("dem", options, tables);
  const auto* dem = dynamic_cast<const dem::DemPressureModel*>(model.get());
  if (!dem) return 0;
  int runs = 0;
  std::vector<std::string> seen;
  for (const auto& c : cases) {
    try {
      for (const dem::DemCacheKey& key : dem->cache_keys(c)) {  // the horizontal stage, and the whole case
        if (dem->cache().find(key).hit) continue;
        const std::string text = dem->cache().path_of(key);
        if (std::find(seen.begin(), seen.end(), text) != seen.end()) continue;
        seen.push_back(text);
        ++runs;
      }
    } catch (const std::exception&) {
      // refused before any run: no DEM time
    }
  }
  return runs;
}

bool gate_dem_runs(const std::vector<std::string>& names, std::map<std::string, ModelOptions>& options_by_model,
                   const DataTables& tables, const std::vector<Case>& cases, bool run_dem, const std::string& command) {
  if (std::find(names.begin(), names.end(), "dem") == names.end()) return false;
  ModelOptions& options = options_by_model["dem"];
  const auto explicit_choice = options.find("cached_only");
  const bool allowed = explicit_choice != options.end() ? explicit_choice->second == 0.0 : run_dem;
  const int runs = dem_runs_needed(options, tables, cases);
  if (runs > 0 && !allowed)
    throw InfeasibleError(fmt::format(
        "{} with dem would start {} DEM run{} (no cached or bundled result), about {:.0f} min each on 2 cores, "
        "{:.0f} min in all: pass --run-dem (or --model-option dem.cached_only=0) to run {}, or leave dem out",
        command, runs, runs == 1 ? "" : "s", kDemRunMinutes, runs * kDemRunMinutes, runs == 1 ? "it" : "them"));
  if (runs > 0)
    std::fprintf(stderr, "pumpsim %s: starting %d DEM run%s, about %.0f min each on 2 cores (%.0f min in all)\n",
                 command.c_str(), runs, runs == 1 ? "" : "s", kDemRunMinutes, runs * kDemRunMinutes);
  if (explicit_choice == options.end()) options["cached_only"] = allowed ? 0.0 : 1.0;
  return allowed;
}

}  // namespace pumpsim::cli
