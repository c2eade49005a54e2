// The side-by-side report: metrics by hand, the e fit against a closed form, and the report on
// the bundled data reproducing the paper's Table 7 statistics.
#include <catch2/catch.hpp>

#include "models/analytical/jgj_model.hpp"
#include "models/analytical/kaplan_eq13.hpp"
#include "models/analytical/kaplan_model.hpp"
#include "src/core/errors.hpp"
#include "src/io/tables.hpp"
#include "validation/metrics.hpp"
#include "validation/report.hpp"
#include "validation/report_table7.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {
ValidationReport bundled_report(const std::vector<const PressureModel*>& models) {
  return build_validation_report(data_path("pumping_test.csv"), load_measurements(data_path("pumping_test.csv")),
                                 data_path("reference_predictions.csv"),
                                 load_reference_predictions(data_path("reference_predictions.csv")), models);
}
const PredictionColumn& column(const std::vector<PredictionColumn>& columns, const std::string& name) {
  for (const auto& c : columns)
    if (c.name == name) return c;
  FAIL("no column " << name);
  return columns.front();
}
}  // namespace

TEST_CASE("Report metrics: MAPE, bias, RMSE and largest error by hand", "[validation]") {
  // relative errors +10 %, -20 %, 0 %: MAPE 10 %, bias -3.333 %, largest 20 % (row 1);
  // RMSE = sqrt((0.1^2 + 0.2^2 + 0) / 3) = sqrt(0.0166667) = 0.129099
  const ErrorMetrics m = error_metrics({1.1, 0.8, 2.0}, {1.0, 1.0, 2.0});
  CHECK(m.n == 3);
  CHECK(m.mape_percent == Approx(10.0).epsilon(1e-12));
  CHECK(m.bias_percent == Approx(-10.0 / 3).epsilon(1e-12));
  CHECK(m.rmse == Approx(0.1290994).epsilon(1e-6));
  CHECK(m.max_abs_percent == Approx(20.0).epsilon(1e-12));
  CHECK(m.max_index == 1);
}

TEST_CASE("Report Table 7: the plug-form fit recovers the e that generated the values", "[validation]") {
  auto rows = load_measurements(data_path("pumping_test.csv"));
  std::vector<double> generated;
  for (const auto& r : rows)  // exact plug-form values with e = 0.7 mm
    generated.push_back(kaplan::plug_loss_Pa_per_m(r.rheology.tau0_ll_Pa, r.rheology.mu_ll_Pas / 0.0007,
                                                   r.mean_velocity_m_s(), 0.5 * r.diameter_m));
  CHECK(fit_plug_layer_thickness_m(rows, generated) == Approx(0.0007).epsilon(1e-12));
}

TEST_CASE("Report on the bundled data reproduces 152.71 % and 4.95 % and fits e = 0.535 mm", "[validation]") {
  const auto kaplan = KaplanModel::make({});
  const auto jgj = JgjModel::make({});
  const ValidationReport report = bundled_report({kaplan.get(), jgj.get()});
  REQUIRE(report.rows.size() == 18);
  const auto& calculated = column(report.references, "paper_calculated");
  const auto& dem = column(report.references, "paper_dem");
  CHECK(calculated.metrics.n == 18);
  CHECK(calculated.metrics.mape_percent == Approx(152.71).margin(0.005));
  CHECK(dem.metrics.n == 18);
  CHECK(dem.metrics.mape_percent == Approx(4.95).margin(0.005));
  REQUIRE(report.table7);
  CHECK(report.table7->fitted_layer_thickness_m.value() == Approx(0.000535).margin(0.0000015));
  CHECK(report.table7->fitted_max_vs_calculated_percent < 0.5);
  CHECK(report.table7->calculated_above_ceiling == 18);
  // The measured loss is above the ceiling on all rows but A1-20 (0.0367 < 0.03736 MPa/m:
  // 40 (4 x 16 x 0.70736 / 0.05 + 4 x 21.4 / 3) = 37358 Pa/m).
  CHECK(report.table7->measured_above_ceiling == 17);
  CHECK(report.table7->eq13_sheared_rows == 18);
  // Eq. (13) in SI for B1 at 15 m3/h is the 0.0115 MPa/m of the hand calculation.
  const auto& k = column(report.models, "kaplan");
  for (size_t i = 0; i < report.rows.size(); ++i)
    if (report.rows[i].test_id == "B1-15") CHECK(k.predicted_Pa_per_m[i].value() == Approx(11490.55).epsilon(1e-5));
  CHECK(report.table7->eq13_si_mape_percent.value() == Approx(k.metrics.mape_percent));
  CHECK(k.metrics.bias_percent < 0);  // eq. (13) in SI under-predicts every row

  const std::string md = report_markdown(report);
  CHECK_THAT(md, Contains("paper_calculated **(paper's number)**"));
  CHECK_THAT(md, Contains("152.71 %"));
  CHECK_THAT(md, Contains("4.95 %"));
  CHECK_THAT(md, Contains("the paper prints 4.59 %"));
  CHECK_THAT(md, Contains("e = 0.535 mm"));
  const auto json = report_json(report);
  CHECK(json["models"]["kaplan"]["n"] == 18);
  CHECK(json["models"]["kaplan"].contains("rmse_MPa_per_m"));
  CHECK(json["references"]["paper_dem"]["mape_percent"].get<double>() == Approx(4.95).margin(0.005));
  const std::string csv = report_csv(report);
  CHECK_THAT(csv, Contains("reference_paper_calculated_MPa_per_m"));
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 19);
}

TEST_CASE("Report: a reference that matches no row is refused naming the file", "[validation]") {
  auto rows = load_measurements(data_path("pumping_test.csv"));
  ReferencePrediction stray{"Z9-15", "Z9", 15.0 / 3600, "paper_dem", 30000, "made up"};
  try {
    build_validation_report("data.csv", rows, "refs.csv", {stray}, {});
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(e.diagnostics().front().file == "refs.csv");
    CHECK_THAT(e.what(), Contains("test_id 'Z9-15' matches no row"));
  }
}

TEST_CASE("Report: a row a model refuses is reported as refused for that model, the rest still measured",
          "[validation]") {
  auto rows = load_measurements(data_path("pumping_test.csv"));
  rows[3].slump_m.reset();  // B1-15
  const auto jgj = JgjModel::make({});
  const ValidationReport report = build_validation_report("data.csv", rows, "", {}, {jgj.get()});
  REQUIRE(report.models.size() == 1);
  CHECK(report.models[0].metrics.n == 17);
  CHECK_FALSE(report.models[0].predicted_Pa_per_m[3].has_value());
  REQUIRE_FALSE(report.notes.empty());
  CHECK_THAT(report.notes.back(), Contains("`jgj` refused 1 of 18 rows (B1-15)") && Contains("needs the slump"));
  // A model that refuses every row is left out of the metrics, and said so.
  for (auto& r : rows) r.slump_m.reset();
  const ValidationReport none = build_validation_report("data.csv", rows, "", {}, {jgj.get()});
  CHECK(none.models.empty());
  CHECK_THAT(none.notes.back(), Contains("refused 18 of 18 rows"));
}

TEST_CASE("Report: vertical rows without a density are noted and lift the assumed density", "[validation]") {
  auto rows = load_measurements(data_path("pumping_test.csv"));
  rows.resize(1);  // A1-15
  rows[0].section = MeasuredSection::Vertical;
  const auto kaplan = KaplanModel::make({});
  const ValidationReport report = build_validation_report("data.csv", rows, "", {}, {kaplan.get()});
  REQUIRE(report.notes.size() == 1);
  CHECK_THAT(report.notes[0], Contains("assumed 2400 kg/m3"));
  CHECK_THAT(report_markdown(report), Contains("1 vertical row(s) have no density_kg_m3 (first: A1-15)"));
  // one metre rising one metre: friction of a metre plus 2400 x 9.81 x 1 = 23544 Pa
  const double friction = kaplan->predict(load_measurements(data_path("pumping_test.csv"))[0].to_case())
                              .sections.front().pressure_loss_Pa_per_m;
  CHECK(report.models[0].predicted_Pa_per_m[0].value() == Approx(friction + 23544.0).epsilon(1e-9));
}
