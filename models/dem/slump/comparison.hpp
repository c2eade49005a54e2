// The slump comparison table: per mix and quantity (slump, slump-flow), the measured value
// (Table 5, data/mixes.csv), the paper's DEM (Table 8, data/reference_slump.csv) and pumpsim's
// DEM, with relative errors, and the mix's numeric properties as covariates. One row per
// (mix, quantity), so that a residual analysis (pumpsim diagnose) can read it as it reads the
// 18 pumping rows: `measured_mm` against `pumpsim_dem_mm`, grouped by mix, tested against the
// covariate columns. Schema (README section dem-slump):
//   mix_id, quantity (slump | slump_flow), measured_mm, paper_dem_mm, pumpsim_dem_mm,
//   pumpsim_error_percent, paper_dem_error_percent, particles, mp_diameter_mm,
//   shear_modulus_scale, seed, flow_stopped (0/1), coarse_aggregate_kg_m3, binder_kg_m3,
//   water_kg_m3, w_c, surface_energy_J_m2, source
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "src/core/mix.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::dem {

struct SlumpComparisonRow {
  std::string mix_id;
  std::string quantity;  // "slump" or "slump_flow"
  double measured_m = 0;
  std::optional<double> paper_dem_m;
  double pumpsim_dem_m = 0;
  long particles = 0;
  double mp_diameter_m = 0, shear_modulus_scale = 0;
  long seed = 0;
  bool flow_stopped = false;
  // covariates
  double coarse_aggregate_kg_m3 = 0, binder_kg_m3 = 0, water_kg_m3 = 0, w_c = 0;
  std::optional<double> surface_energy_J_m2;
  std::string source;

  double pumpsim_error_percent() const { return 100 * (pumpsim_dem_m - measured_m) / measured_m; }
  std::optional<double> paper_dem_error_percent() const;
};

// What one pumpsim run gives for a mix.
struct SlumpRunFigures {
  std::string mix_id;
  double slump_m = 0, slump_flow_m = 0;
  long particles = 0;
  double mp_diameter_m = 0, shear_modulus_scale = 0;
  long seed = 0;
  bool flow_stopped = false;
};

// Two rows (slump, slump-flow) for a run, with the measured values of the mix and the paper's
// DEM result if it has one. Throws InputError naming data/mixes.csv when the mix has no measured
// slump or slump-flow.
std::vector<SlumpComparisonRow> comparison_rows(const SlumpRunFigures& run, const Mix& mix,
                                                const std::vector<SlumpReference>& paper);

std::string comparison_csv(const std::vector<SlumpComparisonRow>& rows);
// Reads the table back with its schema checked (InputError naming file, line, column).
std::vector<SlumpComparisonRow> load_slump_comparison(const std::string& path);

// Mean absolute relative error (percent) of pumpsim's and the paper's DEM per quantity.
struct SlumpErrorSummary {
  std::string quantity;
  int n = 0;
  double pumpsim_mape_percent = 0, pumpsim_bias_percent = 0;
  int paper_n = 0;
  double paper_mape_percent = 0;
};
std::vector<SlumpErrorSummary> summarize_errors(const std::vector<SlumpComparisonRow>& rows);

}  // namespace pumpsim::dem
