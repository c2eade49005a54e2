// MaterialSet: materials per phase and per wall, and the coefficients per pair, checked by index.
#include <fmt/format.h>
#include <stdexcept>

#include "models/dem/engine/simulation.hpp"

namespace pumpsim::dem {

static std::size_t checked_index(int a, int b, std::size_t nb, std::size_t na, const char* what) {
  if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= na || static_cast<std::size_t>(b) >= nb)
    throw std::invalid_argument(fmt::format("{} ({}, {}) is not defined: {} x {} known", what, a, b, na, nb));
  return static_cast<std::size_t>(a) * nb + static_cast<std::size_t>(b);
}

void MaterialSet::set_pair(int a, int b, const InteractionCoefficients& c) {
  pair_table.resize(phases.size() * phases.size());
  pair_table[checked_index(a, b, phases.size(), phases.size(), "phase pair")] = c;
  pair_table[checked_index(b, a, phases.size(), phases.size(), "phase pair")] = c;
}
void MaterialSet::set_wall_pair(int phase, int wall_material, const InteractionCoefficients& c) {
  wall_pair_table.resize(phases.size() * walls.size());
  wall_pair_table[checked_index(phase, wall_material, walls.size(), phases.size(), "phase-wall pair")] = c;
}
void MaterialSet::set_wall_layer(int phase, int wall_material, const LubricatingLayerLaw& law) {
  wall_layer_table.resize(phases.size() * walls.size());
  wall_layer_table[checked_index(phase, wall_material, walls.size(), phases.size(), "phase-wall layer")] = law;
}
const InteractionCoefficients& MaterialSet::pair(int a, int b) const {
  const auto k = checked_index(a, b, phases.size(), phases.size(), "phase pair");
  if (k >= pair_table.size()) throw std::invalid_argument("phase pair coefficients were never set");
  return pair_table[k];
}
const InteractionCoefficients& MaterialSet::wall_pair(int phase, int wall_material) const {
  const auto k = checked_index(phase, wall_material, walls.size(), phases.size(), "phase-wall pair");
  if (k >= wall_pair_table.size()) throw std::invalid_argument("phase-wall coefficients were never set");
  return wall_pair_table[k];
}

}  // namespace pumpsim::dem
