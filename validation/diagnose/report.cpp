#include "validation/diagnose/report.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "src/core/units.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"
#include "validation/diagnose/corrected_model.hpp"
#include "validation/stats.hpp"

namespace pumpsim {

std::string unit_suffix(const std::string& unit) { return unit.empty() || unit == "1" ? "" : " " + unit; }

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
  for (const auto& e : fit.estimates)
    p[e.name] = {{"value", e.value}, {"std_error", number_or_null(e.std_error)},
                 {"ci95_low", number_or_null(e.ci_low)}, {"ci95_high", number_or_null(e.ci_high)}, {"unit", e.unit},
                 {"identified", e.identified}};
  return p;
}

Json structure_json(const StructureReport& s) {
  Json tests = Json::array();
  for (const auto& t : s.ranked)
    tests.push_back({{"name", t.name}, {"kind", t.is_group ? "grouping (ANOVA F)" : "column (Pearson r)"},
                     {"statistic", number_or_null(t.statistic)}, {"r_squared", t.r_squared},
                     {"p_raw", t.p_raw}, {"p_adjusted", t.p_adjusted}});
  return {{"verdict", s.verdict}, {"is_noise", s.is_noise}, {"permutations", s.permutations},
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
  if (d.chosen >= 0) {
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
  const double aicc0 = best_aicc(d);
  Json cands = Json::array();
  for (const auto& c : d.candidates)
    cands.push_back({{"name", c.candidate.name()}, {"parameters", c.candidate.parameter_count()},
                     {"fit_mape_percent", number_or_null(c.fit_mape_percent)},
                     {"cv_mape_percent", number_or_null(c.cv_mape_percent)}, {"aicc", number_or_null(c.aicc)},
                     {"delta_aicc", number_or_null(c.aicc - aicc0)}, {"p_vs_base", c.p_vs_base},
                     {"ties_with_best", c.ties_with_best}, {"same_predictions_as_best", c.same_predictions_as_best},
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
  std::string s = "test_id,mix_id,measured_MPa_per_m,before_MPa_per_m,after_MPa_per_m,before_residual_percent,"
                  "after_residual_percent\n";
  for (std::size_t i = 0; i < d.rows; ++i) {
    const double m = d.measured_Pa_per_m[i], b = d.before_Pa_per_m[i], a = d.after_Pa_per_m[i];
    s += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.3f},{:.3f}\n", d.row_ids[i], d.mix_ids[i], units::pa_to_mpa(m),
                     units::pa_to_mpa(b), units::pa_to_mpa(a), 100 * (m - b) / m, 100 * (m - a) / m);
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
  return corrected_model_json(d.model, effects, extra.dump());
}

std::string diagnosis_markdown(const Diagnosis& d, const std::vector<std::string>& plots) {
  std::string s;
  s += fmt::format("# Diagnosis of `{}` on `{}`\n\n", d.model, d.data_file);
  s += fmt::format("{} rows; cross-validation: {}.", d.rows, d.cv_grouping);
  if (d.sample_size < d.rows) s += fmt::format(" Fits and CV on a random sample of {} rows.", d.sample_size);
  s += " Relative residual = (measured - predicted) / measured.\n\n";
  for (const auto& n : d.notes) s += "- " + n + "\n";
  if (!d.notes.empty()) s += "\n";

  s += "## Errors before and after\n\n| | MAPE (fit) | CV MAPE | bias | RMSE (MPa/m) | largest error |";
  if (!d.second_grouping.empty()) s += fmt::format(" CV MAPE, {} |", d.second_grouping);
  s += "\n|---|---|---|---|---|---|";
  if (!d.second_grouping.empty()) s += "---|";
  s += "\n";
  const auto line = [&](const char* what, const ErrorMetrics& m, double cv, double cv2) {
    s += fmt::format("| {} | {} | {} | {:+.2f} % | {:.5f} | {} |", what, percent(m.mape_percent), percent(cv),
                     m.bias_percent, units::pa_to_mpa(m.rmse), percent(m.max_abs_percent));
    if (!d.second_grouping.empty()) s += fmt::format(" {} |", percent(cv2));
    s += "\n";
  };
  line(fmt::format("before (`{}`)", d.model).c_str(), d.before, d.before_cv_mape_percent, d.before_cv2_mape_percent);
  line(d.chosen >= 0 ? fmt::format("after (`{}+{}`)", d.model, d.chosen_candidate.name()).c_str()
                     : "after (no effect supported: the base model)",
       d.after, d.after_cv_mape_percent, d.after_cv2_mape_percent);
  s += "\n";

  const auto structure = [&](const StructureReport& r, const char* title) {
    s += fmt::format("## Residual structure, {}\n\n{}\n\n", title, r.verdict);
    s += fmt::format("Constant part: mean relative residual {:+.2f} %, t = {:.3g}, p = {:.3g}.\n\n",
                     100 * r.mean_residual, r.constant.t, r.constant.p_two_sided);
    s += fmt::format("Each test alone (raw p) and family-wise over all {} tests (minP permutation adjustment, {} "
                     "permutations of the residual):\n\n| test | against | statistic | share of variance | p raw | p "
                     "adjusted |\n|---|---|---|---|---|---|\n",
                     r.ranked.size(), r.permutations);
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

  s += "## Candidates\n\nRanked by cross-validated MAPE. p vs base: one-sided paired t-test of the per-fold errors "
       "against the base model, Bonferroni-corrected over the candidates tried; ties: within one standard error "
       "of the best.\n\n| candidate | params | MAPE (fit) | CV MAPE | dAICc | p vs base | tie | parameters (95 % "
       "CI) |\n|---|---|---|---|---|---|---|---|\n";
  const double aicc0 = best_aicc(d);
  for (std::size_t i = 0; i < d.candidates.size(); ++i) {
    const auto& c = d.candidates[i];
    std::string params;
    for (const auto& e : c.fit.estimates)
      params += e.identified ? fmt::format("{}{} = {:.4g} [{:.4g}, {:.4g}]{}", params.empty() ? "" : "; ", e.name,
                                           e.value, e.ci_low, e.ci_high, unit_suffix(e.unit))
                             : fmt::format("{}{} = {:.4g}{} (not identified)", params.empty() ? "" : "; ", e.name,
                                           e.value, unit_suffix(e.unit));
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
    if (c.candidate.effects.size() == 1 && !c.candidate.effects.front()->covariate().empty()) {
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

  s += "\n## Decision\n\n";
  if (d.chosen >= 0) {
    const auto& c = d.candidates[d.chosen];
    s += fmt::format("Kept: **{}** (CV MAPE {} against {} for the base model; p = {:.3g}).\n\n", c.candidate.name(),
                     percent(c.cv_mape_percent), percent(d.before_cv_mape_percent), c.p_vs_base);
    for (const auto& e : c.candidate.effects)
      s += fmt::format("- `{}`: {}. {}.\n", e->name(), e->equation(), e->meaning());
    s += "\nParameters refitted on every row (95 % confidence intervals):\n\n";
    for (const auto& e : d.final_fit.estimates)
      s += fmt::format("- {} = {:.5g}{} (standard error {:.3g}; 95 % CI [{:.5g}, {:.5g}]){}\n", e.name, e.value,
                       unit_suffix(e.unit), e.std_error, e.ci_low, e.ci_high, e.identified ? "" : " -- not identified by these data");
    if (!d.ties.empty()) {
      s += "\nExplain the data equally well (within one standard error of the best CV error): ";
      for (std::size_t i = 0; i < d.ties.size(); ++i) s += (i ? ", " : "") + std::string("`") + d.ties[i] + "`";
      s += ". The data cannot tell these apart (\"same predictions\" in the table marks those that predict every row identically); the one with fewest parameters, then lowest CV error, was kept.\n";
    }
  } else {
    s += "No effect is supported: no candidate improves the cross-validated error beyond what the noise explains "
         "(Bonferroni-corrected p >= 0.05 against the base model). The corrected model saved is the base model.\n";
  }
  s += "\nSaved as `corrected_model.json`: use it as `--model DIR/corrected_model.json` in `pumpsim predict` and "
       "`pumpsim validate`.\n\n";
  structure(d.after_structure, "after");
  if (d.dem_evidence) {  // the effects named: the chosen one, then its ties
    std::vector<std::string> named = d.ties;
    if (d.chosen >= 0) named.insert(named.begin(), d.chosen_candidate.name());
    s += dem_evidence_markdown(*d.dem_evidence, named);
  }

  if (!plots.empty()) {
    s += "## Plots\n\n";
    for (const auto& p : plots) s += fmt::format("![{0}]({0}.png)\n", p);
    s += "\n";
  }
  s += "## Every row\n\n";
  if (d.rows <= 300) {
    s += "| test | mix | measured (MPa/m) | before | after | residual before | residual after |\n"
         "|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < d.rows; ++i) {
      const double m = d.measured_Pa_per_m[i], b = d.before_Pa_per_m[i], a = d.after_Pa_per_m[i];
      s += fmt::format("| {} | {} | {:.4f} | {:.4f} | {:.4f} | {:+.1f} % | {:+.1f} % |\n", d.row_ids[i], d.mix_ids[i],
                       units::pa_to_mpa(m), units::pa_to_mpa(b), units::pa_to_mpa(a), 100 * (m - b) / m,
                       100 * (m - a) / m);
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
      r.push_back(100 * (d.measured_Pa_per_m[i] - pred[i]) / d.measured_Pa_per_m[i]);
    return r;
  };
  const std::string after_title =
      d.chosen >= 0 ? fmt::format("after: {}+{}", d.model, d.chosen_candidate.name()) : "after: no effect supported";
  for (const DataColumn* column : plotted_columns(d)) {
    PlotSpec spec;
    spec.title = fmt::format("Residual of {} against {}", d.model, column->name);
    spec.x_label = column->name;
    spec.y_label = "(measured - predicted) / measured, %";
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
    spec.x_label = "predicted loss, MPa/m";
    spec.y_label = "measured loss, MPa/m";
    spec.parity_line = true;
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
  for (const auto& p : plots) written.push_back(join_path(dir, p + ".png"));
  return written;
}

}  // namespace pumpsim
