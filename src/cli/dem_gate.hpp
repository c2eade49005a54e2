// No surprise DEM runs: before a command predicts with the dem model, count the cases that have
// no cached or bundled result (each would start a DEM run of minutes), say how many and roughly how
// long, and run them only when the user asked (--run-dem, or --model-option dem.cached_only=0).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "src/core/case.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim::cli {

// Wall time of one horizontal-stage DEM run on this machine's 2 cores (assumed from the bundled
// batch: the 18 rows of data/dem/pump_results took 53 min wall, about 3 min each).
inline constexpr double kDemRunMinutes = 3.0;

// The number of cases the dem model (with these options) has no cached or bundled result for;
// cases it refuses outright are not counted (they start no run).
int dem_runs_needed(const ModelOptions& dem_options, const DataTables& tables, const std::vector<Case>& cases);

// When `names` holds dem: unless the user set dem.cached_only, sets it to 1 without `run_dem`
// (and refuses, InfeasibleError, naming the count and the time, when runs would be needed) or to 0
// with it (printing the count and the time on stderr before anything starts). Returns whether DEM
// runs may start.
bool gate_dem_runs(const std::vector<std::string>& names, std::map<std::string, ModelOptions>& options_by_model,
                   const DataTables& tables, const std::vector<Case>& cases, bool run_dem, const std::string& command);

}  // namespace pumpsim::cli
