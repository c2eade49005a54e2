// The residual loop: residual -> structure -> candidate effects -> honest selection -> corrected
// model. The method (docs/closed-loop.md):
//  1. The base model's relative residual (measured - predicted) / measured on every row.
//  2. Its structure against every numeric column and grouping (structure.hpp).
//  3. Candidates: every library effect the model responds to, and, for the most telling columns,
//     a term linear in the column (covariate_linear) and the column acting through each model
//     input the model responds to (covariate_via); then pairs of the three best singles.
//  4. Each fitted by least squares on the log residuals (fit.hpp) and compared by its
//     leave-group-out cross-validated MAPE (folds in parallel), AICc as a second opinion. The best
//     is kept only if its per-fold errors beat the base model's by a one-sided paired t-test,
//     Bonferroni-corrected over the candidates tried; among candidates within one standard error
//     of the best (a tie), the one with fewest parameters is chosen.
#pragma once
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/core/case.hpp"
#include "src/core/pressure_model.hpp"
#include "validation/diagnose/dem_evidence.hpp"
#include "validation/diagnose/fit.hpp"
#include "validation/diagnose/structure.hpp"
#include "validation/domain.hpp"
#include "validation/metrics.hpp"
#include "validation/report_slump.hpp"

namespace pumpsim {

struct DiagnoseOptions {
  GroupBy cv_groups = GroupBy::Mix;
  int permutations = 999;
  std::uint64_t seed = 1;
  // Tables with more rows are diagnosed on a random sample of this many rows (structure tests,
  // fits, cross-validation); the chosen correction is then refitted on every row.
  std::size_t sample_rows = 2000;
  int max_folds = 10;        // more groups than this are merged into this many folds
  int covariate_columns = 3; // columns (most telling first) that get covariate candidates
  bool pairs = true;
  double alpha = 0.05;
  std::vector<std::string> effect_kinds;  // library kinds to try; empty: all
  std::function<void(const std::string&)> progress;  // called with one line per step
};

inline constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();

struct CandidateResult {
  Candidate candidate;
  FitResult fit;                        // on the working sample
  double fit_mape_percent = kNotComputed;
  double cv_mape_percent = kNotComputed;
  double aicc = kNotComputed;
  std::vector<double> fold_errors_percent;  // mean |relative error| of each held-out fold
  double p_vs_base = 1;                 // Bonferroni-adjusted, one-sided
  bool ties_with_best = false;          // within one standard error of the best candidate
  bool same_predictions_as_best = false;
  std::string note;
};

struct Diagnosis {
  std::string model;          // the base model
  std::string data_file;
  std::size_t rows = 0;
  std::size_t sample_size = 0;  // rows used for structure, fits and CV
  std::vector<std::string> row_ids, mix_ids;
  std::vector<double> measured_Pa_per_m, before_Pa_per_m, after_Pa_per_m;
  ErrorMetrics before, after;   // on every row
  double before_cv_mape_percent = kNotComputed, after_cv_mape_percent = kNotComputed;
  std::string cv_grouping;      // "leave one mix out (9 folds)"
  int folds = 0;
  std::string second_grouping;  // the other grouping, for a harder look
  double before_cv2_mape_percent = kNotComputed, after_cv2_mape_percent = kNotComputed;
  StructureReport before_structure, after_structure;
  std::vector<DataColumn> columns;       // every row
  std::vector<CandidateResult> candidates;  // ranked by cross-validated MAPE, "none" included
  int chosen = -1;                       // index in candidates; -1: no effect is supported
  std::vector<std::string> ties;         // candidates that explain the data as well as the chosen
  std::vector<std::string> not_applicable;  // candidates skipped, with why
  std::vector<std::string> notes;
  // What the reduced DEM sees (--dem-summary, or the cached B1 result), quoted in the report.
  std::optional<DemEvidence> dem_evidence;
  FitResult final_fit;                   // the chosen candidate refitted on every row
  Candidate chosen_candidate;
  std::shared_ptr<const PressureModel> corrected;  // the base model when no effect is supported
  // The DEM slump rows (--slump-table), analysed apart: a slump is not a pressure loss.
  std::optional<SlumpResidualAnalysis> slump;
  Domain domain;  // the range of every model input over the rows (written to corrected_model.json)
};

Diagnosis diagnose(const std::shared_ptr<const PressureModel>& base, const std::vector<MeasuredCase>& rows,
                   const DiagnoseOptions& options);

}  // namespace pumpsim
