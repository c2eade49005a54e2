// Residual structure: is a model's residual noise, or does it carry an effect? The relative
// residual (predicted - measured) / measured is tested against every numeric column of the data
// (model inputs and covariates), against groupings of the rows (mix, series, text columns), with the family-wise
// minP permutation adjustment (validation/stats.hpp), and for a constant part (t-test).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "src/core/case.hpp"
#include "validation/stats.hpp"

namespace pumpsim {

struct DataColumn {
  std::string name;
  bool model_input = false;  // a column the models read (flow, rheology...) or a covariate
  std::vector<double> values;
};

// Every numeric column present in all rows (model inputs first, then covariates in header order
// of the first row). Columns missing in some row or constant over the rows go to `skipped` with
// the reason.
std::vector<DataColumn> numeric_columns(const std::vector<Case>& cases, std::vector<std::string>* skipped);

enum class GroupBy { Mix, Series };
const char* to_string(GroupBy by);

struct Grouping {
  std::string name;                 // "mix", "series"
  std::vector<int> index;           // per row, 0..labels.size()-1
  std::vector<std::string> labels;  // in order of first appearance
};
// Mix: the mix id. Series: a covariate column named "series" when the data has one, else the
// first letter of the mix id (A1, A2 -> A).
Grouping group_rows(const std::vector<Case>& cases, GroupBy by);
// The rows grouped by a text column of the data (Case::labels); a blank cell is the level "".
Grouping group_by_label(const std::vector<Case>& cases, const std::string& column);
// The text columns of the rows (from the first row, in header-name order).
std::vector<std::string> text_columns(const std::vector<Case>& cases);

struct StructureReport {
  std::vector<stats::StructureTestResult> ranked;  // by adjusted p, then by share explained
  stats::TTest constant;                           // mean relative residual = 0 ?
  double mean_residual = 0;                        // mean relative residual (fraction)
  int permutations = 0;
  std::uint64_t seed = 0;  // of the permutation stream (the same for every residual of a diagnosis)
  double alpha = 0.05;
  bool is_noise = false;   // no test and no constant part significant at alpha
  bool small = false;      // significant, but every significant part negligible in size
  std::string verdict;     // one plain sentence
  std::vector<std::string> skipped;
};

// What a residual is structured in, in words: the significant columns and groupings (and "a
// constant part"), e.g. "flow_m3h, velocity_m_s"; "" for noise.
std::string structured_in(const StructureReport& r);

// residual: relative residual per row (fraction). Groupings with a single group or one row per
// group are skipped.
StructureReport analyse_residual(const std::vector<double>& residual, const std::vector<DataColumn>& columns,
                                 const std::vector<Grouping>& groupings, int permutations,
                                 std::uint64_t seed, double alpha = 0.05);

}  // namespace pumpsim
