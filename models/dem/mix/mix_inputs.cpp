#include "models/dem/mix/mix_inputs.hpp"


namespace pumpsim::dem {

MixInputs make_mix_inputs(const Mix& mix, const std::map<std::string, Material>& materials,
                          const std::string& materials_file, const Grading& coarse_grading) {
  MixInputs in;
  in.mix = mix;
  in.materials = materials;
  in.materials_file = materials_file;
  in.coarse_grading = coarse_grading;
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
