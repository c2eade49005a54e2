// The residual loop on synthetic data whose missing effect is known: for each kind of injected
// effect, diagnose names it (or its column), recovers its parameters within their confidence
// interval and brings the cross-validated error down to about the noise; with no effect injected
// it claims none, over many seeds. Then the command on the bundled pumping test.
#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"
#include "tests/validation/test_diagnose_model.hpp"
#include "validation/diagnose/diagnose.hpp"
#include "validation/effects/library.hpp"
#include "validation/synth.hpp"

using namespace pumpsim;

namespace {

constexpr double kNoise = 0.02;
// Mean |N(0, sigma)| = sigma sqrt(2 / pi): the MAPE of a perfect model on this noise.
const double kNoiseMape_percent = 100.0 * kNoise * std::sqrt(2.0 / units::pi);

std::shared_ptr<const PressureModel> kaplan() {
  cli::register_all_models();
  return ModelRegistry::global().make("kaplan");
}

std::vector<MeasuredCase> synthetic_rows(const PressureModel& truth, std::uint64_t seed, std::vector<double> flows_m3h,
                                         std::vector<double> diameters_m) {
  SynthDesign design = testing::paper_mix_design(flows_m3h, std::move(diameters_m));
  SynthOptions o;
  o.noise_relative = kNoise;
  o.seed = seed;
  o.description = "test";
  const std::string path = fmt::format("/tmp/pumpsim_test_diagnose_{}-{}.csv", seed, ::getpid());
  write_file_atomic(path, synth_measurements_csv(truth, design, o));
  auto rows = load_measurements(path);
  std::remove(path.c_str());
  return rows;
}

DiagnoseOptions quick_options() {
  DiagnoseOptions o;
  o.permutations = 99;
  return o;
}

const CandidateResult* find_candidate(const Diagnosis& d, const std::string& name) {
  for (const auto& c : d.candidates)
    if (c.candidate.name() == name) return &c;
  return nullptr;
}

// The chosen candidate is `name`, or one the data cannot tell from it (same predictions).
bool names(const Diagnosis& d, const std::string& name) {
  if (d.chosen < 0) return false;
  if (d.candidates[d.chosen].candidate.name() == name) return true;
  const CandidateResult* c = find_candidate(d, name);
  return c && c->same_predictions_as_best && d.candidates[d.chosen].ties_with_best;
}

struct Injection {
  std::string kind, covariate, target;
  std::vector<double> values;
  std::string fitted_name;  // the candidate that should be found
};

void check_found(const Injection& inj) {
  const auto base = kaplan();
  const auto truth = std::make_shared<EffectModel>(base, make_effect(inj.kind, inj.covariate, inj.target, 0.0), inj.values);
  const auto rows = synthetic_rows(*truth, 1, {10, 15, 20, 25}, {0.1, 0.125});
  const Diagnosis d = diagnose(base, rows, quick_options());
  INFO("injected " << inj.fitted_name << "; chosen "
                   << (d.chosen >= 0 ? d.candidates[d.chosen].candidate.name() : std::string("none")));
  CHECK(names(d, inj.fitted_name));
  // The injected effect's own fit recovers its parameters within the 95 % interval.
  const CandidateResult* own = find_candidate(d, inj.fitted_name);
  REQUIRE(own != nullptr);
  REQUIRE(own->fit.ok);
  const auto& e = own->fit.estimates;
  for (std::size_t j = 0; j < inj.values.size(); ++j) {
    double truth_value = inj.values[j];
    // covariate_linear is fitted about x_ref = mean(x): a = a_true + b_true x_ref.
    if (inj.kind == "covariate_linear" && j == 0) truth_value += inj.values[1] * own->candidate.effects[0]->covariate_reference();
    // covariate_via's factor s is likewise taken at x_ref: s = s_true exp(b_true x_ref).
    if (inj.kind == "covariate_via" && j == 0)
      truth_value *= std::exp(inj.values[1] * own->candidate.effects[0]->covariate_reference());
    INFO(e[j].name << " = " << e[j].value << " [" << e[j].ci_low << ", " << e[j].ci_high << "], true " << truth_value);
    CHECK(e[j].ci_low <= truth_value);
    CHECK(truth_value <= e[j].ci_high);
  }
  // The cross-validated error comes down to about the noise (perfect model: 1.6 %).
  CHECK(d.before_cv_mape_percent > 3.0 * kNoiseMape_percent);
  CHECK(d.after_cv_mape_percent < 1.5 * kNoiseMape_percent);
}

}  // namespace

TEST_CASE("Diagnose: finds an injected rate-independent wall stress (yield_wall_stress)", "[diagnose]") {
  check_found({"yield_wall_stress", "", "", {5.0}, "yield_wall_stress"});
}

TEST_CASE("Diagnose: finds an injected thinner lubricating layer (layer_thickness)", "[diagnose]") {
  check_found({"layer_thickness", "", "", {0.0012}, "layer_thickness"});
}

TEST_CASE("Diagnose: finds an injected filling coefficient (or its kaplan twin, the pump pulsation)", "[diagnose]") {
  check_found({"filling_coefficient", "", "", {0.7}, "filling_coefficient"});
}

TEST_CASE("Diagnose: finds injected gravity friction on the pipe bottom", "[diagnose]") {
  check_found({"gravity_bottom_friction", "", "", {0.3}, "gravity_bottom_friction"});
}

TEST_CASE("Diagnose: finds an injected piston-pump pulsation (or its kaplan twin, the filling coefficient)", "[diagnose]") {
  check_found({"pump_pulsation", "", "", {0.5}, "pump_pulsation"});
}

TEST_CASE("Diagnose: finds an injected forced plug regime", "[diagnose]") {
  check_found({"forced_plug", "", "", {0.002}, "forced_plug"});
}

TEST_CASE("Diagnose: names the column of an injected term the library has no physics for", "[diagnose]") {
  check_found({"covariate_linear", "fines_pct", "", {0.0, 500.0}, "covariate_linear[fines_pct]"});
}

TEST_CASE("Diagnose: a column acting through a model input is found acting through it, not directly", "[diagnose]") {
  // mu_LL grows with fines_pct; in kaplan mu_LL enters only as mu_LL / e, so the same column acting
  // through the layer thickness is its twin (same predictions); the direct term is worse.
  check_found({"covariate_via", "fines_pct", "mu_ll", {1.0, 0.12}, "covariate_via[fines_pct:mu_ll]"});
}

TEST_CASE("Diagnose: with no effect injected it claims none, over 20 seeds", "[diagnose]") {
  const auto base = kaplan();
  DiagnoseOptions o = quick_options();
  o.permutations = 49;
  int claims = 0, noise_verdicts = 0;
  const int seeds = 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto rows = synthetic_rows(*base, static_cast<std::uint64_t>(100 + seed), {10, 20}, {0.1, 0.125});
    o.seed = static_cast<std::uint64_t>(seed);
    const Diagnosis d = diagnose(base, rows, o);
    claims += d.chosen >= 0;
    noise_verdicts += d.before_structure.is_noise;
  }
  // Each diagnosis tests its best candidate at 5 % (Bonferroni over ~25 candidates, so far less per
  // candidate): 2 false claims in 20 would already be a rate near 10 %.
  std::printf("no-effect diagnoses: %d false claims of an effect in %d seeds; %d noise verdicts\n", claims, seeds,
              noise_verdicts);
  CHECK(claims <= 2);
  CHECK(noise_verdicts >= 16);  // the structure test's family-wise 5 % (and the constant part's 5 %)
}

TEST_CASE("Diagnose: the command writes its report on the bundled data, with the keys of the issue", "[diagnose]") {
  const std::string out = "/tmp/pumpsim_test_diagnose_out-" + std::to_string(::getpid());
  std::filesystem::remove_all(out);
  REQUIRE(cli::run({"diagnose", "--out", out, "--quiet", "--permutations", "99"}) == kExitOk);
  for (const char* f : {"diagnosis.md", "diagnosis.json", "rows.csv", "corrected_model.json"})
    CHECK(std::filesystem::exists(out + "/" + f));
  std::ifstream in(out + "/diagnosis.json");
  const auto j = nlohmann::json::parse(in);
  CHECK(j["model"] == "kaplan");
  for (const char* side : {"before", "after"}) {
    CHECK(j[side]["mape_percent"].is_number());
    CHECK(j[side]["cv_mape_percent"].is_number());
  }
  CHECK(j.contains("effect"));
  CHECK(j.contains("covariate"));
  CHECK(j["parameters"].is_object());
  CHECK(j["candidates"].is_array());
  CHECK(j["after"]["cv_mape_percent"].get<double>() < j["before"]["cv_mape_percent"].get<double>());
  // The saved model works by file name in predict.
  CHECK(cli::run({"predict", "--model", out + "/corrected_model.json", "--mix", "B1", "--flow-m3h", "15",
                  "--diameter-mm", "100", "--json"}) == kExitOk);
  std::filesystem::remove_all(out);
}

TEST_CASE("Diagnose: a bad table is refused with its file and line, and nothing is written", "[diagnose]") {
  const std::string data = "/tmp/pumpsim_test_diagnose_bad-" + std::to_string(::getpid()) + ".csv", out = "/tmp/pumpsim_test_diagnose_bad_out-" + std::to_string(::getpid());
  std::filesystem::remove_all(out);
  write_file_atomic(data, "test_id,mix_id,section,diameter_mm,flow_m3h,tau0_Pa,mu_Pas,tau0_ll_Pa,mu_ll_Pas,measured_MPa_per_m\n"
                          "T1,B1,horizontal,100,15,28,20.1,12.2,-2.2,0.04\n");
  CHECK(cli::run({"diagnose", "--data", data, "--out", out, "--quiet"}) == kExitInput);
  CHECK_FALSE(std::filesystem::exists(out));
  CHECK(cli::run({"diagnose", "--out", out, "--cv-groups", "colour"}) == kExitUsage);
  CHECK_FALSE(std::filesystem::exists(out));
  std::remove(data.c_str());
}
