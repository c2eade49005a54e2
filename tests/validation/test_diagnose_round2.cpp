// The closed loop's second round: text columns as groupings (read, tested, a factor per level
// cross-validated without seeing its own rows), forward selection over several effects, outliers
// named by the robust rule, a shear-thinning (Herschel-Bulkley) layer, honest intervals and
// physical ranges, and the corrected model with several effects saved and predicting. Each kind of
// synthetic table is made by the same code as `pumpsim synth` on seeds no other test uses.
#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"
#include "tests/validation/test_diagnose_model.hpp"
#include "validation/diagnose/corrected_model.hpp"
#include "validation/diagnose/diagnose.hpp"
#include "validation/diagnose/report.hpp"
#include "validation/effects/library.hpp"
#include "validation/evaluate.hpp"
#include "validation/synth.hpp"

using namespace pumpsim;
using pumpsim::testing::b1_case;

namespace {

std::shared_ptr<const PressureModel> round2_kaplan() {
  cli::register_all_models();
  return ModelRegistry::global().make("kaplan");
}

struct Table {
  std::vector<MeasuredCase> rows;
  std::string csv;
};

Table synthetic(const PressureModel& truth, std::uint64_t seed, std::vector<double> flows_m3h,
                std::vector<double> diameters_m, std::vector<RandomLabel> labels = {}, int blunders = 0) {
  SynthDesign design = testing::paper_mix_design(flows_m3h, std::move(diameters_m));
  design.random_labels = std::move(labels);
  SynthOptions o;
  o.noise_relative = 0.02;
  o.seed = seed;
  o.blunders = blunders;
  o.description = "test";
  Table t;
  t.csv = synth_measurements_csv(truth, design, o);
  const std::string path = fmt::format("/tmp/pumpsim_test_round2_{}-{}.csv", seed, ::getpid());
  write_file_atomic(path, t.csv);
  t.rows = load_measurements(path);
  std::remove(path.c_str());
  return t;
}

DiagnoseOptions quick() {
  DiagnoseOptions o;
  o.permutations = 99;
  o.covariate_columns = 2;
  return o;
}

const ParameterEstimate* estimate(const FitResult& fit, const std::string& name) {
  for (const auto& e : fit.estimates)
    if (e.name == name) return &e;
  return nullptr;
}

void check_inside(const FitResult& fit, const std::string& name, double truth) {
  const ParameterEstimate* e = estimate(fit, name);
  INFO("parameter " << name);
  REQUIRE(e != nullptr);
  INFO(estimate_text(*e) << ", true " << truth);
  CHECK(e->status.empty());
  CHECK(e->ci_low <= truth);
  CHECK(truth <= e->ci_high);
}

bool keeps(const Diagnosis& d, const std::string& effect) {
  for (const auto& e : d.chosen_candidate.effects)
    if (e->name() == effect) return true;
  return false;
}

std::string kept(const Diagnosis& d) { return d.chosen_candidate.effects.empty() ? "none" : d.chosen_candidate.name(); }

}  // namespace

TEST_CASE("Diagnose round 2: a text column is read as a grouping; a column mixing numbers and text is refused",
          "[diagnose][csv]") {
  const std::string head =
      "test_id,mix_id,section,diameter_mm,flow_m3h,tau0_Pa,mu_Pas,tau0_ll_Pa,mu_ll_Pas,measured_MPa_per_m,pipe_line\n";
  const auto rows = load_measurements_from_text(head + "T1,B1,horizontal,100,15,28,20.1,12.2,2.2,0.04,L1\n"
                                                       "T2,B1,horizontal,100,20,28,20.1,12.2,2.2,0.05,L2\n",
                                                "lines.csv");
  REQUIRE(rows.size() == 2);
  CHECK(rows[1].labels.at("pipe_line") == "L2");
  CHECK(rows[0].covariates.count("pipe_line") == 0);
  CHECK(rows[0].to_case().labels.at("pipe_line") == "L1");
  try {
    load_measurements_from_text(head + "T1,B1,horizontal,100,15,28,20.1,12.2,2.2,0.04,1\n"
                                       "T2,B1,horizontal,100,20,28,20.1,12.2,2.2,0.05,L2\n",
                                "mixed.csv");
    FAIL("a mixed column was accepted");
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("mixed.csv:3:") != std::string::npos);
    CHECK(what.find("mixes numbers") != std::string::npos);
  }
}

TEST_CASE("Effects: group_factor scales each section's wall friction by its level's factor, 1 for a level not fitted",
          "[effects]") {
  const auto plug = std::make_shared<testing::PlugLayerModel>();
  Case c = b1_case();
  const double base = first_section_loss_Pa_per_m(*plug, c);
  const EffectModel m(plug, make_effect("group_factor", "pipe_line", "", 0, 1, {"L1", "L2"}), {1.1, 0.7});
  c.labels["pipe_line"] = "L2";
  CHECK(first_section_loss_Pa_per_m(m, c) == Approx(0.7 * base).epsilon(1e-12));
  c.labels["pipe_line"] = "L1";
  CHECK(first_section_loss_Pa_per_m(m, c) == Approx(1.1 * base).epsilon(1e-12));
  c.labels["pipe_line"] = "L9";
  CHECK(first_section_loss_Pa_per_m(m, c) == Approx(base).epsilon(1e-12));
  CHECK_THROWS_AS(make_effect("group_factor", "pipe_line"), UsageError);  // no levels
}

TEST_CASE("Effects: herschel_bulkley_layer turns the layer's eta U into s eta U0 (U / U0)^n", "[effects]") {
  const auto plug = std::make_shared<testing::PlugLayerModel>();
  const Case c = b1_case();
  const double U = c.operating.flow_m3_s / (units::pi * 0.05 * 0.05), U0 = 0.8, eta = 2.2 / 0.003;
  const EffectModel m(plug, make_effect("herschel_bulkley_layer", "", "", U0), {1.3, 0.45});
  // Plug branch: dP/dL = (2 / R) (tau0_LL + s eta U0 (U / U0)^n).
  CHECK(first_section_loss_Pa_per_m(m, c) ==
        Approx(2.0 / 0.05 * (12.2 + 1.3 * eta * U0 * std::pow(U / U0, 0.45))).epsilon(1e-12));
  const EffectModel same(plug, make_effect("herschel_bulkley_layer", "", "", U0), {1.0, 1.0});
  CHECK(first_section_loss_Pa_per_m(same, c) == Approx(first_section_loss_Pa_per_m(*plug, c)).epsilon(1e-12));
}

TEST_CASE("Diagnose round 2: in a fold, a level absent from the training rows gets no factor fitted on the rows it "
          "predicts", "[diagnose]") {
  std::vector<Case> cases(7, b1_case());
  const char* line[] = {"L1", "L1", "L1", "L2", "L2", "L2", "L3"};
  for (int i = 0; i < 7; ++i) cases[static_cast<std::size_t>(i)].labels["pipe_line"] = line[i];
  std::vector<std::pair<std::string, int>> dropped;
  const std::vector<std::size_t> all = {0, 1, 2, 3, 4, 5, 6};
  CHECK(fitted_levels(cases, all, "pipe_line", &dropped) == std::vector<std::string>{"L1", "L2"});
  REQUIRE(dropped.size() == 1);
  CHECK(dropped[0] == std::pair<std::string, int>{"L3", 1});
  Candidate cand{{make_effect("group_factor", "pipe_line", "", 0, 1, {"L1", "L2"})}};
  std::vector<double> start = {1.5, 0.5};
  // Training on L1's rows and one L2 row: L2 has too few rows there, so its factor is dropped
  // (factor 1 on its held-out rows) and only L1's is fitted.
  const Candidate r = restrict_levels(cand, cases, {0, 1, 2, 3}, &start);
  REQUIRE(r.effects.size() == 1);
  CHECK(r.effects[0]->levels() == std::vector<std::string>{"L1"});
  CHECK(start == std::vector<double>{1.5});
}

TEST_CASE("Diagnose round 2: two effects at once are both found by forward selection, values inside the intervals",
          "[diagnose][synthetic]") {
  const auto base = round2_kaplan();
  const auto wall = std::make_shared<EffectModel>(base, make_effect("yield_wall_stress"), std::vector<double>{5.0});
  const auto truth = std::make_shared<EffectModel>(wall, make_effect("covariate_linear", "fines_pct", "", 0.0),
                                                   std::vector<double>{0.0, 600.0});
  const auto t = synthetic(*truth, 4201, {10, 15, 20, 25}, {0.1, 0.125});
  const Diagnosis d = diagnose(base, t.rows, quick());
  INFO("kept " << kept(d) << "; " << d.stop_reason);
  REQUIRE(d.steps.size() >= 2);
  CHECK(keeps(d, "yield_wall_stress"));
  CHECK(keeps(d, "covariate_linear[fines_pct]"));
  CHECK(d.chosen_candidate.effects.size() == 2);
  // In a multi-effect model, parameters carry their effect's name.
  check_inside(d.final_fit, "yield_wall_stress.c", 5.0);
  double reference = 0;
  for (const auto& e : d.chosen_candidate.effects)
    if (e->kind() == "covariate_linear") reference = e->covariate_reference();
  check_inside(d.final_fit, "covariate_linear[fines_pct].b", 600.0);
  check_inside(d.final_fit, "covariate_linear[fines_pct].a", 600.0 * reference);
  CHECK(d.after_structure.is_noise);
  CHECK(d.stop_reason.find("noise") != std::string::npos);
  // Each step beat the one before under cross-validation.
  for (const auto& st : d.steps) CHECK(st.cv_mape_percent < st.previous_cv_mape_percent);

  // The saved model with both effects predicts what the diagnosis predicts, through the registry.
  const std::string path = "/tmp/pumpsim_test_round2_model-" + std::to_string(::getpid()) + ".json";
  write_file_atomic(path, diagnosis_corrected_model_json(d));
  const auto loaded = load_corrected_model(path, ModelRegistry::global());
  for (std::size_t i = 0; i < 5; ++i)
    CHECK(first_section_loss_Pa_per_m(*loaded, t.rows[i].to_case()) == Approx(d.after_Pa_per_m[i]).epsilon(1e-9));
  std::remove(path.c_str());
}

TEST_CASE("Diagnose round 2: a text-column effect is found as a factor per level on the wall stress",
          "[diagnose][synthetic]") {
  const auto base = round2_kaplan();
  const auto wall = std::make_shared<EffectModel>(base, make_effect("yield_wall_stress"), std::vector<double>{5.0});
  const auto truth = std::make_shared<EffectModel>(
      wall, make_effect("group_factor", "pipe_line", "", 0, 1, {"L1", "L2", "L3"}), std::vector<double>{1.0, 1.35, 0.8});
  const auto t = synthetic(*truth, 4301, {10, 15, 20, 25}, {0.1, 0.125}, {{"pipe_line", {"L1", "L2", "L3"}}});
  const Diagnosis d = diagnose(base, t.rows, quick());
  INFO("kept " << kept(d) << "; " << d.stop_reason);
  CHECK(d.text_groupings == std::vector<std::string>{"pipe_line"});
  // The grouping is tested in the structure family before.
  bool tested = false;
  for (const auto& r : d.before_structure.ranked) tested = tested || (r.is_group && r.name == "pipe_line");
  CHECK(tested);
  REQUIRE(keeps(d, "group_factor[pipe_line]"));
  REQUIRE(keeps(d, "yield_wall_stress"));
  // The factors are found up to their common scale, which yield_wall_stress's c shares: the ratios
  // to L1 are the injected ones.
  const double f1 = estimate(d.final_fit, "group_factor[pipe_line].f[L1]")->value;
  CHECK(estimate(d.final_fit, "group_factor[pipe_line].f[L2]")->value / f1 == Approx(1.35).epsilon(0.04));
  CHECK(estimate(d.final_fit, "group_factor[pipe_line].f[L3]")->value / f1 == Approx(0.8).epsilon(0.04));
  CHECK(d.after_cv_mape_percent < 2.5);
}

TEST_CASE("Diagnose round 2: blunders in clean data are named as outliers, and not turned into an effect",
          "[diagnose][synthetic]") {
  const auto base = round2_kaplan();
  const auto t = synthetic(*base, 4401, {10, 15, 20, 25}, {0.1, 0.125}, {}, 3);
  const Diagnosis d = diagnose(base, t.rows, quick());
  INFO("kept " << kept(d) << "; with every row: "
               << (d.with_outliers ? d.with_outliers->model.name() : std::string("(not run)")));
  // The table's header names the blunder rows; the rule names exactly those.
  const auto at = t.csv.find("# Blunders: rows ");
  REQUIRE(at != std::string::npos);
  const std::string names = t.csv.substr(at + 17, t.csv.find(" recorded", at) - at - 17);
  REQUIRE(d.outliers.size() == 3);
  for (const auto& o : d.outliers) {
    CHECK(names.find(o.test_id) != std::string::npos);
    CHECK(o.residual < -0.5);  // measured 2.5 x: the model is 60 % low there
  }
  REQUIRE(d.with_outliers.has_value());
  CHECK(d.chosen_candidate.effects.empty());
  CHECK(d.after_structure.is_noise);
}

TEST_CASE("Diagnose round 2: a shear-thinning layer is found as herschel_bulkley_layer with its flow index",
          "[diagnose][synthetic]") {
  const auto base = round2_kaplan();
  const double U0_true = 0.6, n = 0.45, s = 1.2;
  const auto truth = std::make_shared<EffectModel>(base, make_effect("herschel_bulkley_layer", "", "", U0_true),
                                                   std::vector<double>{s, n});
  const auto t = synthetic(*truth, 4501, {8, 12, 18, 26, 36}, {0.1, 0.125});
  const Diagnosis d = diagnose(base, t.rows, quick());
  INFO("kept " << kept(d) << "; " << d.stop_reason);
  REQUIRE(keeps(d, "herschel_bulkley_layer"));
  const Effect* hb = nullptr;
  for (const auto& e : d.chosen_candidate.effects)
    if (e->kind() == "herschel_bulkley_layer") hb = e.get();
  const double U0 = hb->covariate_reference();
  const std::string prefix = d.chosen_candidate.effects.size() > 1 ? "herschel_bulkley_layer." : "";
  check_inside(d.final_fit, prefix + "n", n);
  // The same law about the diagnosis's U0: s' = s (U0_true / U0)^(1 - n).
  check_inside(d.final_fit, prefix + "s", s * std::pow(U0_true / U0, 1.0 - n));
}

TEST_CASE("Diagnose round 2: a fit outside its physical range is shown and not kept; a parameter moving with another "
          "is not identified", "[diagnose][synthetic]") {
  const auto base = round2_kaplan();
  // A pulsation of t2/t1 = 1.6 (the valve switch longer than the stroke) and its kaplan twin, the
  // filling coefficient k = 1 / 2.6 = 0.38: both outside their ranges.
  const auto truth = std::make_shared<EffectModel>(base, make_effect("pump_pulsation"), std::vector<double>{1.6});
  const auto t = synthetic(*truth, 4601, {10, 20}, {0.1, 0.125});
  DiagnoseOptions o = quick();
  o.effect_kinds = {"pump_pulsation", "filling_coefficient"};
  o.max_steps = 1;
  const Diagnosis d = diagnose(base, t.rows, o);
  bool shown = false;
  for (const auto& c : d.candidates)
    if (c.candidate.name() == "pump_pulsation") {
      shown = true;
      CHECK(c.out_of_range);
      CHECK(c.note.find("outside its physical range") != std::string::npos);
      CHECK(c.fit.values.at(0) == Approx(1.6).epsilon(0.05));
    }
  CHECK(shown);
  // Neither is kept alone (outside its range) nor as a pair (the two move together: not identified).
  CHECK(d.chosen_candidate.effects.empty());
  // The pair pump_pulsation + filling_coefficient: both only raise U, so one direction.
  std::vector<std::size_t> all(t.rows.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<Case> cases;
  for (const auto& r : t.rows) cases.push_back(r.to_case());
  const std::vector<double> measured = measured_losses(t.rows);
  const Candidate pair{{make_effect("pump_pulsation"), make_effect("filling_coefficient")}};
  const FitResult fit = fit_candidate(base, pair, {&cases, &measured, all}, {{0.5, 0.8}});
  REQUIRE(fit.ok);
  for (const auto& e : fit.estimates) {
    INFO(estimate_text(e));
    CHECK(!e.status.empty());
    CHECK(estimate_text(e).find('[') == std::string::npos);  // no interval printed
  }
}

TEST_CASE("Diagnose round 2: with no effect but a text column, at most 2 false claims in 20 seeds",
          "[diagnose][synthetic]") {
  const auto base = round2_kaplan();
  DiagnoseOptions o = quick();
  o.permutations = 49;
  o.covariate_columns = 1;
  int claims = 0, outlier_tables = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    const auto t = synthetic(*base, static_cast<std::uint64_t>(4700 + seed), {10, 20}, {0.1, 0.125},
                             {{"operator", {"anna", "ben", "carl"}}});
    o.seed = static_cast<std::uint64_t>(seed);
    const Diagnosis d = diagnose(base, t.rows, o);
    claims += !d.chosen_candidate.effects.empty();
    outlier_tables += !d.outliers.empty();
  }
  std::printf("clean tables with a text column: %d false claims in 20 seeds, %d with an outlier named\n", claims,
              outlier_tables);
  CHECK(claims <= 2);
}

TEST_CASE("Diagnose round 2: the same residual gets the same p before and after; one sign for residual and bias",
          "[diagnose]") {
  const auto base = round2_kaplan();
  const auto t = synthetic(*base, 4801, {10, 20}, {0.1, 0.125});
  const Diagnosis d = diagnose(base, t.rows, quick());
  REQUIRE(d.chosen_candidate.effects.empty());
  REQUIRE(d.before_structure.ranked.size() == d.after_structure.ranked.size());
  for (std::size_t i = 0; i < d.before_structure.ranked.size(); ++i)
    CHECK(d.before_structure.ranked[i].p_adjusted == d.after_structure.ranked[i].p_adjusted);
  // The structure's mean residual is the bias (in percent), with the same sign.
  CHECK(100 * d.before_structure.mean_residual == Approx(d.before.bias_percent).margin(1e-9));
}

TEST_CASE("Diagnose round 2: the commands on a table of pumpsim synth with two effects and a text column; the saved "
          "model predicts", "[diagnose][cli]") {
  const std::string data = "/tmp/pumpsim_test_round2_cli-" + std::to_string(::getpid()) + ".csv", out = "/tmp/pumpsim_test_round2_cli-" + std::to_string(::getpid());
  std::filesystem::remove_all(out);
  REQUIRE(cli::run({"synth", "--effect", "yield_wall_stress", "--param", "c=5", "--random-label", "pipe_line=L1,L2",
                    "--add-effect", "group_factor[pipe_line] f[L1]=1 f[L2]=1.4", "--diameters-mm", "100,125",
                    "--seed", "4901", "--out", data}) == kExitOk);
  REQUIRE(cli::run({"diagnose", "--data", data, "--out", out, "--quiet", "--permutations", "99", "--dem-summary",
                    "none"}) == kExitOk);
  std::ifstream in(out + "/diagnosis.json");
  const auto j = nlohmann::json::parse(in);
  INFO(j["effect"].dump() << "; " << j["stop_reason"].dump());
  REQUIRE(j["steps"].is_array());
  CHECK(j["steps"].size() >= 1);
  CHECK(j["effect"].get<std::string>().find("group_factor[pipe_line]") != std::string::npos);
  CHECK(j["effect"].get<std::string>().find("yield_wall_stress") != std::string::npos);
  CHECK(j["residual_convention"].get<std::string>().find("(predicted - measured) / measured") != std::string::npos);
  CHECK(j["outliers"]["rule"].get<std::string>().find("1.4826") != std::string::npos);
  std::ifstream model_in(out + "/corrected_model.json");
  const auto m = nlohmann::json::parse(model_in);
  REQUIRE(m["effects"].size() == 2);
  CHECK(m["effects"][1]["kind"] == "group_factor");
  auto levels = m["effects"][1]["levels"].get<std::vector<std::string>>();  // in order of first appearance
  std::sort(levels.begin(), levels.end());
  CHECK(levels == std::vector<std::string>{"L1", "L2"});
  CHECK(cli::run({"predict", "--model", out + "/corrected_model.json", "--mix", "B1", "--flow-m3h", "15",
                  "--diameter-mm", "100", "--json"}) == kExitOk);
  // A file of another format version is refused with its name and what was expected (exit 3).
  std::string text;
  {
    std::ifstream f(out + "/corrected_model.json");
    text.assign(std::istreambuf_iterator<char>(f), {});
  }
  text.replace(text.find("\"pumpsim_corrected_model\": 1"), 28, "\"pumpsim_corrected_model\": 7");
  write_file_atomic(out + "/v7.json", text);
  CHECK(cli::run({"predict", "--model", out + "/v7.json", "--mix", "B1", "--flow-m3h", "15", "--diameter-mm", "100"}) ==
        kExitInput);
  std::filesystem::remove_all(out);
  std::remove(data.c_str());
}

TEST_CASE("Diagnose round 2: a level seen only in the held-out mix is predicted without its factor under "
          "cross-validation", "[diagnose][synthetic]") {
  const auto base = round2_kaplan();
  auto t = synthetic(*base, 5001, {10, 15, 20, 25}, {0.1, 0.125});
  // Level L3 only on mix C3's rows, measured 1.5 x there: no other fold can fit its factor.
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    auto& r = t.rows[i];
    r.labels["pipe_line"] = r.mix_id == "C3" ? "L3" : (i % 2 ? "L1" : "L2");
    if (r.mix_id == "C3") r.measured_Pa_per_m *= 1.5;
  }
  DiagnoseOptions o = quick();
  o.outliers = false;
  o.effect_kinds = {"group_factor"};
  o.max_steps = 1;
  const Diagnosis d = diagnose(base, t.rows, o);
  const CandidateResult* group = nullptr;
  for (const auto& c : d.candidates)
    if (c.candidate.name() == "group_factor[pipe_line]") group = &c;
  REQUIRE(group != nullptr);
  REQUIRE(group->fit.ok);
  // In fit, L3's factor is 1.5 ...
  CHECK(group->fit_mape_percent < 3.0);
  // ... but the fold holding C3 out predicts L3 with factor 1: its error is about 1 - 1 / 1.5 = 33 %.
  const double worst = *std::max_element(group->fold_errors_percent.begin(), group->fold_errors_percent.end());
  CHECK(worst > 20.0);
}

TEST_CASE("Diagnose round 2: an effect outside the library is said plainly, with the columns still structured",
          "[diagnose][synthetic]") {
  const auto base = round2_kaplan();
  const auto truth = std::make_shared<EffectModel>(base, make_effect("herschel_bulkley_layer", "", "", 0.6),
                                                   std::vector<double>{1.2, 0.45});
  const auto t = synthetic(*truth, 5101, {8, 12, 18, 26, 36}, {0.1, 0.125});
  DiagnoseOptions o = quick();
  o.effect_kinds = {"yield_wall_stress", "gravity_bottom_friction"};  // the library without the layer law
  const Diagnosis d = diagnose(base, t.rows, o);
  INFO(d.stop_reason);
  CHECK(d.stop_reason.find("The residual remains structured in ") != std::string::npos);
  CHECK(d.stop_reason.find("no effect in the library explains it") != std::string::npos);
  CHECK(structured_in(d.after_structure).find("flow_m3h") != std::string::npos);
}

TEST_CASE("Diagnose round 2: the DEM section appears only when the data hold the DEM's pipe and mix", "[diagnose][cli]") {
  // The bundled run of B1 at 15 m3/h in the 100 mm pipe (0.5305 m/s), found by its contents: the files are named by
  // their cache keys, which change with every bundle.
  std::string dem;
  for (const auto& entry : std::filesystem::directory_iterator(data_path("dem/pump_results"))) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_discarded() && j.value("mix", "") == "B1" && std::abs(j.value("piston_speed_m_s", 0.0) - 0.5305) < 1e-3)
      dem = entry.path().string();
  }
  REQUIRE(!dem.empty());
  const std::string data = "/tmp/pumpsim_test_round2_dem-" + std::to_string(::getpid()) + ".csv", out = "/tmp/pumpsim_test_round2_dem-" + std::to_string(::getpid());
  const auto report = [&](const std::vector<std::string>& extra) {
    std::filesystem::remove_all(out);
    std::vector<std::string> args = {"diagnose", "--out", out, "--quiet", "--permutations", "19", "--max-steps", "1",
                                     "--no-pairs", "--dem-summary", dem};
    args.insert(args.end(), extra.begin(), extra.end());
    REQUIRE(cli::run(args) == kExitOk);
    std::ifstream in(out + "/diagnosis.md");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  CHECK(report({}).find("## What the DEM sees") != std::string::npos);  // the bundled test: B1 in 100 mm
  REQUIRE(cli::run({"synth", "--diameters-mm", "125", "--mixes", "B1,C1", "--seed", "5201", "--out", data}) == kExitOk);
  const std::string other = report({"--data", data});
  CHECK(other.find("## What the DEM sees") == std::string::npos);
  CHECK(other.find("is not quoted: the data hold no row of its mix B1 in its 100 mm pipe") != std::string::npos);
  std::filesystem::remove_all(out);
  std::remove(data.c_str());
}
