#include "src/core/case.hpp"

#include "src/core/units.hpp"

namespace pumpsim {

const char* to_string(MeasuredSection section) {
  switch (section) {
    case MeasuredSection::Horizontal: return "horizontal";
    case MeasuredSection::Vertical: return "vertical";
    case MeasuredSection::Bend: return "bend";
  }
  return "?";
}

double MeasuredCase::mean_velocity_m_s() const {
  const double r = 0.5 * diameter_m;
  return flow_m3_s / (units::pi * r * r);
}

Case MeasuredCase::to_case() const {
  Case c;
  c.id = test_id;
  c.concrete.mix_id = mix_id;
  c.concrete.rheology = rheology;
  c.concrete.slump_m = slump_m;
  c.concrete.density_kg_m3 = density_kg_m3;
  c.concrete.layer_thickness_m = layer_thickness_m;
  c.operating.flow_m3_s = flow_m3_s;
  c.covariates = covariates;
  c.labels = labels;
  PipeSection s;
  s.diameter_m = diameter_m;
  s.length_m = 1.0;
  s.label = to_string(section);
  if (section == MeasuredSection::Vertical) s.rise_m = 1.0;
  if (section == MeasuredSection::Bend) {
    s.kind = SectionKind::Bend;
    s.bend_radius_m = bend_radius_m.value_or(0.0);
    s.bend_angle_rad = s.bend_radius_m > 0 ? 1.0 / s.bend_radius_m : 0.0;  // one metre of arc
  }
  c.circuit = Circuit{test_id, {s}};
  return c;
}

}  // namespace pumpsim
