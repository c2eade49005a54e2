// A small model of the tests' own, so that the effects and the diagnosis loop are checked against
// closed forms that do not depend on the project's analytical models: the plug branch of Kaplan's
// lubricating-layer law, dP/dL = (2 / R) (tau0_LL + mu_LL U / e), U = Q / (pi R^2 k), on every
// section (no bend or lift terms), e = 3 mm and k = 1 unless the case sets them.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "src/core/pressure_model.hpp"
#include "src/core/units.hpp"
#include "src/io/tables.hpp"
#include "validation/synth.hpp"

namespace pumpsim::testing {

inline double plug_layer_loss_Pa_per_m(const Rheology& r, double flow_m3_s, double radius_m, double e_m, double k) {
  const double velocity = flow_m3_s / (units::pi * radius_m * radius_m * k);
  return 2.0 / radius_m * (r.tau0_ll_Pa + r.mu_ll_Pas / e_m * velocity);
}

class PlugLayerModel : public PressureModel {
 public:
  std::string name() const override { return "test_plug_layer"; }
  std::string summary() const override { return "tests only: the plug branch of the lubricating-layer law"; }
  PressureBreakdown predict(const Case& c) const override {
    PressureBreakdown b;
    b.model = name();
    const double e = c.concrete.layer_thickness_m.value_or(0.003);
    const double k = c.concrete.filling_coefficient.value_or(1.0);
    for (const auto& s : c.circuit.sections) {
      SectionResult r;
      r.kind = s.kind;
      r.label = s.label;
      r.length_m = s.length_m;
      r.rise_m = s.rise_m;
      r.friction_Pa =
          s.length_m * plug_layer_loss_Pa_per_m(c.concrete.rheology, c.operating.flow_m3_s, s.radius_m(), e, k);
      b.sections.push_back(r);
    }
    b.finalize();
    return b;
  }
};

// The diagnosis tests' synthetic design: the nine mixes of data/mixes.csv (densities from
// data/materials.csv) at these flows and diameters, with a random column fines_pct in [0, 10].
inline SynthDesign paper_mix_design(const std::vector<double>& flows_m3h, std::vector<double> diameters_m) {
  SynthDesign design;
  design.mixes = load_mixes(data_path("mixes.csv"));
  design.materials_file = data_path("materials.csv");
  design.materials = load_materials(design.materials_file);
  for (double q : flows_m3h) design.flows_m3_s.push_back(units::m3h_to_m3s(q));
  design.diameters_m = std::move(diameters_m);
  design.random_covariates = {{"fines_pct", 0.0, 10.0}};
  return design;
}

// Mix B1 of Table 6 in a one-metre straight 100 mm pipe at 15 m3/h.
inline Case b1_case() {
  Case c;
  c.id = "B1-15";
  c.concrete.mix_id = "B1";
  c.concrete.rheology = {28.0, 20.1, 12.2, 2.2};
  c.concrete.slump_m = 0.219;
  c.operating.flow_m3_s = units::m3h_to_m3s(15);
  c.circuit = Circuit::single_straight(0.1, 1.0);
  return c;
}

}  // namespace pumpsim::testing
