#include "validation/diagnose/structure.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "validation/effects/effect.hpp"

namespace pumpsim {

const char* to_string(GroupBy by) { return by == GroupBy::Mix ? "mix" : "series"; }

std::vector<DataColumn> numeric_columns(const std::vector<Case>& cases, std::vector<std::string>* skipped) {
  std::vector<std::string> names = model_input_columns();
  if (!cases.empty())
    for (const auto& [name, value] : cases.front().covariates) {
      (void)value;
      if (name != "series") names.push_back(name);
    }
  std::vector<DataColumn> out;
  const auto& inputs = model_input_columns();
  for (const auto& name : names) {
    DataColumn column;
    column.name = name;
    column.model_input = std::find(inputs.begin(), inputs.end(), name) != inputs.end();
    bool complete = true;
    for (const auto& c : cases) {
      const auto v = data_column_value(c, name);
      if (!v) {
        complete = false;
        break;
      }
      column.values.push_back(*v);
    }
    if (!complete) {
      // Model inputs a table does not carry (density, e_ll) are not worth a line.
      if (skipped && !column.model_input) skipped->push_back(name + " (missing in some rows)");
      continue;
    }
    if (column.values.empty()) continue;
    const auto [lo, hi] = std::minmax_element(column.values.begin(), column.values.end());
    if (*hi - *lo <= 1e-12 * std::max(1.0, std::fabs(*hi))) {
      if (skipped) skipped->push_back(fmt::format("{} (constant, {:g})", name, *lo));
      continue;
    }
    out.push_back(std::move(column));
  }
  return out;
}

Grouping group_rows(const std::vector<Case>& cases, GroupBy by) {
  Grouping g;
  g.name = to_string(by);
  std::map<std::string, int> seen;
  for (const auto& c : cases) {
    std::string label;
    if (by == GroupBy::Mix) {
      label = c.concrete.mix_id;
    } else if (auto it = c.covariates.find("series"); it != c.covariates.end()) {
      label = fmt::format("{:g}", it->second);
    } else {
      label = c.concrete.mix_id.substr(0, 1);
    }
    auto [it, inserted] = seen.emplace(label, static_cast<int>(g.labels.size()));
    if (inserted) g.labels.push_back(label);
    g.index.push_back(it->second);
  }
  return g;
}

Grouping group_by_label(const std::vector<Case>& cases, const std::string& column) {
  Grouping g;
  g.name = column;
  std::map<std::string, int> seen;
  for (const auto& c : cases) {
    const auto it = c.labels.find(column);
    const std::string label = it == c.labels.end() ? std::string() : it->second;
    auto [at, inserted] = seen.emplace(label, static_cast<int>(g.labels.size()));
    if (inserted) g.labels.push_back(label);
    g.index.push_back(at->second);
  }
  return g;
}

std::vector<std::string> text_columns(const std::vector<Case>& cases) {
  std::vector<std::string> out;
  if (!cases.empty())
    for (const auto& [name, value] : cases.front().labels) {
      (void)value;
      out.push_back(name);
    }
  return out;
}

std::string structured_in(const StructureReport& r) {
  std::string out;
  for (const auto& t : r.ranked)
    if (t.p_adjusted < r.alpha) out += (out.empty() ? "" : ", ") + t.name;
  if (r.constant.p_two_sided < r.alpha) out += (out.empty() ? "" : " and ") + std::string("a constant part");
  return out;
}

StructureReport analyse_residual(const std::vector<double>& residual, const std::vector<DataColumn>& columns,
                                 const std::vector<Grouping>& groupings, int permutations,
                                 std::uint64_t seed, double alpha) {
  StructureReport out;
  out.permutations = permutations;
  out.seed = seed;
  out.alpha = alpha;
  std::vector<stats::StructureTest> tests;
  for (const auto& c : columns) {
    stats::StructureTest t;
    t.name = c.name;
    t.values = c.values;
    tests.push_back(std::move(t));
  }
  for (const auto& g : groupings) {
    const int k = static_cast<int>(g.labels.size());
    if (k < 2 || static_cast<int>(residual.size()) <= k) {
      out.skipped.push_back(fmt::format("grouping by {} ({} groups for {} rows: no within-group spread)",
                                        g.name, k, residual.size()));
      continue;
    }
    stats::StructureTest t;
    t.name = g.name;
    t.is_group = true;
    t.groups = g.index;
    t.group_count = k;
    tests.push_back(std::move(t));
  }
  out.ranked = stats::minp_permutation_tests(residual, tests, permutations, seed);
  std::stable_sort(out.ranked.begin(), out.ranked.end(), [](const auto& a, const auto& b) {
    if (a.p_adjusted != b.p_adjusted) return a.p_adjusted < b.p_adjusted;
    return a.r_squared > b.r_squared;
  });
  out.mean_residual = stats::mean(residual);
  out.constant = stats::one_sample_t_test(residual);

  std::vector<std::string> significant;
  for (const auto& r : out.ranked)
    if (r.p_adjusted < alpha) significant.push_back(r.name);
  const bool constant_part = out.constant.p_two_sided < alpha;
  out.is_noise = significant.empty() && !constant_part;
  if (out.is_noise) {
    out.verdict = fmt::format(
        "The residual is consistent with noise: no column or grouping explains it beyond chance "
        "(smallest family-wise p = {:.3g} over {} tests, {} permutations) and its mean {:+.2f} % is "
        "not significant (p = {:.3g}).",
        out.ranked.empty() ? 1.0 : out.ranked.front().p_adjusted, out.ranked.size(), permutations,
        100 * out.mean_residual, out.constant.p_two_sided);
  } else if ([&] {
               // Significant only because the table is large: every significant test explains under
               // 1 % of the residual's variance and the mean is under 5 % of its spread.
               const double spread = stats::standard_deviation(residual);
               if (constant_part && std::fabs(out.mean_residual) >= 0.05 * spread) return false;
               for (const auto& r : out.ranked)
                 if (r.p_adjusted < alpha && r.r_squared >= 0.01) return false;
               return true;
             }()) {
    double largest = 0;
    for (const auto& r : out.ranked) largest = std::max(largest, r.r_squared);
    out.small = true;
    out.verdict = fmt::format(
        "The residual carries structure that is statistically detectable ({} rows) but small: no column or "
        "grouping explains more than {:.2f} % of its variance, and its mean {:+.3f} % is under 5 % of its spread.",
        residual.size(), 100 * largest, 100 * out.mean_residual);
  } else {
    std::string what;
    if (constant_part)
      what = fmt::format("a constant part (mean {:+.2f} %, p = {:.3g})", 100 * out.mean_residual,
                         out.constant.p_two_sided);
    if (!significant.empty()) {
      std::string list;
      for (std::size_t i = 0; i < significant.size() && i < 5; ++i)
        list += (i ? ", " : "") + significant[i];
      if (significant.size() > 5) list += fmt::format(" and {} more", significant.size() - 5);
      what += fmt::format("{}structure in {} (family-wise p < {:g})", what.empty() ? "" : " and ", list,
                          alpha);
    }
    out.verdict = fmt::format("The residual is not noise: it carries {}.", what);
  }
  return out;
}

}  // namespace pumpsim
