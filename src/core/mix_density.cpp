#include "src/core/mix_density.hpp"

#include <fmt/format.h>
#include <stdexcept>

#include "src/core/errors.hpp"

namespace pumpsim {

AbsoluteVolumes absolute_volumes(const Mix& mix, const std::map<std::string, Material>& materials,
                                 const std::string& materials_file, const ConstituentMaterials& names) {
  const auto volume = [&](double mass_kg, const std::string& material, const char* constituent) {
    if (mass_kg == 0) return 0.0;
    const auto it = materials.find(material);
    if (it == materials.end() || !(it->second.density_kg_m3 > 0))
      throw InputError(materials_file, 0, 0,
                       fmt::format("material '{}' with a positive density_kg_m3 is needed for the "
                                   "absolute volume of the {} of mix {} ({} kg/m3)",
                                   material, constituent, mix.id, mass_kg));
    return mass_kg / it->second.density_kg_m3;
  };
  const MixProportions& m = mix.kg_per_m3;
  AbsoluteVolumes v;
  v.water = volume(m.water, names.water, "water");
  v.cement = volume(m.cement, names.cement, "cement");
  v.fly_ash = volume(m.fly_ash, names.fly_ash, "fly ash");
  v.slag = volume(m.slag, names.slag, "slag");
  v.silica_fume = volume(m.silica_fume, names.silica_fume, "silica fume");
  v.fine_aggregate = volume(m.fine_aggregate, names.fine_aggregate, "fine aggregate");
  v.coarse_aggregate = volume(m.coarse_aggregate, names.coarse_aggregate, "coarse aggregate");
  v.admixture = volume(m.admixture, names.admixture, "admixture");
  return v;
}

double concrete_density_kg_m3(const Mix& mix, const std::map<std::string, Material>& materials,
                              const std::string& materials_file, const ConstituentMaterials& names) {
  const double volume_m3 = absolute_volumes(mix, materials, materials_file, names).total();
  if (!(volume_m3 > 0))
    throw std::invalid_argument(
        fmt::format("mix {} has no proportions (every Table 4 mass is 0): no density", mix.id));
  return mix.kg_per_m3.total() / volume_m3;  // assumed: no entrained air
}

}  // namespace pumpsim
