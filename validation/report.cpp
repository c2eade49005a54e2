#include "validation/report.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <map>
#include <set>

#include "models/analytical/circuit_terms.hpp"
#include "models/analytical/kaplan_eq13.hpp"
#include "models/analytical/kaplan_model.hpp"
#include "src/core/errors.hpp"
#include "src/core/mix_density.hpp"
#include "src/core/units.hpp"
#include "src/io/csv.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"
#include "validation/evaluate.hpp"
#include "validation/html_report.hpp"

namespace pumpsim {

namespace {

constexpr const char* kPaperDem = "paper_dem";
constexpr const char* kPaperCalculated = "paper_calculated";

std::string reference_description(const std::string& name) {
  if (name == kPaperDem) return "the paper's number: Table 7 'simulation value' row (EDEM)";
  if (name == kPaperCalculated)
    return "the paper's number: Table 7 'calculated value' row, said to be eq. (13); not eq. (13) in SI";
  return "a reference prediction from the references file";
}

// Metrics over the rows that have a value.
void fill_metrics(PredictionColumn& column, const std::vector<MeasuredCase>& rows) {
  std::vector<double> predicted, measured;
  std::vector<size_t> index;
  for (size_t i = 0; i < rows.size(); ++i)
    if (column.predicted_Pa_per_m[i]) {
      predicted.push_back(*column.predicted_Pa_per_m[i]);
      measured.push_back(rows[i].measured_Pa_per_m);
      index.push_back(i);
    }
  column.metrics = error_metrics(predicted, measured);
  if (column.metrics.max_index >= 0) column.max_row_id = rows[index[column.metrics.max_index]].test_id;
}

// The first row a model fails on, as an InputError naming the row.
[[noreturn]] void throw_row_failure(const PressureModel& model, const std::vector<MeasuredCase>& rows) {
  for (const auto& row : rows) {
    try {
      model.predict(row.to_case());
    } catch (const std::exception& e) {
      throw InputError(row.file, row.line, 0,
                       fmt::format("model '{}' cannot predict row '{}': {}", model.name(), row.test_id,
                                   e.what()));
    }
  }
  throw std::runtime_error(fmt::format("model '{}' failed on the data but on no single row", model.name()));
}

Table7Reconciliation reconcile_table7(const ValidationReport& report) {
  Table7Reconciliation t;
  const auto& rows = report.rows;
  const auto kaplan_si = KaplanModel::make({});
  std::vector<double> eq13, measured_eq13;
  for (const auto& ref : report.references) {
    if (ref.name == kPaperDem) {
      t.paper_dem_mape_percent = ref.metrics.mape_percent;
      t.n_dem = ref.metrics.n;
    }
    if (ref.name != kPaperCalculated) continue;
    t.paper_calculated_mape_percent = ref.metrics.mape_percent;
    t.n_calculated = ref.metrics.n;
    std::vector<MeasuredCase> matched;
    std::vector<double> calculated;
    std::map<double, std::pair<double, double>> ratio;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (!ref.predicted_Pa_per_m[i]) continue;
      matched.push_back(rows[i]);
      calculated.push_back(*ref.predicted_Pa_per_m[i]);
      const SectionResult eq13_row = kaplan_si->predict(rows[i].to_case()).sections.front();
      eq13.push_back(eq13_row.pressure_loss_Pa_per_m);
      if (eq13_row.regime == "sheared") ++t.eq13_sheared_rows;
      measured_eq13.push_back(rows[i].measured_Pa_per_m);
      const double r = units::pa_to_mpa(*ref.predicted_Pa_per_m[i]) / rows[i].rheology.mu_ll_Pas;
      const double flow_m3h = std::round(units::m3s_to_m3h(rows[i].flow_m3_s) * 1000) / 1000;
      auto [it, fresh] = ratio.emplace(flow_m3h, std::make_pair(r, r));
      if (!fresh) it->second = {std::min(it->second.first, r), std::max(it->second.second, r)};
      const double R = 0.5 * rows[i].diameter_m;
      const double ceiling = kaplan::no_slip_bingham_ceiling_Pa_per_m(
          rows[i].rheology.tau0_Pa, rows[i].rheology.mu_Pas, rows[i].mean_velocity_m_s(), R);
      if (*ref.predicted_Pa_per_m[i] > ceiling) ++t.calculated_above_ceiling;
      if (rows[i].measured_Pa_per_m > ceiling) ++t.measured_above_ceiling;
    }
    for (const auto& [flow, range] : ratio) t.per_flow_ratio_range.push_back({flow, range});
    if (matched.empty()) continue;
    const double e = fit_plug_layer_thickness_m(matched, calculated);
    t.fitted_layer_thickness_m = e;
    std::vector<double> fitted;
    for (const auto& row : matched)
      fitted.push_back(kaplan::plug_loss_Pa_per_m(row.rheology.tau0_ll_Pa,
                                                  kaplan::interface_viscous_constant_Pas_m(row.rheology.mu_ll_Pas, e),
                                                  row.mean_velocity_m_s(), 0.5 * row.diameter_m));
    const ErrorMetrics fit = error_metrics(fitted, calculated);
    t.fitted_mape_vs_calculated_percent = fit.mape_percent;
    t.fitted_max_vs_calculated_percent = fit.max_abs_percent;
  }
  if (!eq13.empty()) t.eq13_si_mape_percent = error_metrics(eq13, measured_eq13).mape_percent;
  return t;
}

std::string mpa(std::optional<double> pa, int digits = 4) {
  return pa ? fmt::format("{:.{}f}", units::pa_to_mpa(*pa), digits) : std::string("");
}
std::string error_percent(std::optional<double> predicted, double measured) {
  return predicted ? fmt::format("{:+.1f}", relative_error_percent(*predicted, measured)) : std::string("");
}

// Plot groups for loss against flow: one per mix (and section kind, when there are several).
std::map<std::string, std::vector<size_t>> flow_groups(const ValidationReport& report) {
  std::set<std::string> kinds;
  for (const auto& row : report.rows) kinds.insert(to_string(row.section));
  std::map<std::string, std::vector<size_t>> groups;
  for (size_t i = 0; i < report.rows.size(); ++i) {
    std::string key = report.rows[i].mix_id;
    if (kinds.size() > 1) key += std::string("_") + to_string(report.rows[i].section);
    groups[key].push_back(i);
  }
  return groups;
}

// Where a reference row sits in its file (ReferencePrediction keeps no line): line and the column
// of `field`, or {0, 0} when the file cannot be read again.
std::pair<int, int> locate_reference(const std::string& file, const ReferencePrediction& ref,
                                     const std::string& field) {
  try {
    const CsvTable t = read_csv(file);
    const int id = t.index("test_id"), name = t.index("reference"), column = t.index(field);
    if (id < 0 || name < 0) return {0, 0};
    for (const auto& row : t.rows) {
      if (static_cast<int>(row.fields.size()) <= std::max({id, name, column})) continue;
      if (row.fields[id].text == ref.test_id && row.fields[name].text == ref.reference)
        return {row.line, column >= 0 ? row.fields[column].column : 0};
    }
  } catch (const std::exception&) {
  }
  return {0, 0};
}

std::vector<const PredictionColumn*> all_columns(const ValidationReport& report) {
  std::vector<const PredictionColumn*> out;
  for (const auto& c : report.models) out.push_back(&c);
  for (const auto& c : report.references) out.push_back(&c);
  return out;
}
std::string column_title(const PredictionColumn& c) {
  return c.reference ? c.name + " (paper's number)" : c.name;
}

}  // namespace

std::string fill_densities_from_mixes(std::vector<MeasuredCase>& rows, const std::vector<Mix>& mixes,
                                      const std::string& mixes_file,
                                      const std::map<std::string, Material>& materials,
                                      const std::string& materials_file) {
  std::map<std::string, double> density_of;  // by mix id, computed once per mix
  std::vector<std::string> filled;
  for (auto& row : rows) {
    if (row.section != MeasuredSection::Vertical || row.density_kg_m3) continue;
    const auto mix = std::find_if(mixes.begin(), mixes.end(), [&](const Mix& m) { return m.id == row.mix_id; });
    if (mix == mixes.end() || !(mix->kg_per_m3.total() > 0)) continue;
    auto it = density_of.find(mix->id);
    if (it == density_of.end())
      it = density_of.emplace(mix->id, concrete_density_kg_m3(*mix, materials, materials_file)).first;
    row.density_kg_m3 = it->second;
    filled.push_back(row.test_id);
  }
  if (filled.empty()) return "";
  return fmt::format("{} vertical row(s) without density_kg_m3 (first: {}) take their mix's density from "
                     "`{}` and `{}` (batch mass / absolute volume, assumed no air)",
                     filled.size(), filled.front(), mixes_file, materials_file);
}

ValidationReport build_validation_report(const std::string& data_file, std::vector<MeasuredCase> rows,
                                         const std::string& references_file,
                                         const std::vector<ReferencePrediction>& references,
                                         const std::vector<const PressureModel*>& models,
                                         const std::function<void(const std::string&)>& progress) {
  ValidationReport report;
  report.data_file = data_file;
  report.references_file = references_file;
  report.rows = std::move(rows);
  if (report.rows.empty()) throw InputError(data_file, 0, 0, "the measurement table has no rows");

  std::vector<std::string> undensed;
  for (const auto& row : report.rows)
    if (row.section == MeasuredSection::Vertical && !row.density_kg_m3) undensed.push_back(row.test_id);
  if (!undensed.empty())
    report.notes.push_back(fmt::format(
        "{} vertical row(s) have no density_kg_m3 (first: {}); their lift rho g h uses each model's "
        "default (the analytical models: an assumed {} kg/m3)", undensed.size(), undensed.front(),
        circuit_terms::kAssumedDensity_kg_m3));

  // References first: they are checked against the data before any model runs.
  std::map<std::string, size_t> column_of;
  std::vector<Diagnostic> errors;
  for (const auto& ref : references) {
    auto [it, fresh] = column_of.emplace(ref.reference, report.references.size());
    if (fresh) {
      PredictionColumn c;
      c.name = ref.reference;
      c.description = reference_description(ref.reference);
      c.reference = true;
      c.predicted_Pa_per_m.assign(report.rows.size(), std::nullopt);
      report.references.push_back(std::move(c));
    }
    std::optional<size_t> match;
    for (size_t i = 0; i < report.rows.size(); ++i) {
      if (report.rows[i].test_id != ref.test_id) continue;
      if (!match || report.rows[i].section == MeasuredSection::Horizontal) match = i;
    }
    if (!match) {
      const auto [line, col] = locate_reference(references_file, ref, "test_id");
      errors.push_back({references_file, line, col,
                        fmt::format("reference '{}' for test_id '{}' matches no row of {}",
                                    ref.reference, ref.test_id, data_file)});
      continue;
    }
    const auto& row = report.rows[*match];
    if (std::abs(row.flow_m3_s - ref.flow_m3_s) > 1e-9 * row.flow_m3_s) {
      const auto [line, col] = locate_reference(references_file, ref, "flow_m3h");
      errors.push_back({references_file, line, col,
                        fmt::format("reference '{}' for test_id '{}' is at {} m3/h but the measured row "
                                    "({}:{}) is at {} m3/h", ref.reference, ref.test_id,
                                    units::m3s_to_m3h(ref.flow_m3_s), row.file, row.line,
                                    units::m3s_to_m3h(row.flow_m3_s))});
      continue;
    }
    report.references[it->second].predicted_Pa_per_m[*match] = ref.predicted_Pa_per_m;
  }
  if (!errors.empty()) throw InputError(errors);
  for (auto& c : report.references) fill_metrics(c, report.rows);

  for (const PressureModel* model : models) {
    const auto start = std::chrono::steady_clock::now();
    if (progress) progress(fmt::format("model {}: {} rows ...", model->name(), report.rows.size()));
    PredictionColumn c;
    c.name = model->name();
    c.description = model->summary();
    try {
      for (double v : predict_losses(*model, report.rows)) c.predicted_Pa_per_m.emplace_back(v);
    } catch (const std::exception&) {
      // Row by row: a row the model refuses (UsageError, InfeasibleError: e.g. no slump for jgj) is
      // reported as refused for that model; any other failure stops the report at its row.
      std::vector<std::string> refused;
      std::string first_reason;
      for (const auto& row : report.rows) {
        try {
          c.predicted_Pa_per_m.emplace_back(model->predict(row.to_case()).sections.front().pressure_loss_Pa_per_m);
        } catch (const UsageError& e) {
          c.predicted_Pa_per_m.emplace_back(std::nullopt);
          refused.push_back(row.test_id);
          if (first_reason.empty()) first_reason = e.what();
        } catch (const InfeasibleError& e) {
          c.predicted_Pa_per_m.emplace_back(std::nullopt);
          refused.push_back(row.test_id);
          if (first_reason.empty()) first_reason = e.what();
        } catch (const std::exception&) {
          throw_row_failure(*model, report.rows);
        }
      }
      report.notes.push_back(fmt::format("model `{}` refused {} of {} rows ({}): {}; its metrics are over the rest",
                                         c.name, refused.size(), report.rows.size(), fmt::join(refused, ", "),
                                         first_reason));
      if (progress) progress(report.notes.back());
      if (refused.size() == report.rows.size()) continue;
    }
    fill_metrics(c, report.rows);
    if (progress)
      progress(fmt::format("model {}: done in {:.2f} s, MAPE {:.2f} %", c.name,
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                           c.metrics.mape_percent));
    report.models.push_back(std::move(c));
  }

  const bool has_table7 = std::any_of(report.references.begin(), report.references.end(), [](const auto& c) {
    return c.name == kPaperDem || c.name == kPaperCalculated;
  });
  if (has_table7) report.table7 = reconcile_table7(report);
  return report;
}

std::string report_markdown(const ValidationReport& report) {
  std::string md = "# pumpsim validation report\n\n";
  if (!report.command.empty()) md += fmt::format("Produced by `{}`.\n\n", report.command);
  md += fmt::format("- Measured data: `{}` ({} rows). Values are pressure losses per metre of pipe, MPa/m.\n",
                    report.data_file, report.rows.size());
  if (!report.references_file.empty())
    md += fmt::format("- Reference predictions: `{}`. Columns marked **(paper's number)** are the "
                      "paper's own published values, shown for comparison; they are not computed by pumpsim.\n",
                      report.references_file);
  for (const auto& m : report.models) md += fmt::format("- Model `{}`: {}.\n", m.name, m.description);
  for (const auto& r : report.references) md += fmt::format("- Reference `{}`: {}.\n", r.name, r.description);

  for (const auto& note : report.notes) md += fmt::format("- Note: {}.\n", note);
  md += "\n## Errors against the measured losses\n\n"
        "MAPE: mean |predicted - measured| / measured; bias: the signed mean of the same; RMSE in MPa/m; "
        "largest: the largest |relative error| and its row.\n\n"
        "| predictor | n | MAPE % | bias % | RMSE MPa/m | largest % (row) |\n"
        "|---|---:|---:|---:|---:|---|\n";
  for (const auto* c : all_columns(report))
    md += fmt::format("| {} | {} | {:.2f} | {:+.2f} | {:.4f} | {:.1f} ({}) |\n",
                      c->reference ? fmt::format("{} **(paper's number)**", c->name) : fmt::format("`{}`", c->name),
                      c->metrics.n, c->metrics.mape_percent, c->metrics.bias_percent,
                      units::pa_to_mpa(c->metrics.rmse), c->metrics.max_abs_percent, c->max_row_id);

  if (report.table7) {
    const auto& t = *report.table7;
    md += "\n## Table 7 reconciled\n\n";
    if (t.paper_calculated_mape_percent)
      md += fmt::format("- The paper's **calculated** row against the test row, recomputed from Table 7 "
                        "over {} rows: **{:.2f} %** (the paper prints {:.2f} %).\n",
                        t.n_calculated, *t.paper_calculated_mape_percent, kPaperPrintedCalculatedErrorPercent);
    if (t.paper_dem_mape_percent)
      md += fmt::format("- The paper's **simulation** (DEM) row against the test row, recomputed over {} "
                        "rows: **{:.2f} %**; the paper prints {:.2f} %, which the rows do not give.\n",
                        t.n_dem, *t.paper_dem_mape_percent, kPaperPrintedDemErrorPercent);
    if (t.eq13_si_mape_percent)
      md += fmt::format("- Eq. (13) in consistent SI units (`kaplan`, e = 3 mm, k = 1) on the same rows: "
                        "**{:.2f} %**, in the sheared regime on {} of the {} rows. It predicts far less "
                        "than the test, not more: the measured loss lies above eq. (13)'s no-slip "
                        "Bingham ceiling on {} of the {} rows, so no layer thickness e lets eq. (13) "
                        "reach it there.\n",
                        *t.eq13_si_mape_percent, t.eq13_sheared_rows, t.n_calculated,
                        t.measured_above_ceiling, t.n_calculated);
    if (!t.per_flow_ratio_range.empty()) {
      md += "- The calculated row is nearly proportional to the layer's viscosity mu_LL alone:";
      for (const auto& [flow, range] : t.per_flow_ratio_range)
        md += fmt::format(" {:.4f} to {:.4f} MPa/m per Pa.s at {} m3/h;", range.first, range.second, flow);
      md.back() = '.';
      md += "\n";
    }
    if (t.n_calculated > 0)
      md += fmt::format("- {} of its {} values exceed eq. (13)'s no-slip Bingham ceiling "
                        "(2/R)(4 mu U/R + 4 tau0/3), which the sheared form cannot pass for any e.\n",
                        t.calculated_above_ceiling, t.n_calculated);
    if (t.fitted_layer_thickness_m)
      md += fmt::format("- It is matched by the **plug** form of eq. (13), P/L = (2/R)(tau0_LL + mu_LL U / e), "
                        "with a fitted layer thickness **e = {:.3f} mm** instead of 3 mm (relative least "
                        "squares over the {} rows): the fit reproduces the row within {:.2f} % on average, "
                        "{:.2f} % at most. So the calculated row is the paper's number, not eq. (13) in SI.\n",
                        units::m_to_mm(*t.fitted_layer_thickness_m), t.n_calculated,
                        t.fitted_mape_vs_calculated_percent, t.fitted_max_vs_calculated_percent);
  }

  md += "\n## Every row (MPa/m; error in % of the measured)\n\n| test | mix | section | flow m3/h | measured |";
  std::string rule = "|---|---|---|---:|---:|";
  for (const auto* c : all_columns(report)) {
    md += fmt::format(" {} | err % |", column_title(*c));
    rule += "---:|---:|";
  }
  md += "\n" + rule + "\n";
  for (size_t i = 0; i < report.rows.size(); ++i) {
    const auto& row = report.rows[i];
    md += fmt::format("| {} | {} | {} | {:g} | {:.4f} |", row.test_id, row.mix_id, to_string(row.section),
                      units::m3s_to_m3h(row.flow_m3_s), units::pa_to_mpa(row.measured_Pa_per_m));
    for (const auto* c : all_columns(report))
      md += fmt::format(" {} | {} |", mpa(c->predicted_Pa_per_m[i]),
                        error_percent(c->predicted_Pa_per_m[i], row.measured_Pa_per_m));
    md += "\n";
  }

  md += "\n## Plots\n\nMeasured against predicted, every model and reference (the dashed line is "
        "measured = predicted):\n\n![parity](parity.svg)\n\nLoss per metre against flow:\n\n";
  for (const auto& [group, indices] : flow_groups(report)) {
    (void)indices;
    md += fmt::format("![{0}](loss_vs_flow_{1}.svg)\n", group, safe_file_name(group));
  }
  if (report.slump) md += slump_section_markdown(*report.slump);
  return md;
}

std::string report_csv(const ValidationReport& report) {
  std::string csv = "test_id,mix_id,section,flow_m3h,measured_MPa_per_m";
  for (const auto& c : report.models) csv += fmt::format(",{0}_MPa_per_m,{0}_error_percent", c.name);
  for (const auto& c : report.references)
    csv += fmt::format(",reference_{0}_MPa_per_m,reference_{0}_error_percent", c.name);
  csv += ",data_line\n";
  for (size_t i = 0; i < report.rows.size(); ++i) {
    const auto& row = report.rows[i];
    csv += fmt::format("{},{},{},{:g},{:.6g}", row.test_id, row.mix_id, to_string(row.section),
                       units::m3s_to_m3h(row.flow_m3_s), units::pa_to_mpa(row.measured_Pa_per_m));
    for (const auto* c : all_columns(report)) {
      const auto& p = c->predicted_Pa_per_m[i];
      csv += p ? fmt::format(",{:.6g},{:.4f}", units::pa_to_mpa(*p),
                             relative_error_percent(*p, row.measured_Pa_per_m))
               : std::string(",,");
    }
    csv += fmt::format(",{}\n", row.line);
  }
  return csv;
}

nlohmann::json report_json(const ValidationReport& report) {
  const auto summary = [](const PredictionColumn& c) {
    return nlohmann::json{{"mape_percent", c.metrics.mape_percent},
                          {"bias_percent", c.metrics.bias_percent},
                          {"rmse_MPa_per_m", units::pa_to_mpa(c.metrics.rmse)},
                          {"max_abs_percent", c.metrics.max_abs_percent},
                          {"max_row", c.max_row_id},
                          {"n", c.metrics.n},
                          {"description", c.description}};
  };
  nlohmann::json j;
  j["data_file"] = report.data_file;
  j["references_file"] = report.references_file;
  j["n_rows"] = report.rows.size();
  j["notes"] = report.notes;
  j["models"] = nlohmann::json::object();
  for (const auto& c : report.models) j["models"][c.name] = summary(c);
  j["references"] = nlohmann::json::object();
  for (const auto& c : report.references) j["references"][c.name] = summary(c);
  if (report.table7) {
    const auto& t = *report.table7;
    nlohmann::json r;
    const auto put = [&](const char* key, const std::optional<double>& v) {
      r[key] = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    };
    put("paper_calculated_mape_percent", t.paper_calculated_mape_percent);
    r["paper_calculated_printed_percent"] = kPaperPrintedCalculatedErrorPercent;
    put("paper_dem_mape_percent", t.paper_dem_mape_percent);
    r["paper_dem_printed_percent"] = kPaperPrintedDemErrorPercent;
    put("eq13_si_mape_percent", t.eq13_si_mape_percent);
    r["fitted_plug_layer_thickness_mm"] =
        t.fitted_layer_thickness_m ? nlohmann::json(units::m_to_mm(*t.fitted_layer_thickness_m)) : nlohmann::json(nullptr);
    r["fitted_mape_vs_calculated_percent"] = t.fitted_mape_vs_calculated_percent;
    r["fitted_max_vs_calculated_percent"] = t.fitted_max_vs_calculated_percent;
    r["calculated_above_no_slip_ceiling"] = t.calculated_above_ceiling;
    r["measured_above_no_slip_ceiling"] = t.measured_above_ceiling;
    r["eq13_sheared_rows"] = t.eq13_sheared_rows;
    r["n_calculated"] = t.n_calculated;
    r["n_dem"] = t.n_dem;
    j["table7_reconciliation"] = r;
  }
  if (report.slump) j["slump_test_dem"] = slump_section_json(*report.slump);
  j["rows"] = nlohmann::json::array();
  for (size_t i = 0; i < report.rows.size(); ++i) {
    const auto& row = report.rows[i];
    nlohmann::json jr = {{"test_id", row.test_id},
                         {"mix_id", row.mix_id},
                         {"section", to_string(row.section)},
                         {"flow_m3h", units::m3s_to_m3h(row.flow_m3_s)},
                         {"measured_MPa_per_m", units::pa_to_mpa(row.measured_Pa_per_m)}};
    for (const auto* c : all_columns(report))
      jr[c->reference ? "reference_" + c->name + "_MPa_per_m" : c->name + "_MPa_per_m"] =
          c->predicted_Pa_per_m[i] ? nlohmann::json(units::pa_to_mpa(*c->predicted_Pa_per_m[i]))
                                   : nlohmann::json(nullptr);
    j["rows"].push_back(jr);
  }
  return j;
}

std::vector<std::string> write_validation_report(const ValidationReport& report,
                                                 const std::string& folder) {
  ensure_directory(folder);
  std::vector<std::string> written;
  const auto write = [&](const std::string& name, const std::string& content) {
    const std::string path = join_path(folder, name);
    write_file_atomic(path, content);
    written.push_back(path);
  };
  std::vector<std::string> missing;  // plots gnuplot did not draw: the report says so

  const int model_points[] = {7, 5, 9, 11, 13, 15};
  const int reference_points[] = {6, 4, 8, 10, 12, 14};
  const auto point_type = [&](const PredictionColumn& c, size_t k) {
    return c.reference ? reference_points[k % 6] : model_points[k % 6];
  };

  PlotSpec parity;
  parity.title = "Pressure loss per metre: predicted against measured";
  parity.x_label = "measured pressure loss per metre of pipe, MPa/m";
  parity.y_label = "predicted pressure loss per metre of pipe, MPa/m";
  parity.parity_line = true;
  // Log axes: the models span a factor of 30 (jgj and kaplan far below, dem above), and on a linear
  // axis the low ones were a smear along the bottom; on log axes every model is readable and a
  // constant factor is a constant offset from the parity line.
  parity.log_x = parity.log_y = true;
  // Outside: inside, the opaque key hid the paper's largest calculated values (0.19 MPa/m).
  parity.key_position = "outside right top";
  parity.width_px = 1150;
  size_t k = 0;
  for (const auto* c : all_columns(report)) {
    PlotSeries s;
    s.title = column_title(*c);
    s.point_type = point_type(*c, k++);
    for (size_t i = 0; i < report.rows.size(); ++i)
      if (c->predicted_Pa_per_m[i]) {
        s.x.push_back(units::pa_to_mpa(report.rows[i].measured_Pa_per_m));
        s.y.push_back(units::pa_to_mpa(*c->predicted_Pa_per_m[i]));
      }
    parity.series.push_back(std::move(s));
  }
  const std::string parity_base = join_path(folder, "parity");
  const bool parity_drawn = render_plot(parity, parity_base);
  written.push_back(parity_base + ".gp");
  if (parity_drawn) written.insert(written.end(), {parity_base + ".svg", parity_base + ".png"});
  else missing.push_back("parity");

  for (const auto& [group, indices] : flow_groups(report)) {
    PlotSpec spec;
    spec.title = fmt::format("Mix {}: loss per metre against flow", group);
    spec.x_label = "pumping flow rate, m3/h";
    spec.y_label = "pressure loss per metre of pipe, MPa/m";
    spec.y_min = 0.0;
    spec.key_position = "outside right top";
    spec.width_px = 1150;
    std::vector<size_t> order = indices;
    std::sort(order.begin(), order.end(),
              [&](size_t a, size_t b) { return report.rows[a].flow_m3_s < report.rows[b].flow_m3_s; });
    PlotSeries measured;
    measured.title = "measured";
    measured.style = "linespoints";
    measured.point_type = 7;
    for (size_t i : order) {
      measured.x.push_back(units::m3s_to_m3h(report.rows[i].flow_m3_s));
      measured.y.push_back(units::pa_to_mpa(report.rows[i].measured_Pa_per_m));
    }
    // The ceiling first, as the parity plot's y = x line: then model k is the same series index (so
    // the same colour and point) in both plots, and the measured points come last.
    PlotSeries ceiling;
    ceiling.title = "eq. (13) no-slip ceiling";
    ceiling.style = "lines";
    for (size_t i : order) {
      const auto& row = report.rows[i];
      ceiling.x.push_back(units::m3s_to_m3h(row.flow_m3_s));
      ceiling.y.push_back(units::pa_to_mpa(kaplan::no_slip_bingham_ceiling_Pa_per_m(
          row.rheology.tau0_Pa, row.rheology.mu_Pas, row.mean_velocity_m_s(), 0.5 * row.diameter_m)));
    }
    spec.series.push_back(std::move(ceiling));
    size_t kk = 0;
    for (const auto* c : all_columns(report)) {
      PlotSeries s;
      s.title = column_title(*c);
      s.style = "linespoints";
      s.point_type = point_type(*c, kk++);
      for (size_t i : order)
        if (c->predicted_Pa_per_m[i]) {
          s.x.push_back(units::m3s_to_m3h(report.rows[i].flow_m3_s));
          s.y.push_back(units::pa_to_mpa(*c->predicted_Pa_per_m[i]));
        }
      spec.series.push_back(std::move(s));
    }
    spec.series.push_back(measured);
    const std::string base = join_path(folder, "loss_vs_flow_" + safe_file_name(group));
    const bool drawn = render_plot(spec, base);
    written.push_back(base + ".gp");
    if (drawn) written.insert(written.end(), {base + ".svg", base + ".png"});
    else missing.push_back("loss_vs_flow_" + safe_file_name(group));
  }
  std::string md = report_markdown(report);
  if (!missing.empty()) {
    md += "\n## Missing plots\n\ngnuplot did not draw these (its message is on the command's stderr); "
          "their scripts (.gp) are written:\n\n";
    for (const auto& m : missing) md += fmt::format("- {}.svg / {}.png\n", m, m);
  }
  write("report.md", md);
  write("report.csv", report_csv(report));
  write("report.json", report_json(report).dump(2) + "\n");
  write("report.html", markdown_to_html(md, "pumpsim validation report", folder));  // inlines the drawn SVGs
  return written;
}

}  // namespace pumpsim
