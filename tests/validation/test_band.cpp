// The band of a prediction (validation/band.hpp) against hand calculations, and the domain of a
// fitted model (validation/domain.hpp).
#include <catch2/catch.hpp>

#include <cmath>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "validation/band.hpp"
#include "validation/domain.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {

// A model whose loss per metre is 1000 Pa/m per m3/s of flow, and whose lift is 1 MPa per metre of
// rise: the band's arithmetic can be checked by hand.
class LinearModel : public PressureModel {
 public:
  std::string name() const override { return "linear"; }
  std::string summary() const override { return "test"; }
  PressureBreakdown predict(const Case& c) const override {
    if (!(c.operating.flow_m3_s > 0)) throw UsageError("flow must be positive");
    PressureBreakdown b;
    b.model = name();
    for (const auto& s : c.circuit.sections) {
      SectionResult r;
      r.length_m = s.length_m;
      r.rise_m = s.rise_m;
      r.friction_Pa = 1000.0 * c.operating.flow_m3_s * s.length_m;
      r.lift_Pa = 1e6 * s.rise_m;
      if (s.is_bend()) {  // a fixed table term, as JGJ/T 10's 0.1 MPa per 90 deg bend
        r.bend_Pa = 0.1e6;
        r.fixed_extra = true;
      }
      b.sections.push_back(r);
    }
    b.finalize();
    return b;
  }
};

MeasuredCase row(double flow_m3_s, double ratio) {
  MeasuredCase m;
  m.test_id = "t";
  m.mix_id = "X";
  m.diameter_m = 0.1;
  m.flow_m3_s = flow_m3_s;
  m.rheology = {20, 10, 5, 2};
  m.slump_m = 0.2;
  m.measured_Pa_per_m = 1000.0 * flow_m3_s * ratio;
  m.file = "rows.csv";
  return m;
}

std::vector<MeasuredCase> four_rows() {
  return {row(1, std::exp(0.1)), row(2, std::exp(0.2)), row(3, std::exp(0.3)), row(4, std::exp(0.4))};
}

Case straight(double flow, double length, double rise = 0) {
  Case c;
  c.id = "c";
  c.operating.flow_m3_s = flow;
  c.circuit = Circuit::single_straight(0.125, length, rise);
  return c;
}

}  // namespace

TEST_CASE("Band: the residual model is the log ratio's mean and sd, its quantile a t prediction interval",
          "[band]") {
  const ResidualModel r = residual_model(LinearModel(), four_rows());
  CHECK(r.n == 4);
  CHECK(r.mean_log_ratio == Approx(0.25).epsilon(1e-12));
  // sd with n - 1: sqrt((0.15^2 + 0.05^2 + 0.05^2 + 0.15^2) / 3) = sqrt(0.05 / 3)
  CHECK(r.sd_log_ratio == Approx(std::sqrt(0.05 / 3)).epsilon(1e-12));
  // P95: exp(0.25 + t(3, 0.95) s sqrt(1 + 1/4)), t(3, 0.95) = 2.353363 (tables)
  CHECK(r.ratio_quantile(0.95) == Approx(std::exp(0.25 + 2.353363 * std::sqrt(0.05 / 3) * std::sqrt(1.25))).epsilon(1e-5));
  CHECK(r.ratio_quantile(0.05) == Approx(std::exp(0.25 - 2.353363 * std::sqrt(0.05 / 3) * std::sqrt(1.25))).epsilon(1e-5));
  // A prediction interval is wider than the mean's confidence interval (sqrt(1 + 1/n) vs sqrt(1/n)).
  CHECK(std::log(r.ratio_quantile(0.95)) - 0.25 > 2 * 2.353363 * std::sqrt(0.05 / 3) / 2);
  // MAPE and bias of the same rows: predicted / measured - 1 = exp(-x) - 1
  double mape = 0, bias = 0;
  for (double x : {0.1, 0.2, 0.3, 0.4}) {
    mape += std::abs(std::expm1(-x)) / 4;
    bias += std::expm1(-x) / 4;
  }
  CHECK(r.mape_percent == Approx(100 * mape));
  CHECK(r.bias_percent == Approx(100 * bias));
  std::vector<MeasuredCase> few = {row(1, 1.0), row(2, 1.1)};
  CHECK_THROWS_WITH(residual_model(LinearModel(), few), Contains("at least 3"));
}

TEST_CASE("Band: percentiles interpolate between order statistics", "[band]") {
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);
  const Percentiles p = percentiles(v);
  CHECK(p.p5 == Approx(5));
  CHECK(p.p50 == Approx(50));
  CHECK(p.p95 == Approx(95));
}

TEST_CASE("Band: the model-error band scales the pumping loss but not the lift, seeded", "[band]") {
  const LinearModel model;
  BandSources sources;
  sources.residual = residual_model(model, four_rows());
  Case c = straight(2.0, 100.0, 3.0);  // friction 2e5 Pa, lift 3e6 Pa
  PipeSection bend = c.circuit.sections[0];
  bend.kind = SectionKind::Bend;
  bend.length_m = 0.0;
  bend.rise_m = 0.0;
  c.circuit.sections.push_back(bend);  // + a fixed 0.1 MPa
  const Band band = prediction_band(model, c, sources, 20000, 7);
  const double friction = 2e5, lift = 3e6 + 0.1e6;  // the unscaled part: lift and the fixed bend term
  CHECK(band.total_Pa.p95 == Approx(lift + friction * sources.residual->ratio_quantile(0.95)).epsilon(0.01));
  CHECK(band.total_Pa.p5 == Approx(lift + friction * sources.residual->ratio_quantile(0.05)).epsilon(0.01));
  CHECK(band.total_Pa.p50 == Approx(lift + friction * std::exp(0.25)).epsilon(0.01));
  CHECK(band.by_source.size() == 1);
  const Band again = prediction_band(model, c, sources, 20000, 7);
  CHECK(again.total_Pa.p95 == band.total_Pa.p95);  // the same seed, the same band
}

TEST_CASE("Band: input draws alone and together with the model error", "[band]") {
  const LinearModel model;
  BandSources sources;
  // Flow normal(2, 0.2): the friction 1000 Q L is normal too, P95 = mean + 1.645 sd.
  sources.draw_case = [](std::mt19937_64& rng) { return straight(draw_truncated_normal(rng, 2.0, 0.2, 0.01, 10), 100); };
  Band band = prediction_band(model, straight(2.0, 100), sources, 20000, 3);
  CHECK(band.by_source.at(kSourceInputs).p95 == Approx(1e5 * (2.0 + 1.645 * 0.2)).epsilon(0.01));
  CHECK(band.by_source.at(kSourceInputs).p5 == Approx(1e5 * (2.0 - 1.645 * 0.2)).epsilon(0.01));
  sources.residual = residual_model(model, four_rows());
  band = prediction_band(model, straight(2.0, 100), sources, 20000, 3);
  CHECK(band.by_source.size() == 2);
  // Together wider than either alone.
  const double together = band.total_Pa.p95 - band.total_Pa.p5;
  CHECK(together > band.by_source.at(kSourceInputs).p95 - band.by_source.at(kSourceInputs).p5);
  CHECK(together > band.by_source.at(kSourceModelError).p95 - band.by_source.at(kSourceModelError).p5);
  CHECK_THROWS_WITH(prediction_band(model, straight(2.0, 100), BandSources{}, 1000, 1), Contains("at least one source"));
}

TEST_CASE("Domain: the fitted range of every input, and the inputs of a case outside it", "[domain]") {
  std::vector<MeasuredCase> rows = four_rows();
  rows[0].rheology.tau0_Pa = 19;
  rows[1].rheology.tau0_Pa = 38;
  const Domain d = fitted_domain(rows);
  CHECK(d.at("tau0_Pa").min == 19);
  CHECK(d.at("tau0_Pa").max == 38);
  CHECK(d.at("diameter_mm").min == Approx(100));
  CHECK(d.at("flow_m3h").max == Approx(4 * 3600));
  CHECK(d.at("slump_mm").min == Approx(200));
  Case c = straight(1.0, 10);  // 1 m3/s in 100 mm: the lowest flow and velocity of the rows
  c.circuit.sections[0].diameter_m = 0.1;
  c.concrete.rheology = {600, 10, 5, 2};
  c.concrete.slump_m = 0.2;
  auto v = domain_violations(d, c);
  REQUIRE(v.size() == 1);
  CHECK(v[0].input == "tau0_Pa");
  CHECK_THAT(v[0].message, Contains("600") && Contains("19 to 38 Pa"));
  c.concrete.rheology.tau0_Pa = 38;  // an end of the range is inside
  CHECK(domain_violations(d, c).empty());
  c.circuit.sections[0].diameter_m = 0.125;  // 125 mm pipe: diameter, and the velocity falls below the range
  v = domain_violations(d, c);
  REQUIRE(v.size() == 2);
  CHECK(v[0].input == "diameter_mm");
  CHECK(v[1].input == "velocity_m_s");
  c.concrete.rheology = {std::nan(""), std::nan(""), std::nan(""), std::nan("")};  // slump-only: skipped
  CHECK(domain_violations(d, c).size() == 2);
}
