// What a DEM case of one mix needs from the data tables (its row of mixes.csv, materials.csv,
// grading_coarse.csv), turned into Excess Paste Theory volumes in one step, so the mix command,
// the pump case and the LIGGGHTS export all build them the same way (DemTables::mix_inputs).
#pragma once
#include <map>
#include <optional>
#include <string>

#include "models/dem/mix/excess_paste.hpp"
#include "src/core/materials.hpp"
#include "src/core/mix.hpp"

namespace pumpsim::dem {

struct MixInputs {
  Mix mix;
  std::map<std::string, Material> materials;
  std::string materials_file;  // for messages
  Grading coarse_grading;
  MixVolumes volumes;
  PackingEstimate default_packing;  // zeta when none is given
};

// InputError naming `materials_file` when a material the mix uses is missing.
MixInputs make_mix_inputs(const Mix& mix, const std::map<std::string, Material>& materials,
                          const std::string& materials_file, const Grading& coarse_grading);

// EPT of a loaded mix; zeta defaults to the packing estimate of the grading.
ExcessPasteResult excess_paste_of(const MixInputs& inputs, std::optional<double> zeta = std::nullopt,
                                  PasteDefinition paste = PasteDefinition::CementPaste,
                                  LayerModel layer = LayerModel::Proportional);

}  // namespace pumpsim::dem
