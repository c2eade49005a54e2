#include "models/dem/mix/particle_classes.hpp"

#include <cmath>
#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "src/core/geometry.hpp"

namespace pumpsim::dem {

const char* to_string(ParticleKind k) { return k == ParticleKind::CAP ? "CAP" : "MP"; }

std::vector<ParticleClass> particle_classes(const ExcessPasteResult& ept, double mp_diameter_m) {
  if (!(mp_diameter_m > 0)) throw UsageError("the mortar-particle diameter must be positive");
  std::vector<ParticleClass> out;
  // Eq. (11)-(12) with V_t = 1: the CAP classes hold V_c, the MP class V_m.
  for (size_t i = 0; i < ept.cap_diameters_m.size(); ++i) {
    ParticleClass c;
    c.kind = ParticleKind::CAP;
    c.diameter_m = ept.cap_diameters_m[i];
    c.core_diameter_m = ept.aggregate_diameters_m[i];
    c.density_kg_m3 = ept.cap_class_densities_kg_m3[i];
    c.solid_volume_fraction = ept.counts_per_m3[i] * sphere_volume_of_diameter(c.diameter_m);
    out.push_back(c);
  }
  ParticleClass mp;
  mp.kind = ParticleKind::MP;
  mp.diameter_m = mp.core_diameter_m = mp_diameter_m;
  mp.density_kg_m3 = ept.mp_density_kg_m3;
  mp.solid_volume_fraction = ept.V_m;
  out.push_back(mp);
  return out;
}

std::vector<long> particle_counts(const std::vector<ParticleClass>& classes, double solid_volume_m3) {
  std::vector<long> n;
  for (const auto& c : classes)
    n.push_back(std::lround(solid_volume_m3 * c.solid_volume_fraction / sphere_volume_of_diameter(c.diameter_m)));
  return n;
}

double number_mean_diameter_m(const std::vector<ParticleClass>& classes,
                              const std::vector<long>& counts) {
  double sum = 0, n = 0;
  for (size_t i = 0; i < classes.size(); ++i) {
    sum += classes[i].diameter_m * static_cast<double>(counts[i]);
    n += static_cast<double>(counts[i]);
  }
  return n > 0 ? sum / n : 0.0;
}

}  // namespace pumpsim::dem
