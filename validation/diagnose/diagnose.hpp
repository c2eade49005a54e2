// The residual loop: residual -> structure -> candidate effects -> honest selection -> corrected
// model, by forward selection. The method (docs/closed-loop.md):
//  1. The base model's relative residual (predicted - measured) / measured on every row (negative:
//     the model predicts too low; the bias is its mean). One sign, everywhere.
//  2. Its structure against every numeric column, the mix / series groupings and every text column
//     of the data (one-way ANOVA), in one permutation minP family (structure.hpp); every residual
//     is tested with the same permutation stream (the same residual gets the same p).
//  3. Candidates: every library effect the model responds to; for the most telling columns a term
//     linear in the column (covariate_linear) and the column acting through each model input
//     (covariate_via); for each text column a factor per level on the wall stress (group_factor);
//     in the first step also pairs of the three best singles.
//  4. Each fitted by least squares on the log residuals (fit.hpp) and compared by its
//     leave-group-out cross-validated MAPE (every parameter refitted in every fold; a level's
//     factor only from the training folds' rows of that level). The best is kept only if its
//     per-fold errors beat the current model's by a one-sided paired t-test, Bonferroni-corrected
//     over every candidate tried in every step so far, with every parameter inside its declared
//     physical range; among ties (within one standard error) the one with fewest parameters.
//  5. Forward selection: the kept effect is added to the model, its residual tested again, and the
//     next effect searched on top (all parameters refitted jointly), until the residual is noise,
//     no candidate is supported, or the rows cannot carry more parameters.
//  6. Outliers: rows whose residual under the selected model lies more than kOutlierCutoff robust
//     standard deviations (1.4826 MAD) from the median are named; the search is run again without
//     them, and the model kept is the one fitted without them (both shown).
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
  int max_steps = 4;         // forward-selection steps at most
  bool outliers = true;      // name outliers and search again without them
  std::function<void(const std::string&)> progress;  // called with one line per step
};

// The robust outlier rule: |r - median(r)| > kOutlierCutoff x max(1.4826 MAD(r), kOutlierFloor),
// r the relative residual of the selected model (Iglewicz and Hoaglin's modified z-score > 3.5).
inline constexpr double kOutlierCutoff = 3.5;
// Assumed: no residual within 0.1 % of the median is an outlier, however small the MAD (a model
// that fits to round-off would otherwise flag every row).
inline constexpr double kOutlierFloor = 1e-3;
// A level of a text column with fewer rows than this gets no factor of its own (factor 1), said.
inline constexpr int kMinRowsPerLevel = 3;
// The one sign convention of the diagnosis (rows.csv, the report, the structure tests, the bias).
inline constexpr const char* kResidualConvention =
    "residual = (predicted - measured) / measured: negative where the model predicts too low; the bias is the "
    "mean residual";
// The outlier rule in words, for the report.
std::string outlier_rule();

inline constexpr double kNotComputed = std::numeric_limits<double>::quiet_NaN();

struct CandidateResult {
  Candidate candidate;
  std::vector<std::vector<double>> starts;  // where its fit starts (empty: the parameters' own)
  FitResult fit;                        // on the working sample
  double fit_mape_percent = kNotComputed;
  double cv_mape_percent = kNotComputed;
  double aicc = kNotComputed;
  std::vector<double> fold_errors_percent;  // mean |relative error| of each held-out fold
  double p_vs_base = 1;                 // vs the step's current model; Bonferroni over all tried so far
  bool out_of_range = false;            // a parameter outside its declared physical range: not kept
  bool unidentified = false;            // a parameter fixed by another (collapsed or moving with it): not kept
  bool ties_with_best = false;          // within one standard error of the best candidate
  bool same_predictions_as_best = false;
  std::string note;
};

// One forward-selection step: the effect added, the whole model after it, its CV error and what
// structure remains in its residual.
struct SelectionStep {
  std::string added;                 // the effect added in this step
  Candidate model;                   // every effect so far, in order
  FitResult fit;                     // all parameters, refitted jointly on the working rows
  double fit_mape_percent = kNotComputed, cv_mape_percent = kNotComputed;
  double previous_cv_mape_percent = kNotComputed;
  double p_vs_previous = 1;          // Bonferroni over every candidate tried up to this step
  int tried_so_far = 0;
  StructureReport remaining;         // the residual after this step
};

// A search on one set of rows (every row, or every row but the outliers).
struct Selection {
  std::vector<std::size_t> rows;     // indices into the working rows
  std::string cv_grouping;
  int folds = 0;
  double base_cv_mape_percent = kNotComputed;
  StructureReport base_structure;
  std::vector<CandidateResult> first_candidates;  // step 1, ranked, "none" included
  int first_chosen = -1;
  std::vector<std::string> first_ties, not_applicable, notes;
  std::vector<SelectionStep> steps;  // the effects kept, in order
  std::string stop_reason;           // why the search stopped
  Candidate model;                   // every effect kept (none: empty)
  FitResult fit;                     // on these rows
  double cv_mape_percent = kNotComputed;
  StructureReport final_structure;
};

struct OutlierRow {
  std::size_t row = 0;               // index into the table
  std::string test_id, mix_id;
  double measured_Pa_per_m = 0, predicted_Pa_per_m = 0;
  double residual = 0;               // (predicted - measured) / measured under the model they were found with
  double robust_z = 0;               // (r - median) / (1.4826 MAD)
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
  // The first step of the kept search:
  std::vector<CandidateResult> candidates;  // ranked by cross-validated MAPE, "none" included
  int chosen = -1;                       // index in candidates; -1: no effect is supported
  std::vector<std::string> ties;         // candidates that explain the data as well as the chosen
  std::vector<std::string> not_applicable;  // candidates skipped, with why
  std::vector<std::string> notes;
  std::vector<SelectionStep> steps;      // forward selection (the kept search)
  std::string stop_reason;
  // Outliers by the robust rule, found under the search on every row; when there are any, the
  // search without them is the kept one and `with_outliers` is the search on every row.
  std::vector<OutlierRow> outliers;
  double outlier_median = 0, outlier_mad_sigma = 0;  // of the residual the rule was applied to
  std::optional<Selection> with_outliers;
  std::vector<std::string> text_groupings;  // text columns of the data, tested as groupings
  // What the reduced DEM sees (--dem-summary, or the cached B1 result), quoted in the report.
  std::optional<DemEvidence> dem_evidence;
  FitResult final_fit;                   // the kept model (every step's effect) refitted on every row
  Candidate chosen_candidate;            // every effect kept, in order (the first step's chosen first)
  std::shared_ptr<const PressureModel> corrected;  // the base model when no effect is supported
  // The DEM slump rows (--slump-table), analysed apart: a slump is not a pressure loss.
  std::optional<SlumpResidualAnalysis> slump;
  Domain domain;  // the range of every model input over the rows (written to corrected_model.json)
};

// The levels of a text column with at least kMinRowsPerLevel of the given rows (first appearance
// first); `dropped` (if given) gets the others with their row counts.
std::vector<std::string> fitted_levels(const std::vector<Case>& cases, const std::vector<std::size_t>& rows,
                                       const std::string& column,
                                       std::vector<std::pair<std::string, int>>* dropped);
// The candidate with each grouping effect reduced to the levels these rows can fit; the others
// get factor 1 (how a fold's fit never sees the held-out rows of a level). `start` is mapped.
Candidate restrict_levels(const Candidate& cand, const std::vector<Case>& cases, const std::vector<std::size_t>& rows,
                          std::vector<double>* start);

Diagnosis diagnose(const std::shared_ptr<const PressureModel>& base, const std::vector<MeasuredCase>& rows,
                   const DiagnoseOptions& options);

}  // namespace pumpsim
