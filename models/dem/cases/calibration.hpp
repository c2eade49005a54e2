// The paper's mesocalibration tests (Hao et al. 2021, section 2.3) run in the DEM. Each measures
// one contact parameter the way the laboratory did, from a quantity a camera would see, so the
// parameter put into the model must come back out:
//   drop:     free fall from H and rebound to h, e = sqrt(h / H)                      (eq. 1)
//   roll:     a sphere on a slowly tilting plate, mu_r = tan(theta_c)                 (eq. 2)
//   slide:    a bonded triplet on a slowly tilting plate, mu_s = tan(theta_c)         (eq. 3)
//   cohesion: a sphere with JKR adhesion on a slowly tilting plate rolls at theta_c where
//             m g sin(theta_c) = mu_r (m g cos(theta_c) + F_pullout), F_pullout = 1.5 pi gamma R*,
//             so gamma = m g (sin - mu_r cos) / (1.5 pi R* mu_r)           (section 2.3.4, Fig. 9)
// The plate's tilt is applied by turning gravity (equivalent for a slow tilt).
#pragma once
#include <string>

#include "models/dem/cases/dem_tables.hpp"
#include "models/dem/contact/mixing.hpp"

namespace pumpsim::dem {

enum class CalibrationTest { Drop, Roll, Slide, Cohesion };
CalibrationTest parse_calibration_test(const std::string& name);  // throws std::invalid_argument
std::string calibration_test_name(CalibrationTest test);

// The paper's glass (section 2.1.2: 2530 kg/m3, G = 1.97 GPa, nu = 0.25), fine glass (section
// 2.1.2: 2487 kg/m3, G = 1.93 GPa, nu = 0.26; the MP of the pump case) and stainless steel
// (section 2.3: 7750 kg/m3, G = 72.797 GPa, nu = 0.305), from their rows of data/materials.csv
// (coarse_glass, fine_glass, stainless_steel; InputError naming the file if one is missing);
// E = 2 G (1 + nu).
ElasticMaterial paper_glass(const DemTables& tables);
ElasticMaterial paper_fine_glass(const DemTables& tables);
ElasticMaterial paper_steel(const DemTables& tables);
// A case's reduced material: Young's modulus times modulus_scale (the reduction's shear-modulus
// factor, the same on G at a fixed nu), the given density.
ElasticMaterial scaled_material(ElasticMaterial m, double modulus_scale, double density_kg_m3);

struct CalibrationInput {
  CalibrationTest test = CalibrationTest::Drop;
  double diameter_m = 0.012;          // the paper's CAP tests used 10-16 mm, 12 mm for e
  ElasticMaterial particle;  // the caller's: paper_glass(tables) for the paper's tests
  ElasticMaterial plate;     // paper_steel(tables)
  double restitution = 0.5;           // assumed: the paper gives e only in Figure 12
  double static_friction = 0.178;     // CAP-geometry, B1 (section 3.3.3)
  double rolling_friction = 0.083;    // CAP-geometry, B1 (section 3.3.2)
  double surface_energy_J_m2 = 0.374; // B1 (section 3.3.4); used by the cohesion test only
  double drop_height_m = 0.1;         // the paper's highest release height (section 2.3.1)
  double tilt_rate_rad_s = 0.1;
  int threads = 1;
};

struct CalibrationResult {
  std::string test;       // drop, roll, slide, cohesion
  std::string parameter;  // restitution, rolling_friction, static_friction, surface_energy_J_m2
  double input = 0;
  double measured = 0;
  double critical_angle_rad = 0;  // tilt tests
  double rebound_height_m = 0;    // drop
  double time_step_s = 0;
  long steps = 0;
};

CalibrationResult run_calibration(const CalibrationInput& input);

}  // namespace pumpsim::dem
