#include "validation/diagnose/report.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "src/core/units.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"
#include "validation/diagnose/corrected_model.hpp"
#include "validation/html_report.hpp"
#include "validation/stats.hpp"

namespace pumpsim {

std::string unit_suffix(const std::string& unit) { return unit.empty() || unit == "1" ? "" : " " + unit; }

namespace {
// A data column's name in words with its unit, for an axis (the column name where none is known).
std::string column_label(const std::string& column) {
  static const std::vector<std::pair<std::string, std::string>> words = {
      {"flow_m3h", "pumping flow rate, m3/h"},
      {"velocity_m_s", "mean velocity in the pipe, m/s"},
      {"diameter_mm", "inner pipe diameter, mm"},
      {"tau0_Pa", "yield stress of the bulk concrete, Pa"},
      {"mu_Pas", "plastic viscosity of the bulk concrete, Pa.s"},
      {"tau0_ll_Pa", "yield stress of the lubricating layer, Pa"},
      {"mu_ll_Pas", "plastic viscosity of the lubricating layer, Pa.s"},
      {"slump_mm", "slump, mm"},
      {"density_kg_m3", "fresh density, kg/m3"},
      {"e_ll_mm", "lubricating-layer thickness, mm"},
      {"piston_speed_m_s", "piston speed, m/s"},
      {"coarse_aggregate_kg_m3", "coarse aggregate content, kg/m3"},
      {"binder_kg_m3", "binder content, kg/m3"},
      {"water_kg_m3", "water content, kg/m3"},
      {"surface_energy_J_m2", "surface energy, J/m2"}};
  for (const auto& [name, label] : words)
    if (name == column) return label;
  return column;
}
}  // namespace

namespace {

using Json = nlohmann::ordered_json;

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string percent(double v) { return std::isfinite(v) ? fmt::format("{:.2f} %", v) : std::string("n/a"); }

std::string covariate_of(const Candidate& c) {
  for (const auto& e : c.effects)
    if (!e->covariate().empty()) return e->covariate();
  return "";
}

Json estimates_json(const FitResult& fit) {
  Json p = Json::object();
  for (const auto& e : fit.estimates) {
    const bool interval = e.status.empty();
    p[e.name] = {{"value", e.value}, {"std_error", interval ? number_or_null(e.std_error) : Json(nullptr)},
                 {"ci95_low", interval ? number_or_null(e.ci_low) : Json(nullptr)},
                 {"ci95_high", interval ? number_or_null(e.ci_high) : Json(nullptr)}, {"unit", e.unit},
                 {"identified", e.identified}, {"status", interval ? "identified" : e.status},
                 {"in_physical_range", e.in_range}};
  }
  return p;
}

std::string estimates_text(const FitResult& fit) {
  std::string s;
  for (const auto& e : fit.estimates) s += (s.empty() ? "" : "; ") + estimate_text(e);
  return s;
}

Json step_json(const SelectionStep& st) {
  return {{"added", st.added}, {"model", st.model.name()}, {"parameters", estimates_json(st.fit)},
          {"fit_mape_percent", number_or_null(st.fit_mape_percent)},
          {"cv_mape_percent_before", number_or_null(st.previous_cv_mape_percent)},
          {"cv_mape_percent", number_or_null(st.cv_mape_percent)}, {"p_vs_previous", st.p_vs_previous},
          {"candidates_tried_so_far", st.tried_so_far}, {"remaining", st.remaining.verdict},
          {"remaining_is_noise", st.remaining.is_noise}};
}

Json structure_json(const StructureReport& s) {
  Json tests = Json::array();
  for (const auto& t : s.ranked)
    tests.push_back({{"name", t.name}, {"kind", t.is_group ? "grouping (ANOVA F)" : "column (Pearson r)"},
                     {"statistic", number_or_null(t.statistic)}, {"r_squared", t.r_squared},
                     {"p_raw", t.p_raw}, {"p_adjusted", t.p_adjusted}});
  return {{"verdict", s.verdict}, {"is_noise", s.is_noise}, {"permutations", s.permutations}, {"seed", s.seed},
          {"constant", {{"mean_residual_percent", 100 * s.mean_residual}, {"t", number_or_null(s.constant.t)},
                        {"p", s.constant.p_two_sided}}},
          {"tests", tests}, {"skipped", s.skipped}};
}

double best_aicc(const Diagnosis& d) {
  double best = INFINITY;
  for (const auto& c : d.candidates)
    if (std::isfinite(c.aicc)) best = std::min(best, c.aicc);
  return best;
}

// Numeric columns the plots show: the three that explained most of the residual before.
std::vector<const DataColumn*> plotted_columns(const Diagnosis& d) {
  std::vector<const DataColumn*> out;
  for (const auto& t : d.before_structure.ranked) {
    if (t.is_group) continue;
    for (const auto& c : d.columns) {
      if (c.name != t.name) continue;
      // A column that duplicates one already shown (|r| > 0.99, flow and velocity) adds nothing.
      const bool duplicate = std::any_of(out.begin(), out.end(), [&](const DataColumn* o) {
        return std::fabs(stats::pearson(o->values, c.values)) > 0.99;
      });
      if (!duplicate) out.push_back(&c);
    }
    if (out.size() == 3) break;
  }
  return out;
}

}  // namespace

std::string diagnosis_json(const Diagnosis& d) {
  Json j;
  j["model"] = d.model;
  j["data"] = d.data_file;
  j["rows"] = d.rows;
  j["sample_rows"] = d.sample_size;
  j["cv_grouping"] = d.cv_grouping;
  j["second_cv_grouping"] = d.second_grouping;
  const auto side = [&](const ErrorMetrics& m, double cv, double cv2) {
    return Json{{"mape_percent", m.mape_percent}, {"cv_mape_percent", number_or_null(cv)},
                {"second_cv_mape_percent", number_or_null(cv2)}, {"bias_percent", m.bias_percent},
                {"rmse_MPa_per_m", units::pa_to_mpa(m.rmse)}, {"max_abs_percent", m.max_abs_percent}};
  };
  j["before"] = side(d.before, d.before_cv_mape_percent, d.before_cv2_mape_percent);
  j["after"] = side(d.after, d.after_cv_mape_percent, d.after_cv2_mape_percent);
  if (!d.chosen_candidate.effects.empty()) {
    j["effect"] = d.chosen_candidate.name();
    const std::string cov = covariate_of(d.chosen_candidate);
    j["covariate"] = cov.empty() ? Json(nullptr) : Json(cov);
    j["parameters"] = estimates_json(d.final_fit);
    std::vector<std::string> equations;
    for (const auto& e : d.chosen_candidate.effects) equations.push_back(e->equation());
    j["equations"] = equations;
  } else {
    j["effect"] = nullptr;
    j["covariate"] = nullptr;
    j["parameters"] = Json::object();
  }
  j["ties"] = d.ties;
  j["residual_convention"] = kResidualConvention;
  Json steps = Json::array();
  for (const auto& st : d.steps) steps.push_back(step_json(st));
  j["steps"] = steps;
  j["stop_reason"] = d.stop_reason;
  j["text_groupings"] = d.text_groupings;
  Json outliers = Json::array();
  for (const auto& o : d.outliers)
    outliers.push_back({{"test_id", o.test_id}, {"mix_id", o.mix_id},
                        {"measured_MPa_per_m", units::pa_to_mpa(o.measured_Pa_per_m)},
                        {"predicted_MPa_per_m", units::pa_to_mpa(o.predicted_Pa_per_m)},
                        {"residual_percent", 100 * o.residual}, {"robust_z", number_or_null(o.robust_z)}});
  j["outliers"] = {{"rule", outlier_rule()}, {"median_residual_percent", 100 * d.outlier_median},
                   {"robust_sigma_percent", 100 * d.outlier_mad_sigma}, {"rows", outliers}};
  if (d.with_outliers) {
    Json with = Json::array();
    for (const auto& st : d.with_outliers->steps) with.push_back(step_json(st));
    j["search_with_every_row"] = {{"effect", d.with_outliers->model.effects.empty() ? Json(nullptr)
                                                                                     : Json(d.with_outliers->model.name())},
                                  {"cv_mape_percent", number_or_null(d.with_outliers->cv_mape_percent)},
                                  {"steps", with}, {"stop_reason", d.with_outliers->stop_reason}};
  }
  const double aicc0 = best_aicc(d);
  Json cands = Json::array();
  for (const auto& c : d.candidates)
    cands.push_back({{"name", c.candidate.name()}, {"parameters", c.candidate.parameter_count()},
                     {"fit_mape_percent", number_or_null(c.fit_mape_percent)},
                     {"cv_mape_percent", number_or_null(c.cv_mape_percent)}, {"aicc", number_or_null(c.aicc)},
                     {"delta_aicc", number_or_null(c.aicc - aicc0)}, {"p_vs_base", c.p_vs_base},
                     {"ties_with_best", c.ties_with_best}, {"same_predictions_as_best", c.same_predictions_as_best},
                     {"out_of_physical_range", c.out_of_range},
                     {"estimates", estimates_json(c.fit)}, {"note", c.note}});
  j["candidates"] = cands;
  j["not_applicable"] = d.not_applicable;
  j["structure_before"] = structure_json(d.before_structure);
  j["structure_after"] = structure_json(d.after_structure);
  if (d.slump) j["slump_test_dem"] = slump_residual_json(*d.slump);
  j["notes"] = d.notes;
  j["corrected_model"] = "corrected_model.json";
  return j.dump(2) + "\n";
}

std::string diagnosis_rows_csv(const Diagnosis& d) {
  std::string s = "test_id,mix_id,measured_MPa_per_m,before_MPa_per_m,after_MPa_per_m,"
                  "before_pred_minus_meas_percent,after_pred_minus_meas_percent,outlier\n";
  std::vector<bool> outlier(d.rows, false);
  for (const auto& o : d.outliers) outlier[o.row] = true;
  for (std::size_t i = 0; i < d.rows; ++i) {
    const double m = d.measured_Pa_per_m[i], b = d.before_Pa_per_m[i], a = d.after_Pa_per_m[i];
    s += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.3f},{:.3f},{}\n", d.row_ids[i], d.mix_ids[i], units::pa_to_mpa(m),
                     units::pa_to_mpa(b), units::pa_to_mpa(a), 100 * (b - m) / m, 100 * (a - m) / m,
                     outlier[i] ? "yes" : "");
  }
  return s;
}

std::string diagnosis_corrected_model_json(const Diagnosis& d) {
  std::vector<SavedEffect> effects;
  std::size_t offset = 0;
  for (const auto& e : d.chosen_candidate.effects) {
    const std::size_t n = e->parameters().size();
    effects.push_back({e, std::vector<double>(d.final_fit.values.begin() + static_cast<long>(offset),
                                              d.final_fit.values.begin() + static_cast<long>(offset + n))});
    offset += n;
  }
  Json extra = {{"fitted_on", d.data_file}, {"rows", d.rows},
                {"mape_percent_before", d.before.mape_percent}, {"mape_percent_after", d.after.mape_percent},
                {"cv_mape_percent_before", number_or_null(d.before_cv_mape_percent)},
                {"cv_mape_percent_after", number_or_null(d.after_cv_mape_percent)},
                {"use", "pumpsim predict --model <this file> ... ; pumpsim validate --models <this file>"}};
  extra["domain"] = domain_json(d.domain);
  if (!d.final_fit.coordinate_covariance.empty())
    extra["parameter_covariance"] = parameter_covariance_json(d.chosen_candidate.parameters(), d.final_fit,
                                                              static_cast<int>(d.rows));
  return corrected_model_json(d.model, effects, extra.dump());
}

std::string diagnosis_markdown(const Diagnosis& d, const std::vector<std::string>& plots) {
  std::string s;
  s += fmt::format("# Diagnosis of `{}` on `{}`\n\n", d.model, d.data_file);
  s += fmt::format("{} rows; cross-validation: {}.", d.rows, d.cv_grouping);
  if (d.sample_size < d.rows) s += fmt::format(" Fits and CV on a random sample of {} rows.", d.sample_size);
  s += fmt::format(" Sign convention, used everywhere below: {}.\n\n", kResidualConvention);
  if (!d.text_groupings.empty()) {
    s += "Text columns, tested as groupings (one-way ANOVA in the same family as the columns) and tried as a factor "
         "per level on the model's wall stress (`group_factor`): ";
    for (std::size_t i = 0; i < d.text_groupings.size(); ++i) s += (i ? ", " : "") + std::string("`") + d.text_groupings[i] + "`";
    s += ".\n\n";
  }
  for (const auto& n : d.notes) s += "- " + n + "\n";
  if (!d.notes.empty()) s += "\n";

  s += "## Errors before and after\n\n| | MAPE (fit) | CV MAPE | bias (mean residual) | RMSE (MPa/m) | largest error |";
  if (!d.second_grouping.empty()) s += fmt::format(" CV MAPE, {} |", d.second_grouping);
  s += "\n|---|---|---|---|---|---|";
  if (!d.second_grouping.empty()) s += "---|";
  s += "\n";
  const auto line = [&](const std::string& what, const ErrorMetrics& m, double cv, double cv2) {
    s += fmt::format("| {} | {} | {} | {:+.2f} % | {:.5f} | {} |", what, percent(m.mape_percent), percent(cv),
                     m.bias_percent, units::pa_to_mpa(m.rmse), percent(m.max_abs_percent));
    if (!d.second_grouping.empty()) s += fmt::format(" {} |", percent(cv2));
    s += "\n";
  };
  line(fmt::format("before (`{}`)", d.model), d.before, d.before_cv_mape_percent, d.before_cv2_mape_percent);
  line(!d.chosen_candidate.effects.empty() ? fmt::format("after (`{}+{}`)", d.model, d.chosen_candidate.name())
                                           : std::string("after (no effect supported: the base model)"),
       d.after, d.after_cv_mape_percent, d.after_cv2_mape_percent);
  s += "\nMAPE, bias and largest error over every row of the table";
  if (d.with_outliers) s += " (the outliers included; the CV errors are over the rows without them)";
  s += ".\n\n";

  const auto structure = [&](const StructureReport& r, const std::string& title) {
    s += fmt::format("## Residual structure, {}\n\n{}\n\n", title, r.verdict);
    s += fmt::format("Constant part: mean residual {:+.2f} %, t = {:.3g}, p = {:.3g}.\n\n", 100 * r.mean_residual,
                     r.constant.t, r.constant.p_two_sided);
    s += fmt::format("Each test alone (raw p) and family-wise over all {} tests (minP permutation adjustment, {} "
                     "permutations of the residual, seed {}: the same stream for every residual of this report):\n\n"
                     "| test | against | statistic | share of variance | p raw | p adjusted |\n|---|---|---|---|---|---|\n",
                     r.ranked.size(), r.permutations, r.seed);
    for (const auto& t : r.ranked)
      s += fmt::format("| {} | {} | {} | {:.3f} | {:.3g} | {:.3g}{} |\n", t.name, t.is_group ? "grouping" : "column",
                       t.is_group ? fmt::format("F = {:.3g}", t.statistic) : fmt::format("r = {:+.3f}", t.statistic),
                       t.r_squared, t.p_raw, t.p_adjusted, t.p_adjusted < r.alpha ? " **" : "");
    if (!r.skipped.empty()) {
      s += "\nNot tested: ";
      for (std::size_t i = 0; i < r.skipped.size(); ++i) s += (i ? "; " : "") + r.skipped[i];
      s += ".\n";
    }
    s += "\n";
  };
  structure(d.before_structure, "before");

  s += "## Candidates, first step\n\nRanked by cross-validated MAPE. p vs base: one-sided paired t-test of the per-fold "
       "errors against the base model, Bonferroni-corrected over the candidates tried; ties: within one standard error "
       "of the best. An interval is shown only where the data give one: \"at bound\" and \"not identified\" say why "
       "not; a fit outside a parameter's declared physical range is shown and not kept.\n\n"
       "| candidate | params | MAPE (fit) | CV MAPE | dAICc | p vs base | tie | parameters (95 % CI) |\n"
       "|---|---|---|---|---|---|---|---|\n";
  const double aicc0 = best_aicc(d);
  for (std::size_t i = 0; i < d.candidates.size(); ++i) {
    const auto& c = d.candidates[i];
    std::string params = estimates_text(c.fit);
    if (!c.note.empty()) params += (params.empty() ? "" : "; ") + c.note;
    s += fmt::format("| {}{} | {} | {} | {} | {} | {} | {} | {} |\n", c.candidate.name(),
                     static_cast<int>(i) == d.chosen ? " (chosen)" : "", c.candidate.parameter_count(),
                     percent(c.fit_mape_percent), percent(c.cv_mape_percent),
                     std::isfinite(c.aicc) ? fmt::format("{:.1f}", c.aicc - aicc0) : std::string("n/a"),
                     c.candidate.effects.empty() ? std::string("-") : fmt::format("{:.3g}", c.p_vs_base),
                     c.candidate.effects.empty() ? "-" : (c.same_predictions_as_best ? "same predictions"
                                                          : c.ties_with_best ? "yes" : ""),
                     params);
  }
  if (!d.not_applicable.empty()) {
    s += "\nNot applicable to this model:\n\n";
    for (const auto& n : d.not_applicable) s += "- " + n + "\n";
  }

  // Direct or through a model input, per covariate column tried.
  std::vector<std::string> columns;
  for (const auto& c : d.candidates)
    if (c.candidate.effects.size() == 1 && !c.candidate.effects.front()->covariate().empty() &&
        c.candidate.effects.front()->levels().empty()) {
      const std::string col = c.candidate.effects.front()->covariate();
      if (std::find(columns.begin(), columns.end(), col) == columns.end()) columns.push_back(col);
    }
  if (!columns.empty()) {
    s += "\n### Direct or through a model input\n\n| column | direct (covariate_linear) CV MAPE | best through a "
         "model input | its CV MAPE | better |\n|---|---|---|---|---|\n";
    for (const auto& col : columns) {
      double direct = NAN, via = NAN;
      std::string via_name = "-";
      for (const auto& c : d.candidates) {
        if (c.candidate.effects.size() != 1 || c.candidate.effects.front()->covariate() != col) continue;
        const auto& e = *c.candidate.effects.front();
        if (e.kind() == "covariate_linear") direct = c.cv_mape_percent;
        else if (!(via <= c.cv_mape_percent)) {
          via = c.cv_mape_percent;
          via_name = e.target();
        }
      }
      s += fmt::format("| {} | {} | {} | {} | {} |\n", col, percent(direct), via_name, percent(via),
                       !(std::isfinite(direct) && std::isfinite(via)) ? "-" : (direct <= via ? "direct" : "through " + via_name));
    }
  }

  const auto steps_table = [&](const std::vector<SelectionStep>& steps, const std::string& stop) {
    s += "| step | effect added | model | CV MAPE before -> after | p (Bonferroni over all tried) | parameters (95 % CI) | "
         "structure remaining |\n|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const auto& st = steps[i];
      s += fmt::format("| {} | `{}` | `{}` | {} -> {} | {:.3g} ({} tried) | {} | {} |\n", i + 1, st.added, st.model.name(),
                       percent(st.previous_cv_mape_percent), percent(st.cv_mape_percent), st.p_vs_previous,
                       st.tried_so_far, estimates_text(st.fit), st.remaining.verdict);
    }
    if (steps.empty()) s += "| - | none | the base model | | | | |\n";
    s += "\n" + stop + "\n\n";
  };
  s += "\n## Forward selection\n\nAfter each kept effect the residual is tested again and the next effect is searched on "
       "top of the model so far (every parameter refitted jointly, in every fold); it is kept while its per-fold errors "
       "beat the model so far (one-sided paired t-test, Bonferroni over every candidate tried in every step) with its "
       "parameters inside their physical range.\n\n";
  steps_table(d.steps, d.stop_reason);

  s += "## Outliers\n\nRule: " + outlier_rule() + fmt::format(". Median residual {:+.2f} %, robust sigma {:.2f} %.\n\n",
                                                              100 * d.outlier_median, 100 * d.outlier_mad_sigma);
  if (d.outliers.empty()) {
    s += "No row is an outlier by this rule.\n\n";
  } else {
    s += "| test | mix | measured (MPa/m) | predicted (MPa/m) | residual | robust z |\n|---|---|---|---|---|---|\n";
    for (const auto& o : d.outliers)
      s += fmt::format("| {} | {} | {:.4f} | {:.4f} | {:+.1f} % | {:+.1f} |\n", o.test_id, o.mix_id,
                       units::pa_to_mpa(o.measured_Pa_per_m), units::pa_to_mpa(o.predicted_Pa_per_m), 100 * o.residual,
                       o.robust_z);
    if (d.with_outliers) {
      s += fmt::format("\nThe search with every row ({} of them) found:\n\n", d.rows);
      steps_table(d.with_outliers->steps, d.with_outliers->stop_reason);
      s += fmt::format("Without the {} outlier row(s) (the search kept, above): `{}`. Check these rows' records before "
                       "using them: the kept model is fitted without them.\n\n",
                       d.outliers.size(), d.chosen_candidate.effects.empty() ? std::string("no effect")
                                                                            : d.chosen_candidate.name());
    } else {
      s += "\nToo few rows would remain without them: the search was not repeated.\n\n";
    }
  }

  s += "## Decision\n\n";
  if (!d.chosen_candidate.effects.empty()) {
    s += fmt::format("Kept: **{}** (CV MAPE {} against {} for the base model, in {} step(s)).\n\n", d.chosen_candidate.name(),
                     percent(d.after_cv_mape_percent), percent(d.before_cv_mape_percent), d.steps.size());
    for (const auto& e : d.chosen_candidate.effects)
      s += fmt::format("- `{}`: {}. {}.\n", e->name(), e->equation(), e->meaning());
    s += "\nParameters refitted on every row";
    if (d.with_outliers) s += " but the outliers";
    s += " (95 % confidence intervals, or why there is none; physical range declared by each effect):\n\n";
    const auto specs = d.chosen_candidate.parameters();
    for (std::size_t k = 0; k < d.final_fit.estimates.size(); ++k) {
      const auto& e = d.final_fit.estimates[k];
      s += "- " + estimate_text(e, 5);
      if (e.status.empty()) s += fmt::format(", standard error {:.3g}", e.std_error);
      if (k < specs.size())
        s += fmt::format("; physical range [{:g}, {:g}]: {}", specs[k].lo, specs[k].hi, specs[k].range_reason);
      s += "\n";
    }
    if (!d.ties.empty()) {
      s += "\nExplain the data equally well in the first step (within one standard error of the best CV error): ";
      for (std::size_t i = 0; i < d.ties.size(); ++i) s += (i ? ", " : "") + std::string("`") + d.ties[i] + "`";
      s += ". The data cannot tell these apart (\"same predictions\" in the table marks those that predict every row identically); the one with fewest parameters, then lowest CV error, was kept.\n";
    }
  } else {
    s += "No effect is supported: no candidate improves the cross-validated error beyond what the noise explains "
         "(Bonferroni-corrected p >= 0.05 against the base model, or a fit outside its physical range). The corrected "
         "model saved is the base model.\n";
  }
  if (!d.after_structure.is_noise && !d.after_structure.small)
    s += fmt::format("\nThe residual remains structured in {}; no effect in the library explains it.\n",
                     structured_in(d.after_structure));
  s += "\nSaved as `corrected_model.json`: use it as `--model DIR/corrected_model.json` in `pumpsim predict` and "
       "`pumpsim validate`.\n\n";
  structure(d.after_structure, "after");
  if (d.dem_evidence) {  // the effects named: the kept ones, then the first step's ties
    std::vector<std::string> named = d.ties;
    for (auto it = d.chosen_candidate.effects.rbegin(); it != d.chosen_candidate.effects.rend(); ++it)
      named.insert(named.begin(), (*it)->name());
    s += dem_evidence_markdown(*d.dem_evidence, named);
  }

  if (!plots.empty()) {
    s += "## Plots\n\n";
    for (const auto& p : plots) s += fmt::format("![{0}]({0}.png)\n", p);
    s += "\n";
  }
  s += "## Every row\n\n";
  if (d.rows <= 300) {
    std::vector<bool> outlier(d.rows, false);
    for (const auto& o : d.outliers) outlier[o.row] = true;
    s += "| test | mix | measured (MPa/m) | before | after | residual before | residual after | outlier |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < d.rows; ++i) {
      const double m = d.measured_Pa_per_m[i], b = d.before_Pa_per_m[i], a = d.after_Pa_per_m[i];
      s += fmt::format("| {} | {} | {:.4f} | {:.4f} | {:.4f} | {:+.1f} % | {:+.1f} % | {} |\n", d.row_ids[i], d.mix_ids[i],
                       units::pa_to_mpa(m), units::pa_to_mpa(b), units::pa_to_mpa(a), 100 * (b - m) / m,
                       100 * (a - m) / m, outlier[i] ? "yes" : "");
    }
  } else {
    s += fmt::format("{} rows: see `rows.csv`.\n", d.rows);
  }
  if (d.slump) s += "\n" + slump_residual_markdown(*d.slump);
  return s;
}

std::vector<std::string> write_diagnosis(const Diagnosis& d, const std::string& dir) {
  ensure_directory(dir);
  std::vector<std::string> written, plots, missing;
  // Plots show at most 4000 rows (evenly spaced) so that the scripts stay small.
  const std::size_t step = std::max<std::size_t>(1, d.rows / 4000);
  const auto residual = [&](const std::vector<double>& pred) {
    std::vector<double> r;
    for (std::size_t i = 0; i < d.rows; i += step)
      r.push_back(100 * (pred[i] - d.measured_Pa_per_m[i]) / d.measured_Pa_per_m[i]);
    return r;
  };
  const std::string after_title =
      !d.chosen_candidate.effects.empty() ? fmt::format("after: {}+{}", d.model, d.chosen_candidate.name())
                                          : "after: no effect supported";
  for (const DataColumn* column : plotted_columns(d)) {
    PlotSpec spec;
    spec.title = fmt::format("Residual of {} against {}", d.model, column->name);
    spec.x_label = column_label(column->name);
    spec.y_label = "(predicted - measured) / measured, %";
    std::vector<double> x;
    for (std::size_t i = 0; i < d.rows; i += step) x.push_back(column->values[i]);
    spec.series.push_back({fmt::format("before: {}", d.model), x, residual(d.before_Pa_per_m), "points", 7});
    spec.series.push_back({after_title, x, residual(d.after_Pa_per_m), "points", 5});
    spec.key_position = "outside bottom center";
    const std::string name = "residual_vs_" + safe_file_name(column->name);
    (render_plot(spec, join_path(dir, name)) ? plots : missing).push_back(name);
  }
  {
    PlotSpec spec;
    spec.title = fmt::format("Measured against predicted, {} before and after", d.model);
    spec.x_label = "predicted pressure loss per metre of pipe, MPa/m";
    spec.y_label = "measured pressure loss per metre of pipe, MPa/m";
    spec.parity_line = true;
    spec.log_x = spec.log_y = true;  // before and after differ by a factor of 3: both readable
    spec.key_position = "outside bottom center";
    std::vector<double> m, b, a;
    for (std::size_t i = 0; i < d.rows; i += step) {
      m.push_back(units::pa_to_mpa(d.measured_Pa_per_m[i]));
      b.push_back(units::pa_to_mpa(d.before_Pa_per_m[i]));
      a.push_back(units::pa_to_mpa(d.after_Pa_per_m[i]));
    }
    spec.series.push_back({fmt::format("before: {}", d.model), b, m, "points", 7});
    spec.series.push_back({after_title, a, m, "points", 5});
    (render_plot(spec, join_path(dir, "parity")) ? plots : missing).push_back("parity");
  }
  const auto put = [&](const std::string& name, const std::string& content) {
    const std::string path = join_path(dir, name);
    write_file_atomic(path, content);
    written.push_back(path);
  };
  put("diagnosis.json", diagnosis_json(d));
  put("rows.csv", diagnosis_rows_csv(d));
  put("corrected_model.json", diagnosis_corrected_model_json(d));
  std::string md = diagnosis_markdown(d, plots);
  if (!missing.empty()) {
    md += "\n## Missing plots\n\ngnuplot did not draw these (its message is on the command's stderr):\n\n";
    for (const auto& m : missing) md += fmt::format("- {}.png\n", m);
  }
  put("diagnosis.md", md);
  put("report.html", markdown_to_html(md, fmt::format("Diagnosis of {}", d.model), dir));  // inlines the drawn SVGs
  for (const auto& p : plots) written.push_back(join_path(dir, p + ".png"));
  return written;
}

}  // namespace pumpsim
