// The outputs of one mix's slump test (models/dem/slump), written into its folder:
//   summary.json  the slump and slump-flow, the comparison rows (measured, the paper's DEM), the
//                 stages, particles, timings, reduction, contact model, cone
//   history.csv   the time series (slump_history_csv, slump_case.hpp)
//   profile.csv   the surface profile along the diameter
//   the profile and energy plots (gnuplot, src/io/plot.hpp)
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/dem/slump/comparison.hpp"
#include "models/dem/slump/slump_case.hpp"

namespace pumpsim::dem {

nlohmann::json slump_summary_json(const SlumpResult& r, const SlumpSpec& spec, const std::vector<SlumpComparisonRow>& rows);
std::string slump_profile_csv(const SlumpResult& r);
// The final spread's diameter along each direction scanned: direction_deg, diameter_mm.
std::string slump_spread_csv(const SlumpResult& r);
// profile, spread (the diameter by direction, with the slump-flow and the measured one of `rows`),
// history and energy plots.
void write_slump_plots(const SlumpResult& r, const std::vector<SlumpComparisonRow>& rows, const std::string& folder);
// All of the above into folder (made if missing; each file written atomically).
void write_slump_outputs(const SlumpResult& r, const SlumpSpec& spec, const std::vector<SlumpComparisonRow>& rows,
                         const std::string& folder);

}  // namespace pumpsim::dem
