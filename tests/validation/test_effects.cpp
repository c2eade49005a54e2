// The effects library against closed forms, on the tests' own plug-layer model (and on kaplan for
// the forced plug regime), and the saved corrected model's round trip through the registry.
#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <memory>

#include "src/core/errors.hpp"
#include "src/io/output.hpp"
#include "tests/validation/test_diagnose_model.hpp"
#include "validation/diagnose/corrected_model.hpp"
#include "validation/effects/library.hpp"

#include "src/cli/cli.hpp"

using namespace pumpsim;
using pumpsim::testing::b1_case;
using pumpsim::testing::plug_layer_loss_Pa_per_m;

namespace {

const std::shared_ptr<const PressureModel> plug_model = std::make_shared<testing::PlugLayerModel>();

double loss(const std::string& kind, std::vector<double> values, const Case& c = b1_case(),
            const std::string& covariate = "", const std::string& target = "", double reference = 0.0) {
  const EffectModel m(plug_model, make_effect(kind, covariate, target, reference), std::move(values));
  return first_section_loss_Pa_per_m(m, c);
}

constexpr double R = 0.05;           // pipe radius of b1_case, m
const Rheology b1 = b1_case().concrete.rheology;
const double Q = units::m3h_to_m3s(15);

}  // namespace

TEST_CASE("Effects: the base plug-layer model matches its hand calculation for B1", "[effects]") {
  // U = (15 / 3600) / (pi 0.05^2) = 0.530516 m/s; eta = 2.2 / 0.003 = 733.33 Pa.s/m;
  // dP/dL = 40 (12.2 + 733.33 * 0.530516) = 16049.9 Pa/m.
  CHECK(first_section_loss_Pa_per_m(*plug_model, b1_case()) == Approx(16049.9).epsilon(1e-5));
}

TEST_CASE("Effects: layer_thickness replaces e in eta = mu_LL / e", "[effects]") {
  CHECK(loss("layer_thickness", {0.0015}) == Approx(plug_layer_loss_Pa_per_m(b1, Q, R, 0.0015, 1.0)).epsilon(1e-12));
  // Halving e doubles the viscous part: 40 (12.2 + 2 * 389.046) = 31611.7 Pa/m.
  CHECK(loss("layer_thickness", {0.0015}) == Approx(31611.7).epsilon(1e-5));
}

TEST_CASE("Effects: filling_coefficient raises the velocity to Q / (pi R^2 k)", "[effects]") {
  CHECK(loss("filling_coefficient", {0.5}) == Approx(plug_layer_loss_Pa_per_m(b1, Q, R, 0.003, 0.5)).epsilon(1e-12));
}

TEST_CASE("Effects: yield_wall_stress adds (2 / R) c tau0 per metre", "[effects]") {
  const double base = first_section_loss_Pa_per_m(*plug_model, b1_case());
  CHECK(loss("yield_wall_stress", {10.0}) - base == Approx(2.0 / R * 10.0 * 28.0).epsilon(1e-12));  // 11200 Pa/m
}

TEST_CASE("Effects: gravity_bottom_friction adds mu_f rho g on horizontal pipe and nothing on vertical", "[effects]") {
  Case c = b1_case();
  c.concrete.density_kg_m3 = 2300.0;
  const double base = first_section_loss_Pa_per_m(*plug_model, c);
  CHECK(loss("gravity_bottom_friction", {0.3}, c) - base == Approx(0.3 * 2300.0 * 9.81).epsilon(1e-12));
  Case vertical = c;
  vertical.circuit = Circuit::single_straight(0.1, 1.0, 1.0);
  CHECK(loss("gravity_bottom_friction", {0.3}, vertical) == Approx(first_section_loss_Pa_per_m(*plug_model, vertical)).epsilon(1e-12));
  // Without a density the assumed 2400 kg/m3 is used.
  CHECK(loss("gravity_bottom_friction", {0.3}) - first_section_loss_Pa_per_m(*plug_model, b1_case()) ==
        Approx(0.3 * 2400.0 * 9.81).epsilon(1e-12));
}

TEST_CASE("Effects: pump_pulsation pushes the flow of the stroke, Q (1 + t2/t1)", "[effects]") {
  CHECK(loss("pump_pulsation", {0.3}) == Approx(plug_layer_loss_Pa_per_m(b1, 1.3 * Q, R, 0.003, 1.0)).epsilon(1e-12));
}

TEST_CASE("Effects: forced_plug puts kaplan in the plug regime with layer thickness e", "[effects]") {
  cli::register_all_models();
  const std::shared_ptr<const PressureModel> kaplan = ModelRegistry::global().make("kaplan");
  // B1 at 15 m3/h is sheared in kaplan (tau0_LL + eta U = 401 Pa > tau0 = 28 Pa); forced plug with
  // e = 3 mm gives the plug branch, 16049.9 Pa/m, above the sheared 11.5 kPa/m.
  REQUIRE(kaplan->predict(b1_case()).sections.front().regime == "sheared");
  const EffectModel forced(kaplan, make_effect("forced_plug"), {0.003});
  const PressureBreakdown b = forced.predict(b1_case());
  CHECK(b.sections.front().regime == "plug");
  CHECK(b.sections.front().pressure_loss_Pa_per_m == Approx(16049.9).epsilon(1e-5));
}

TEST_CASE("Effects: covariate_linear adds a + b (x - x_ref) from the case's column", "[effects]") {
  Case c = b1_case();
  c.covariates["fines_pct"] = 7.0;
  const double base = first_section_loss_Pa_per_m(*plug_model, c);
  CHECK(loss("covariate_linear", {100.0, 300.0}, c, "fines_pct", "", 5.0) - base == Approx(100.0 + 300.0 * 2.0).epsilon(1e-12));
  // A model input works as a column too, in its CSV unit (flow_m3h = 15).
  CHECK(loss("covariate_linear", {0.0, 10.0}, c, "flow_m3h") - base == Approx(150.0).epsilon(1e-12));
  // A case without the column is refused, naming it.
  CHECK_THROWS_WITH(loss("covariate_linear", {0.0, 1.0}, b1_case(), "fines_pct"), Catch::Contains("fines_pct"));
}

TEST_CASE("Effects: covariate_via scales a model input by s exp(b (x - x_ref))", "[effects]") {
  Case c = b1_case();
  c.covariates["fines_pct"] = 3.0;
  Rheology r = b1;
  r.mu_ll_Pas *= 2.0 * std::exp(0.1 * (3.0 - 1.0));
  CHECK(loss("covariate_via", {2.0, 0.1}, c, "fines_pct", "mu_ll", 1.0) ==
        Approx(plug_layer_loss_Pa_per_m(r, Q, R, 0.003, 1.0)).epsilon(1e-12));
  // Through the layer thickness: e = e0 exp(b (x - x_ref)).
  CHECK(loss("covariate_via", {0.002, -0.2}, c, "fines_pct", "layer_thickness", 1.0) ==
        Approx(plug_layer_loss_Pa_per_m(b1, Q, R, 0.002 * std::exp(-0.4), 1.0)).epsilon(1e-12));
}

TEST_CASE("Effects: effects compose, base plus effect being a model", "[effects]") {
  const auto wall = std::make_shared<EffectModel>(plug_model, make_effect("yield_wall_stress"), std::vector<double>{10.0});
  const EffectModel both(wall, make_effect("filling_coefficient"), {0.5});
  CHECK(both.name() == "test_plug_layer+yield_wall_stress+filling_coefficient");
  CHECK(first_section_loss_Pa_per_m(both, b1_case()) ==
        Approx(plug_layer_loss_Pa_per_m(b1, Q, R, 0.003, 0.5) + 2.0 / R * 10.0 * 28.0).epsilon(1e-12));
}

TEST_CASE("Effects: the factory refuses unknown kinds and wrong columns or targets", "[effects]") {
  CHECK_THROWS_AS(make_effect("no_such_effect"), UsageError);
  CHECK_THROWS_AS(make_effect("covariate_linear"), UsageError);                        // needs a column
  CHECK_THROWS_AS(make_effect("yield_wall_stress", "fines_pct"), UsageError);          // takes none
  CHECK_THROWS_AS(make_effect("covariate_via", "fines_pct", "colour"), UsageError);    // unknown target
  CHECK_THROWS_AS(EffectModel(plug_model, make_effect("yield_wall_stress"), {1.0, 2.0}), std::invalid_argument);
}

TEST_CASE("Effects: a saved corrected model loads by file name and predicts the same", "[effects]") {
  ModelRegistry registry;
  registry.add("test_plug_layer", "tests", [](const ModelOptions&, const DataTables&) { return std::make_unique<testing::PlugLayerModel>(); });
  register_corrected_model_resolver(registry);
  const auto effect = make_effect("covariate_linear", "fines_pct", "", 5.0);
  const std::string path = "/tmp/pumpsim_test_corrected_model-" + std::to_string(::getpid()) + ".json";
  write_file_atomic(path, corrected_model_json("test_plug_layer", {{effect, {100.0, 300.0}}}));
  const auto loaded = registry.make(path);
  Case c = b1_case();
  c.covariates["fines_pct"] = 7.0;
  const EffectModel direct(plug_model, effect, {100.0, 300.0});
  CHECK(first_section_loss_Pa_per_m(*loaded, c) == Approx(first_section_loss_Pa_per_m(direct, c)).epsilon(1e-12));
  CHECK(loaded->name() == "test_plug_layer+covariate_linear[fines_pct]");
  // A missing file and a broken file are refused with what is wrong.
  CHECK_THROWS_AS(registry.make("/tmp/pumpsim_no_such_model.json"), UsageError);
  write_file_atomic(path, "{\"pumpsim_corrected_model\": 1, \"base_model\": \"test_plug_layer\", \"effects\": "
                          "[{\"kind\": \"yield_wall_stress\", \"parameters\": {}}]}");
  CHECK_THROWS_WITH(registry.make(path), Catch::Contains("parameter 'c'"));
  std::remove(path.c_str());
}
