#include "validation/report_slump.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <map>
#include <optional>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "validation/metrics.hpp"
#include "validation/stats.hpp"

namespace pumpsim {

SlumpSection load_slump_section(const std::string& file) {
  SlumpSection s;
  s.file = file;
  s.rows = dem::load_slump_comparison(file);
  if (std::none_of(s.rows.begin(), s.rows.end(), [](const auto& r) { return r.is_standard_cone(); }))
    throw InputError(file, 0, 0,
                     "the slump table has no row of the standard cone (cone_scale 1): a scaled cone's slump is not "
                     "comparable with the measured one (Table 5)");
  s.errors = dem::summarize_errors(s.rows);
  for (const auto& r : s.rows)
    if (std::find(s.sources.begin(), s.sources.end(), r.source) == s.sources.end()) s.sources.push_back(r.source);
  return s;
}

std::string slump_section_markdown(const SlumpSection& s) {
  std::string md = "\n## Slump test (DEM)\n\n";
  std::map<std::string, int> mixes;
  for (const auto& r : s.rows) mixes[r.mix_id] += 1;
  md += fmt::format(
      "The paper's check of its contact parameters (sections 3.4.1, 4.1): the slump test in the DEM against the "
      "measured slump and slump-flow (Table 5), beside the paper's own DEM (Table 8, **the paper's numbers**). "
      "pumpsim's DEM is `pumpsim dem slump` (docs/dem-slump.md), read from `{}` ({} mixes). Slumps and "
      "spreads in mm; errors (DEM - measured) / measured.\n\n",
      s.file, mixes.size());
  md += dem::comparison_markdown(s.rows);
  md += "\nMAPE: mean |error|; bias: mean signed error; largest: the largest |error| and its mix.";
  if (mixes.size() < 9)
    md += fmt::format(" The table holds {} of the nine mixes: the metrics are over those only.", mixes.size());
  md += "\n\nSource of the rows:\n\n";
  for (const auto& src : s.sources) md += fmt::format("- {}\n", src);
  return md;
}

nlohmann::json slump_section_json(const SlumpSection& s) {
  nlohmann::json j;
  j["file"] = s.file;
  j["rows"] = nlohmann::json::array();
  for (const auto& r : s.rows) {
    nlohmann::json row = {{"mix_id", r.mix_id},
                          {"quantity", r.quantity},
                          {"measured_mm", units::m_to_mm(r.measured_m)},
                          {"pumpsim_dem_mm", units::m_to_mm(r.pumpsim_dem_m)},
                          {"pumpsim_error_percent", r.pumpsim_error_percent()},
                          {"paper_dem_mm", r.paper_dem_m ? nlohmann::json(units::m_to_mm(*r.paper_dem_m)) : nlohmann::json(nullptr)},
                          {"paper_dem_error_percent",
                           r.paper_dem_m ? nlohmann::json(*r.paper_dem_error_percent()) : nlohmann::json(nullptr)},
                          {"fills", r.fills},
                          {"fill_range_mm", units::m_to_mm(r.fill_range_m)},
                          {"flow_stopped", r.flow_stopped},
                          {"cone_scale", r.cone_scale}};
    j["rows"].push_back(row);
  }
  j["metrics"] = nlohmann::json::object();
  for (const auto& e : s.errors)
    j["metrics"][e.quantity] = {{"pumpsim_dem", {{"n", e.n},
                                                 {"mape_percent", e.pumpsim_mape_percent},
                                                 {"bias_percent", e.pumpsim_bias_percent},
                                                 {"max_abs_percent", e.pumpsim_max_abs_percent},
                                                 {"max_mix", e.pumpsim_max_mix}}},
                                {"paper_dem", {{"n", e.paper_n},
                                               {"mape_percent", e.paper_mape_percent},
                                               {"bias_percent", e.paper_bias_percent},
                                               {"max_abs_percent", e.paper_max_abs_percent},
                                               {"max_mix", e.paper_max_mix}}}};
  j["sources"] = s.sources;
  return j;
}

namespace {

// The mix columns of the rows as residual covariates; those missing in a row or constant over the
// rows are noted in `skipped`.
std::vector<DataColumn> covariate_columns(const std::vector<const dem::SlumpComparisonRow*>& rows,
                                          std::vector<std::string>& skipped) {
  using Row = dem::SlumpComparisonRow;
  const std::vector<std::pair<const char*, std::function<std::optional<double>(const Row&)>>> named = {
      {"coarse_aggregate_kg_m3", [](const Row& r) { return std::optional<double>(r.coarse_aggregate_kg_m3); }},
      {"binder_kg_m3", [](const Row& r) { return std::optional<double>(r.binder_kg_m3); }},
      {"water_kg_m3", [](const Row& r) { return std::optional<double>(r.water_kg_m3); }},
      {"w_c", [](const Row& r) { return std::optional<double>(r.w_c); }},
      {"surface_energy_J_m2", [](const Row& r) { return r.surface_energy_J_m2; }},
  };
  std::vector<DataColumn> out;
  for (const auto& [name, value_of] : named) {
    DataColumn c;
    c.name = name;
    bool complete = true;
    for (const Row* r : rows) {
      const auto v = value_of(*r);
      if (!v) {
        complete = false;
        break;
      }
      c.values.push_back(*v);
    }
    if (!complete) {
      skipped.push_back(fmt::format("{} (missing in some rows)", name));
      continue;
    }
    const auto [lo, hi] = std::minmax_element(c.values.begin(), c.values.end());
    if (*hi - *lo <= 1e-12 * std::max(1.0, std::fabs(*hi))) {
      skipped.push_back(fmt::format("{} (constant, {:g})", name, *lo));
      continue;
    }
    out.push_back(std::move(c));
  }
  return out;
}

// Series: the first letter of the mix id (A1, A2, A3 -> A), as diagnose groups pumping rows.
Grouping series_of(const std::vector<std::string>& mix_ids) {
  Grouping g;
  g.name = "series";
  std::map<std::string, int> seen;
  for (const auto& id : mix_ids) {
    const std::string label = id.substr(0, 1);
    auto [it, inserted] = seen.emplace(label, static_cast<int>(g.labels.size()));
    if (inserted) g.labels.push_back(label);
    g.index.push_back(it->second);
  }
  return g;
}

std::string quantity_title(const std::string& q) { return q == "slump" ? "slump" : "slump-flow"; }

}  // namespace

SlumpResidualAnalysis analyse_slump_residuals(const std::string& file, const std::vector<dem::SlumpComparisonRow>& rows,
                                              int permutations, std::uint64_t seed, double alpha) {
  SlumpResidualAnalysis a;
  a.file = file;
  a.permutations = permutations;
  a.alpha = alpha;
  int scaled = 0;
  for (const auto& r : rows) scaled += r.is_standard_cone() ? 0 : 1;
  if (scaled > 0)
    a.notes.push_back(fmt::format("{} row(s) of a scaled cone left out (not comparable with Table 5)", scaled));
  for (const char* q : {"slump", "slump_flow"}) {
    std::vector<const dem::SlumpComparisonRow*> picked;
    for (const auto& r : rows)
      if (r.quantity == q && r.is_standard_cone()) picked.push_back(&r);
    if (picked.empty()) continue;
    SlumpResidualQuantity out;
    out.quantity = q;
    for (const auto* r : picked) {
      out.mix_ids.push_back(r->mix_id);
      out.measured_m.push_back(r->measured_m);
      out.pumpsim_m.push_back(r->pumpsim_dem_m);
      out.residual.push_back((r->measured_m - r->pumpsim_dem_m) / r->measured_m);
    }
    const ErrorMetrics m = error_metrics(out.pumpsim_m, out.measured_m);
    out.bias_percent = m.bias_percent;
    out.mape_percent = m.mape_percent;
    std::vector<std::string> skipped;
    out.covariates = covariate_columns(picked, skipped);
    if (picked.size() < 3) {
      a.notes.push_back(fmt::format("{}: {} row(s), too few for a structure test (3 or more)", quantity_title(q),
                                    picked.size()));
    } else {
      out.structure = analyse_residual(out.residual, out.covariates, {series_of(out.mix_ids)}, permutations,
                                       seed, alpha);
    }
    out.structure.skipped.insert(out.structure.skipped.begin(), skipped.begin(), skipped.end());
    a.quantities.push_back(std::move(out));
  }
  return a;
}

std::string slump_residual_markdown(const SlumpResidualAnalysis& a) {
  std::string s = "## Slump test (DEM) residuals\n\n";
  s += fmt::format(
      "The rows of `{}`: pumpsim's DEM slump test against the measured slump and slump-flow (Table 5), one row per "
      "mix. Relative residual = (measured - pumpsim DEM) / measured, as above; tested against the mix columns and "
      "the series (A/B/C) with the same structure tests (minP permutation adjustment, {} permutations). The "
      "effect library is not fitted here: its effects are terms of a pressure loss, and a slump is not one.\n\n",
      a.file, a.permutations);
  for (const auto& n : a.notes) s += "- " + n + "\n";
  if (!a.notes.empty()) s += "\n";
  s += "| quantity | rows | bias (DEM - measured) | MAPE | verdict |\n|---|---|---|---|---|\n";
  for (const auto& q : a.quantities)
    s += fmt::format("| {} | {} | {:+.2f} % | {:.2f} % | {} |\n", quantity_title(q.quantity), q.mix_ids.size(),
                     q.bias_percent, q.mape_percent,
                     q.structure.verdict.empty() ? std::string("not tested (too few rows)") : q.structure.verdict);
  for (const auto& q : a.quantities) {
    if (q.structure.ranked.empty()) continue;
    s += fmt::format("\n{}: each test alone (raw p) and family-wise (adjusted p):\n\n| test | statistic | share of "
                     "variance | p raw | p adjusted |\n|---|---|---|---|---|\n",
                     quantity_title(q.quantity));
    for (const auto& t : q.structure.ranked)
      s += fmt::format("| {} | {} | {:.3f} | {:.3g} | {:.3g}{} |\n", t.name,
                       t.is_group ? fmt::format("F = {:.3g}", t.statistic) : fmt::format("r = {:+.3f}", t.statistic),
                       t.r_squared, t.p_raw, t.p_adjusted, t.p_adjusted < a.alpha ? " **" : "");
    if (!q.structure.skipped.empty()) {
      s += "\nNot tested: ";
      for (std::size_t i = 0; i < q.structure.skipped.size(); ++i) s += (i ? "; " : "") + q.structure.skipped[i];
      s += ".\n";
    }
  }
  s += "\n| mix | quantity | measured (mm) | pumpsim DEM (mm) | residual |\n|---|---|---|---|---|\n";
  for (const auto& q : a.quantities)
    for (std::size_t i = 0; i < q.mix_ids.size(); ++i)
      s += fmt::format("| {} | {} | {:.0f} | {:.0f} | {:+.1f} % |\n", q.mix_ids[i], quantity_title(q.quantity),
                       units::m_to_mm(q.measured_m[i]), units::m_to_mm(q.pumpsim_m[i]), 100 * q.residual[i]);
  return s + "\n";
}

nlohmann::ordered_json slump_residual_json(const SlumpResidualAnalysis& a) {
  using Json = nlohmann::ordered_json;
  Json j;
  j["file"] = a.file;
  j["permutations"] = a.permutations;
  j["notes"] = a.notes;
  j["quantities"] = Json::array();
  for (const auto& q : a.quantities) {
    Json tests = Json::array();
    for (const auto& t : q.structure.ranked)
      tests.push_back({{"name", t.name}, {"kind", t.is_group ? "grouping (ANOVA F)" : "column (Pearson r)"},
                       {"statistic", t.statistic}, {"r_squared", t.r_squared}, {"p_raw", t.p_raw},
                       {"p_adjusted", t.p_adjusted}});
    Json rows = Json::array();
    for (std::size_t i = 0; i < q.mix_ids.size(); ++i)
      rows.push_back({{"mix_id", q.mix_ids[i]}, {"measured_mm", units::m_to_mm(q.measured_m[i])},
                      {"pumpsim_dem_mm", units::m_to_mm(q.pumpsim_m[i])}, {"residual_percent", 100 * q.residual[i]}});
    j["quantities"].push_back({{"quantity", q.quantity},
                               {"rows", rows},
                               {"bias_percent", q.bias_percent},
                               {"mape_percent", q.mape_percent},
                               {"verdict", q.structure.verdict},
                               {"is_noise", q.structure.is_noise},
                               {"tests", tests},
                               {"skipped", q.structure.skipped}});
  }
  return j;
}

}  // namespace pumpsim
