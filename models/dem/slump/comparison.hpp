// The slump comparison table: per mix and quantity (slump, slump-flow), the measured value
// (Table 5, data/mixes.csv), the paper's DEM (Table 8, data/reference_slump.csv) and pumpsim's
// DEM, with relative errors, and the mix's numeric properties as covariates. One row per
// (mix, quantity), so that a residual analysis (pumpsim diagnose) can read it as it reads the
// 18 pumping rows: `measured_mm` against `pumpsim_dem_mm`, grouped by mix, tested against the
// covariate columns. Schema (docs/dem-slump.md):
//   mix_id, quantity (slump | slump_flow), measured_mm, paper_dem_mm, pumpsim_dem_mm,
//   pumpsim_error_percent, paper_dem_error_percent, particles, mp_diameter_mm,
//   shear_modulus_scale, seed, fills, fill_range_mm, cone_scale, flow_stopped (0/1), coarse_aggregate_kg_m3,
//   binder_kg_m3, water_kg_m3, w_c, surface_energy_J_m2, source
// A row of several fills (`fills` > 1: packings drawn at seeds seed, seed + 1, ...) holds their mean,
// and fill_range_mm the largest minus the smallest of the fills' values (0 for one fill); a table
// without the two columns (written before fills) is of one fill a row.
// paper_dem_mm, paper_dem_error_percent and surface_energy_J_m2 may be blank (a mix the paper has
// no DEM result or surface energy for). The loader checks the schema, that each stored error is
// the one its row's values give, and that the cone is the standard one (cone_scale 1) or says
// otherwise: a scaled cone's result is not comparable with Table 5 (is_standard_cone()).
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
  long seed = 0;          // of the first fill
  int fills = 1;          // fills averaged (seeds seed ... seed + fills - 1)
  double fill_range_m = 0;  // largest - smallest of the fills' values
  double cone_scale = 1;  // 1: the GB/T 50080 cone; other values are quick checks, not comparable
  bool flow_stopped = false;
  // covariates
  double coarse_aggregate_kg_m3 = 0, binder_kg_m3 = 0, water_kg_m3 = 0, w_c = 0;
  std::optional<double> surface_energy_J_m2;
  std::string source;
  // The errors as a table stored them (set by load_slump_comparison): a row read back and written
  // again keeps its digits, not an error recomputed from the 0.1 mm rounded values.
  std::optional<double> stored_pumpsim_error_percent, stored_paper_dem_error_percent;

  double pumpsim_error_percent() const;
  std::optional<double> paper_dem_error_percent() const;
  bool is_standard_cone() const { return cone_scale == 1; }
};

// What pumpsim gives for a mix: one fill's figures, or the mean of several (figures_over_fills).
struct SlumpRunFigures {
  std::string mix_id;
  double slump_m = 0, slump_flow_m = 0;
  long particles = 0;
  double mp_diameter_m = 0, shear_modulus_scale = 0;
  long seed = 0;
  int fills = 1;
  double slump_range_m = 0, slump_flow_range_m = 0;  // largest - smallest over the fills
  double cone_scale = 1;
  bool flow_stopped = false;
  // What made the figures, for the source column: the command line, the commit (a --source-note),
  // the reduction. Must not hold a double quote (the CSV cell is quoted).
  std::string provenance;
};

// One fill of the cone (a packing drawn at its own seed), as the table needs it.
struct SlumpFill {
  long seed = 0;
  double slump_m = 0, slump_flow_m = 0;
  long particles = 0;
  bool flow_stopped = false;
  // The slump-flow's two diameters (GB/T 50080 takes their mean when they differ by less than
  // 50 mm), for the fills' record (fills.json); the figures over fills do not use them.
  double largest_diameter_m = 0, perpendicular_diameter_m = 0;
};

// A mix's figures over its fills, in the order run: the mean slump and slump-flow, the range
// (largest - smallest) of each, the mean particle count (rounded), the first fill's seed,
// flow_stopped when every fill's flow stopped; the rest (mix, reduction, cone, provenance) from
// `base`. Throws UsageError for no fills or fills whose seeds do not follow on from the first.
SlumpRunFigures figures_over_fills(const std::vector<SlumpFill>& fills, SlumpRunFigures base);

// Two rows (slump, slump-flow) for a run, with the measured values of the mix and the paper's
// DEM result if it has one. Throws InputError naming the mix table (`mixes_file`) when the mix has
// no measured slump or slump-flow.
std::vector<SlumpComparisonRow> comparison_rows(const SlumpRunFigures& run, const Mix& mix, const std::string& mixes_file,
                                                const std::vector<SlumpReference>& paper);

std::string comparison_csv(const std::vector<SlumpComparisonRow>& rows);
// Reads the table back with its schema checked (InputError naming file, line, column): unknown or
// missing columns, ranges, duplicate (mix_id, quantity), an error column that disagrees with its
// row's values by more than the rounding of the file.
std::vector<SlumpComparisonRow> load_slump_comparison(const std::string& path);

// `existing` with the mixes of `fresh` replaced by fresh's rows (in place), the other fresh rows
// appended: to finish an interrupted batch into the same table (`--merge-table`).
std::vector<SlumpComparisonRow> merge_comparison_rows(const std::vector<SlumpComparisonRow>& existing,
                                                      const std::vector<SlumpComparisonRow>& fresh);

// Error metrics (percent, (DEM - measured) / measured) of pumpsim's and the paper's DEM per
// quantity, over the rows of the standard cone.
struct SlumpErrorSummary {
  std::string quantity;
  int n = 0;
  double pumpsim_mape_percent = 0, pumpsim_bias_percent = 0, pumpsim_max_abs_percent = 0;
  std::string pumpsim_max_mix;
  int paper_n = 0;
  double paper_mape_percent = 0, paper_bias_percent = 0, paper_max_abs_percent = 0;
  std::string paper_max_mix;
};
std::vector<SlumpErrorSummary> summarize_errors(const std::vector<SlumpComparisonRow>& rows);

// The table as Markdown, one line per mix (slump and slump-flow: measured, the paper's DEM and its
// error, pumpsim's DEM and its error), then the error metrics of both DEM columns.
std::string comparison_markdown(const std::vector<SlumpComparisonRow>& rows);

}  // namespace pumpsim::dem
