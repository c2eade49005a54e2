// JGJ/T 10 appendix B against hand calculations.
#include <catch2/catch.hpp>

#include "models/analytical/jgj_appendix_b.hpp"
#include "models/analytical/jgj_model.hpp"
#include "src/core/errors.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {
Case b1_case(std::optional<double> slump_m) {
  Case c;
  c.id = "B1-15";
  c.concrete.mix_id = "B1";
  c.concrete.slump_m = slump_m;
  c.operating.flow_m3_s = 15.0 / 3600;
  c.circuit = Circuit::single_straight(0.1, 1.0);
  return c;
}
}  // namespace

TEST_CASE("JGJ appendix B: K1, K2 and the loss per metre for B1 (slump 219 mm)", "[analytical]") {
  // K1 = (3.00 - 2.19) x 100 = 81 Pa; K2 = (4.00 - 2.19) x 100 = 181 Pa.s/m
  CHECK(jgj::k1_Pa(0.219) == Approx(81.0).epsilon(1e-9));
  CHECK(jgj::k2_Pas_m(0.219) == Approx(181.0).epsilon(1e-9));
  // V = 0.530516 m/s: (2 / 0.05) (81 + 181 x 1.3 x 0.530516) x 0.9 = 40 x 205.8304 x 0.9 = 7409.9 Pa/m
  CHECK(jgj::loss_Pa_per_m(0.219, 0.530516, 0.05) == Approx(7409.9).epsilon(1e-5));
  // t2/t1 = 0 and alpha2 = 1: 40 (81 + 181 x 0.530516) = 40 x 177.0234 = 7080.9 Pa/m
  CHECK(jgj::loss_Pa_per_m(0.219, 0.530516, 0.05, 0.0, 1.0) == Approx(7080.94).epsilon(1e-5));
  // L_max = 7 MPa / 7409.9 Pa/m = 944.7 m
  CHECK(jgj::max_horizontal_length_m(7e6, 7409.9) == Approx(944.68).epsilon(1e-4));
}

TEST_CASE("JGJ model: predicts from the slump, options change t2/t1 and alpha2", "[analytical]") {
  const auto model = JgjModel::make({});
  const auto b = model->predict(b1_case(0.219));
  CHECK(b.sections.at(0).pressure_loss_Pa_per_m == Approx(7409.9).epsilon(1e-5));
  CHECK(b.sections.at(0).regime.empty());
  const auto plain = JgjModel::make({{"valve_switch_ratio", 0.0}, {"alpha2", 1.0}});
  CHECK(plain->predict(b1_case(0.219)).sections.at(0).pressure_loss_Pa_per_m ==
        Approx(7080.94).epsilon(1e-5));
}

TEST_CASE("JGJ model: a case without a slump fails with a clear message", "[analytical]") {
  const auto model = JgjModel::make({});
  CHECK_THROWS_AS(model->predict(b1_case(std::nullopt)), UsageError);
  CHECK_THROWS_WITH(model->predict(b1_case(std::nullopt)), Contains("needs the slump of mix 'B1'"));
  CHECK_THROWS_WITH(model->predict(b1_case(0.31)), Contains("outside the formula's range"));
  CHECK_THROWS_WITH(JgjModel::make({{"layer_thickness_m", 0.003}}), Contains("no option"));
}
