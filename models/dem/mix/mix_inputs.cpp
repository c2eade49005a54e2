#include "models/dem/mix/mix_inputs.hpp"

#include "src/io/tables.hpp"

namespace pumpsim::dem {

MixInputs load_mix_inputs(const std::string& mix_id) {
  MixInputs in;
  const auto mixes = load_mixes(data_path("mixes.csv"));
  in.mix = find_mix(mixes, mix_id);
  const std::string materials_file = data_path("materials.csv");
  in.materials = load_materials(materials_file);
  in.coarse_grading = load_grading(data_path("grading_coarse.csv"));
  in.volumes = mix_volumes(in.mix, in.materials, materials_file);
  in.default_packing = random_close_packing_desmond_weeks(in.coarse_grading);
  return in;
}

ExcessPasteResult excess_paste_of(const MixInputs& inputs, std::optional<double> zeta,
                                  PasteDefinition paste, LayerModel layer) {
  return excess_paste(inputs.volumes, inputs.coarse_grading,
                      zeta.value_or(inputs.default_packing.zeta), paste, layer);
}

}  // namespace pumpsim::dem
