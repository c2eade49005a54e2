// Absolute volumes of a mix and the fresh concrete's density, from the Table 4 masses and the
// material densities (data/materials.csv). The one place pumpsim turns a mix into a density.
//
// Table 4's masses are "per cubic metre", but over the densities of Table 1 and section 2.1.2
// they fill more than 1 m^3 (B1: 1.163 m^3). So the density is not the sum of the masses
// (B1: 2704.5 kg/m^3): it is the batch mass over its absolute volume (B1: 2325.3 kg/m^3).
// Labelled assumption: no entrained air (the paper gives no air content).
#pragma once
#include <map>
#include <string>

#include "src/core/materials.hpp"
#include "src/core/mix.hpp"

namespace pumpsim {

// The material (a row of the material table) whose density each constituent of Table 4 takes.
struct ConstituentMaterials {
  std::string water = "water", cement = "cement", fly_ash = "fly_ash", slag = "slag",
              silica_fume = "silica_fume", fine_aggregate = "fine_glass",
              coarse_aggregate = "coarse_glass", admixture = "admixture";
};

// Absolute volume of each constituent of a mix's batch, m^3: mass / density.
struct AbsoluteVolumes {
  double water = 0, cement = 0, fly_ash = 0, slag = 0, silica_fume = 0;
  double fine_aggregate = 0, coarse_aggregate = 0, admixture = 0;
  // water + cement + fly ash + slag + silica fume
  double binder_and_water() const { return water + cement + fly_ash + slag + silica_fume; }
  // the cement paste: binder and water plus the admixture
  double cement_paste() const { return binder_and_water() + admixture; }
  double total() const { return cement_paste() + fine_aggregate + coarse_aggregate; }
};

// V_i = m_i / rho_i for each constituent. A constituent with a positive mass needs its material
// with a positive density_kg_m3; otherwise throws InputError naming `materials_file`, the
// material and the mix.
AbsoluteVolumes absolute_volumes(const Mix& mix, const std::map<std::string, Material>& materials,
                                 const std::string& materials_file,
                                 const ConstituentMaterials& names = {});

// rho = sum m_i / sum V_i, kg/m^3 (assumed: no entrained air). The mix must have proportions
// (mix.kg_per_m3.total() > 0; std::invalid_argument otherwise).
double concrete_density_kg_m3(const Mix& mix, const std::map<std::string, Material>& materials,
                              const std::string& materials_file,
                              const ConstituentMaterials& names = {});

}  // namespace pumpsim
