#include "models/dem/mix/excess_paste.hpp"

#include "src/core/bisect.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "src/core/mix_density.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

namespace {

double density_of(const std::map<std::string, Material>& materials, const std::string& name,
                  const std::string& file) {
  const auto it = materials.find(name);
  if (it == materials.end() || !(it->second.density_kg_m3 > 0))
    throw InputError(file, 0, 0,
                     fmt::format("material '{}' with a positive density_kg_m3 is needed for the "
                                 "Excess Paste Theory volumes",
                                 name));
  return it->second.density_kg_m3;
}

std::vector<double> radii_of(const Grading& grading) {
  std::vector<double> r;
  for (const auto& c : grading) r.push_back(0.5 * c.diameter_m);
  return r;
}

}  // namespace

MixVolumes mix_volumes(const Mix& mix, const std::map<std::string, Material>& materials,
                       const std::string& materials_file) {
  // The absolute volumes and the density come from the one place pumpsim computes them.
  const AbsoluteVolumes a = absolute_volumes(mix, materials, materials_file);
  MixVolumes v;
  v.mix_id = mix.id;
  v.absolute_total_m3 = a.total();
  // Labelled assumption: V_t = sum of absolute volumes (no air), so these are fractions.
  v.coarse_aggregate = a.coarse_aggregate / v.absolute_total_m3;
  v.fine_aggregate = a.fine_aggregate / v.absolute_total_m3;
  v.cement_paste = a.cement_paste() / v.absolute_total_m3;
  v.binder_and_water_only = a.binder_and_water() / v.absolute_total_m3;
  v.concrete_density_kg_m3 = concrete_density_kg_m3(mix, materials, materials_file);
  v.coarse_aggregate_density_kg_m3 = density_of(materials, "coarse_glass", materials_file);
  v.fine_aggregate_density_kg_m3 = density_of(materials, "fine_glass", materials_file);
  const auto& m = mix.kg_per_m3;
  v.cement_paste_density_kg_m3 = (m.total() - m.coarse_aggregate - m.fine_aggregate) / a.cement_paste();
  return v;
}

const char* to_string(PasteDefinition p) {
  return p == PasteDefinition::CementPaste ? "cement-paste" : "mortar";
}
PasteDefinition paste_definition_from_string(const std::string& text) {
  if (text == "cement-paste") return PasteDefinition::CementPaste;
  if (text == "mortar") return PasteDefinition::Mortar;
  throw UsageError(fmt::format("{}: expected cement-paste or mortar, got '{}'", param("paste"), text));
}
const char* to_string(LayerModel m) {
  return m == LayerModel::Proportional ? "proportional" : "uniform";
}
LayerModel layer_model_from_string(const std::string& text) {
  if (text == "proportional") return LayerModel::Proportional;
  if (text == "uniform") return LayerModel::Uniform;
  throw UsageError(fmt::format("{}: expected proportional or uniform, got '{}'", param("paste_layer"), text));
}

double void_paste_volume_eq5(double aggregate_volume, double zeta) {
  return (1.0 / zeta - 1.0) * aggregate_volume;
}

double excess_paste_volume_eq6(double paste_volume, double void_paste_volume) {
  return paste_volume - void_paste_volume;
}

double aggregate_volume_eq7(const std::vector<double>& counts, const std::vector<double>& radii_m) {
  double sum = 0;
  for (size_t i = 0; i < counts.size(); ++i) sum += counts[i] * std::pow(radii_m[i], 3);
  return 4.0 * units::pi / 3.0 * sum;
}

double excess_paste_volume_eq8(const std::vector<double>& counts, const std::vector<double>& radii_m,
                               const std::vector<double>& layer_m) {
  double sum = 0;
  for (size_t i = 0; i < counts.size(); ++i)
    sum += counts[i] * (std::pow(radii_m[i] + layer_m[i], 3) - std::pow(radii_m[i], 3));
  return 4.0 * units::pi / 3.0 * sum;
}

double layer_thickness_eq9(double radius_m, double phi_pex) {
  return radius_m * (1.0 + phi_pex) - radius_m;
}

double phi_pex_printed_eq10(double paste_volume, double aggregate_volume) {
  return 1.0 - std::cbrt(1.0 - paste_volume / aggregate_volume);  // std::cbrt is real for x < 0
}

double phi_pex_satisfying_eq8(double excess_paste_volume, double aggregate_volume) {
  return std::cbrt(1.0 + excess_paste_volume / aggregate_volume) - 1.0;
}

std::vector<double> class_counts(const Grading& grading, double aggregate_volume_m3) {
  std::vector<double> n;
  for (const auto& c : grading)
    n.push_back(aggregate_volume_m3 * c.volume_fraction /
                (units::pi / 6.0 * std::pow(c.diameter_m, 3)));
  return n;
}

double solve_layer_eq8(const Grading& grading, double aggregate_volume_m3,
                       double excess_paste_volume_m3, LayerModel model) {
  if (excess_paste_volume_m3 < 0)
    throw InfeasibleError(fmt::format(
        "eq. (8) has no layer: the excess paste volume is negative ({:.4g}); the paste does not "
        "fill the voids of the compacted aggregate (raise zeta or check the mix)",
        excess_paste_volume_m3));
  if (excess_paste_volume_m3 == 0) return 0.0;
  const auto counts = class_counts(grading, aggregate_volume_m3);
  const auto radii = radii_of(grading);
  const double r_max = *std::max_element(radii.begin(), radii.end());
  // Upper bracket: (1 + phi)^3 - 1 = V_pex / V_a is reached by every class at delta = R_max phi.
  const double phi_bound = std::cbrt(1.0 + excess_paste_volume_m3 / aggregate_volume_m3) - 1.0;
  if (model == LayerModel::Proportional) {
    const auto residual = [&](double phi) {
      std::vector<double> layer;
      for (double r : radii) layer.push_back(layer_thickness_eq9(r, phi));
      return excess_paste_volume_eq8(counts, radii, layer) - excess_paste_volume_m3;
    };
    return bisect_increasing(residual, 0.0, 2.0 * phi_bound + 1e-12);
  }
  const auto residual = [&](double delta) {
    return excess_paste_volume_eq8(counts, radii, std::vector<double>(radii.size(), delta)) -
           excess_paste_volume_m3;
  };
  return bisect_increasing(residual, 0.0, 2.0 * r_max * phi_bound + 1e-15);
}

PackingEstimate random_close_packing_desmond_weeks(const Grading& grading) {
  // Number distribution of the radii from the volume fractions: n_i ~ f_i / R_i^3.
  std::vector<double> weight;
  double total = 0;
  for (const auto& c : grading) {
    weight.push_back(c.volume_fraction / std::pow(c.diameter_m, 3));
    total += weight.back();
  }
  double mean = 0;
  for (size_t i = 0; i < grading.size(); ++i) mean += weight[i] / total * 0.5 * grading[i].diameter_m;
  double m2 = 0, m3 = 0;
  for (size_t i = 0; i < grading.size(); ++i) {
    const double d = 0.5 * grading[i].diameter_m - mean;
    m2 += weight[i] / total * d * d;
    m3 += weight[i] / total * d * d * d;
  }
  PackingEstimate p;
  p.polydispersity = std::sqrt(m2) / mean;
  p.skewness = m2 > 0 ? m3 / std::pow(m2, 1.5) : 0.0;
  // Desmond & Weeks (2014): phi_rcp = phi*_rcp + c1 delta + c2 S delta^2, phi* = 0.634,
  // c1 = 0.0658, c2 = 0.0857.
  p.zeta = 0.634 + 0.0658 * p.polydispersity + 0.0857 * p.skewness * p.polydispersity * p.polydispersity;
  p.source =
      "assumed: compacted (ASTM C29) glass spheres at random close packing of the Table 2 "
      "grading, Desmond & Weeks, Phys. Rev. E 90, 022204 (2014)";
  return p;
}

ExcessPasteResult excess_paste(const MixVolumes& volumes, const Grading& coarse_grading,
                               double zeta, PasteDefinition paste, LayerModel layer) {
  if (!(zeta > 0 && zeta <= 1))
    throw UsageError(fmt::format("zeta must be in (0, 1] (eq. 4), got {}", zeta));
  ExcessPasteResult r;
  r.volumes = volumes;
  r.paste_definition = paste;
  r.layer_model = layer;
  r.zeta = zeta;
  r.V_a = volumes.coarse_aggregate;
  r.V_p = paste == PasteDefinition::CementPaste ? volumes.cement_paste
                                                : volumes.cement_paste + volumes.fine_aggregate;
  r.V_pv = void_paste_volume_eq5(r.V_a, zeta);
  r.V_pex = excess_paste_volume_eq6(r.V_p, r.V_pv);
  if (r.V_pex < 0)
    throw InfeasibleError(fmt::format(
        "mix {}: with zeta = {:.3f} the void paste V_pv = {:.4f} exceeds the paste V_p = {:.4f} "
        "(eq. 5-6): no excess paste; the Excess Paste Theory needs a larger zeta",
        volumes.mix_id, zeta, r.V_pv, r.V_p));
  r.V_c = r.V_a + r.V_pex;  // eq. (11)
  r.V_m = 1.0 - r.V_c;      // eq. (12), V_t = 1

  const double solution = solve_layer_eq8(coarse_grading, r.V_a, r.V_pex, layer);
  const auto counts = class_counts(coarse_grading, r.V_a);
  const auto radii = radii_of(coarse_grading);
  std::vector<double> layer_m;
  for (double radius : radii)
    layer_m.push_back(layer == LayerModel::Proportional ? layer_thickness_eq9(radius, solution)
                                                        : solution);
  if (layer == LayerModel::Proportional) r.phi_pex = solution;
  else r.uniform_delta_m = solution;
  for (size_t i = 0; i < radii.size(); ++i) {
    r.aggregate_diameters_m.push_back(2.0 * radii[i]);
    r.counts_per_m3.push_back(counts[i]);
    r.cap_diameters_m.push_back(2.0 * (radii[i] + layer_m[i]));
  }

  const auto relative_residual = [&](double phi) {
    std::vector<double> l;
    for (double radius : radii) l.push_back(layer_thickness_eq9(radius, phi));
    const double v = excess_paste_volume_eq8(counts, radii, l);
    return r.V_pex > 0 ? (v - r.V_pex) / r.V_pex : v;
  };
  r.phi_pex_eq10_printed = phi_pex_printed_eq10(r.V_p, r.V_a);
  r.phi_pex_eq10_with_excess = phi_pex_printed_eq10(r.V_pex, r.V_a);
  r.eq8_residual_eq10_printed = relative_residual(r.phi_pex_eq10_printed);
  const double v8 = excess_paste_volume_eq8(counts, radii, layer_m);
  r.eq8_residual_solution = r.V_pex > 0 ? (v8 - r.V_pex) / r.V_pex : v8;

  const double paste_density =
      paste == PasteDefinition::CementPaste
          ? volumes.cement_paste_density_kg_m3
          : (volumes.cement_paste_density_kg_m3 * volumes.cement_paste +
             volumes.fine_aggregate_density_kg_m3 * volumes.fine_aggregate) / r.V_p;
  r.paste_density_kg_m3 = paste_density;
  for (size_t i = 0; i < radii.size(); ++i) {
    const double core = std::pow(r.aggregate_diameters_m[i], 3);
    const double whole = std::pow(r.cap_diameters_m[i], 3);
    r.cap_class_densities_kg_m3.push_back(
        (volumes.coarse_aggregate_density_kg_m3 * core + paste_density * (whole - core)) / whole);
  }
  const double cap_mass = volumes.coarse_aggregate_density_kg_m3 * r.V_a + paste_density * r.V_pex;
  r.cap_density_kg_m3 = cap_mass / r.V_c;
  r.mp_density_kg_m3 = r.V_m > 0 ? (volumes.concrete_density_kg_m3 - cap_mass) / r.V_m : 0.0;
  return r;
}

}  // namespace pumpsim::dem
