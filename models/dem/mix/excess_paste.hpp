// Mix to DEM phases by the Excess Paste Theory (Hao et al. 2021, section 3.2, eqs. 4-12).
//
// The concrete is split into coarse aggregate (V_a) and paste (V_p). Compacted, the aggregate
// leaves voids that the void paste fills (eq. 5); the rest, the excess paste (eq. 6), coats each
// aggregate particle with a layer delta_pex (eq. 8). A coarse-aggregate particle (CAP) of the
// DEM is an aggregate plus its layer (eq. 11); the mortar particles (MP) take the rest (eq. 12).
//
// Labelled assumptions (see docs/dem-pump.md):
//  - V_t normalisation: Table 4's masses over the densities give more than 1 m^3 of absolute
//    volume for every mix (B1: 1.163 m^3); the phase volumes are scaled to the sum of absolute
//    volumes (no entrained air), so they are fractions of the concrete's volume.
//  - "Paste" is the cement paste (water, binders, admixture) by default: the text says the paste
//    wrapping a CAP is the same as the paste wrapping an MP (fine aggregate wrapped by paste).
//    The alternative (the whole mortar as the coarse phase's paste) is selectable.
//  - zeta (eq. 4) is not given by the paper; by default the random close packing of the Table 2
//    grading from Desmond & Weeks' empirical fit (Phys. Rev. E 90, 022204, 2014).
#pragma once
#include <map>
#include <string>
#include <vector>

#include "src/core/materials.hpp"
#include "src/core/mix.hpp"

namespace pumpsim::dem {

// Absolute volumes of a mix (Table 4 masses / densities), m^3 per printed batch, and the same
// scaled to fractions of the concrete's volume (the labelled V_t normalisation).
struct MixVolumes {
  std::string mix_id;
  double absolute_total_m3 = 0;  // sum of absolute volumes of the Table 4 batch
  double coarse_aggregate = 0;   // volume fractions (sum of the four = 1)
  double fine_aggregate = 0;
  double cement_paste = 0;  // water + cement + fly ash + slag + silica fume + admixture
  double binder_and_water_only = 0;  // the same without the admixture, for reference
  // Densities, kg/m^3: of the concrete (batch mass / absolute volume), of each phase.
  double concrete_density_kg_m3 = 0;
  double coarse_aggregate_density_kg_m3 = 0;
  double fine_aggregate_density_kg_m3 = 0;
  double cement_paste_density_kg_m3 = 0;
};

// Throws InputError (naming the materials file) when a constituent's density is missing.
MixVolumes mix_volumes(const Mix& mix, const std::map<std::string, Material>& materials,
                       const std::string& materials_file);

enum class PasteDefinition { CementPaste, Mortar };
const char* to_string(PasteDefinition p);
PasteDefinition paste_definition_from_string(const std::string& text);  // UsageError if unknown

// How the excess-paste layer depends on the aggregate radius.
//  Proportional: delta_i = phi_pex * R_i (eq. 9), phi_pex chosen so that eq. (8) holds.
//  Uniform: one delta for all sizes, the literal reading of eq. (8).
enum class LayerModel { Proportional, Uniform };
const char* to_string(LayerModel m);
LayerModel layer_model_from_string(const std::string& text);  // UsageError if unknown

// ---- the equations, as pure functions (volumes in any consistent unit) ----
// eq. (5): V_pv = (1/zeta - 1) V_a
double void_paste_volume_eq5(double aggregate_volume, double packing_density_zeta);
// eq. (6): V_pex = V_p - V_pv
double excess_paste_volume_eq6(double paste_volume, double void_paste_volume);
// eq. (7): V_a = 4 pi / 3 sum N_i R_i^3, with N_i per grading class.
double aggregate_volume_eq7(const std::vector<double>& counts, const std::vector<double>& radii_m);
// eq. (8) with one layer thickness per class: 4 pi / 3 sum N_i ((R_i + delta_i)^3 - R_i^3)
double excess_paste_volume_eq8(const std::vector<double>& counts, const std::vector<double>& radii_m,
                               const std::vector<double>& layer_m);
// eq. (9): delta_i = R_i (1 + phi_pex) - R_i
double layer_thickness_eq9(double radius_m, double phi_pex);
// eq. (10) as printed: phi_pex = 1 - cbrt(1 - V_p / V_a). NaN-free: the real cube root is used
// when V_p > V_a (the printed formula then gives phi_pex > 1).
double phi_pex_printed_eq10(double paste_volume, double aggregate_volume);
// The phi_pex that makes eqs. (8)-(9) hold: (1 + phi)^3 = 1 + V_pex / V_a (closed form).
double phi_pex_satisfying_eq8(double excess_paste_volume, double aggregate_volume);

// Numbers of aggregate particles per class in `aggregate_volume` (m^3) of a grading by volume.
std::vector<double> class_counts(const Grading& grading, double aggregate_volume_m3);

// Solves eq. (8) for the layer by bracketing root finding (Brent). Proportional: returns phi_pex;
// Uniform: returns delta in metres. Throws InfeasibleError when V_pex < 0.
double solve_layer_eq8(const Grading& grading, double aggregate_volume_m3,
                       double excess_paste_volume_m3, LayerModel model);

// ---- zeta: packing density of the compacted coarse aggregate (eq. 4) ----
struct PackingEstimate {
  double polydispersity = 0;  // std(R) / mean(R) of the number distribution
  double skewness = 0;        // of the number distribution of R
  double zeta = 0;
  std::string source;
};
// Random close packing of spheres with the grading's size distribution: Desmond & Weeks (2014),
// phi_rcp = 0.634 + 0.0658 delta + 0.0857 S delta^2.
PackingEstimate random_close_packing_desmond_weeks(const Grading& grading);

// ---- the whole chain for one mix ----
struct ExcessPasteResult {
  MixVolumes volumes;
  PasteDefinition paste_definition = PasteDefinition::CementPaste;
  LayerModel layer_model = LayerModel::Proportional;
  double zeta = 0;
  // Volume fractions of the concrete (V_t = 1).
  double V_a = 0, V_p = 0, V_pv = 0, V_pex = 0;
  double V_c = 0;  // eq. (11): CAP volume
  double V_m = 0;  // eq. (12): mortar-particle volume
  // The layer satisfying eq. (8).
  double phi_pex = 0;           // proportional model (NaN-free: 0 for the uniform model)
  double uniform_delta_m = 0;   // uniform model (0 for the proportional model)
  // Per grading class: aggregate diameter, aggregates per m^3 of concrete (eq. 7), CAP diameter
  // (aggregate + 2 delta_i), CAP density (glass core + paste layer).
  std::vector<double> aggregate_diameters_m;
  std::vector<double> counts_per_m3;
  std::vector<double> cap_diameters_m;
  std::vector<double> cap_class_densities_kg_m3;
  double paste_density_kg_m3 = 0;  // of the layer (the chosen paste definition)
  // What eq. (10) as printed gives, and how far from eq. (8) it is.
  double phi_pex_eq10_printed = 0;        // with V_p, as printed
  double phi_pex_eq10_with_excess = 0;    // with V_pex in place of V_p
  double eq8_residual_eq10_printed = 0;   // (V_pex(eq.8 with eq.10 phi) - V_pex(eq.6)) / V_pex
  double eq8_residual_solution = 0;       // the same for our solution (root-finding tolerance)
  // Densities of the DEM phases (mass of aggregate + layer over CAP volume; the rest for MP), so
  // that rho_CAP V_c + rho_MP V_m = rho_concrete.
  double cap_density_kg_m3 = 0;  // mean over the CAP phase
  double mp_density_kg_m3 = 0;
};

// Throws InfeasibleError when the paste does not fill the voids (V_pex < 0), naming zeta.
ExcessPasteResult excess_paste(const MixVolumes& volumes, const Grading& coarse_grading,
                               double zeta, PasteDefinition paste = PasteDefinition::CementPaste,
                               LayerModel layer = LayerModel::Proportional);

}  // namespace pumpsim::dem
