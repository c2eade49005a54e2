// The concrete: rheology of bulk and lubricating layer (Table 6), and the mix itself (Table 4, 5).
#pragma once
#include <optional>
#include <string>

namespace pumpsim {

// Bingham parameters of the bulk concrete and of the lubricating layer at the wall (SI).
struct Rheology {
  double tau0_Pa = 0.0;     // yield stress of the bulk (ICAR rheometer)
  double mu_Pas = 0.0;      // plastic viscosity of the bulk
  double tau0_ll_Pa = 0.0;  // interface yield stress (tribometer)
  double mu_ll_Pas = 0.0;   // plastic viscosity of the lubricating layer
};

// Mass of each constituent per cubic metre of concrete (Table 4), kg/m^3.
struct MixProportions {
  double water = 0, cement = 0, fly_ash = 0, slag = 0, silica_fume = 0;
  double fine_aggregate = 0, coarse_aggregate = 0, admixture = 0;
  double total() const {
    return water + cement + fly_ash + slag + silica_fume + fine_aggregate + coarse_aggregate +
           admixture;
  }
};

struct Mix {
  std::string id;                  // "B1"
  std::string group;               // "B"
  double water_cement_ratio = 0;   // w/c as printed in Table 4
  double sand_rate = 0;            // fine / (fine + coarse) by mass
  MixProportions kg_per_m3;
  std::optional<double> slump_m;        // Table 5
  std::optional<double> slump_flow_m;   // Table 5
  Rheology rheology;                    // Table 6
  std::optional<double> surface_energy_J_m2;  // section 3.3.4
  std::string source;
};

}  // namespace pumpsim
