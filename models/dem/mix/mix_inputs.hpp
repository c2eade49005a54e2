// The bundled data a DEM case of one mix needs (data/mixes.csv, materials.csv,
// grading_coarse.csv), loaded and turned into Excess Paste Theory volumes in one step, so the
// mix command, the pump case and the LIGGGHTS export all read them the same way.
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
  Grading coarse_grading;
  MixVolumes volumes;
  PackingEstimate default_packing;  // zeta when none is given
};

// Throws UsageError for an unknown mix id, InputError for a bad data file.
MixInputs load_mix_inputs(const std::string& mix_id);

// EPT of a loaded mix; zeta defaults to the packing estimate of the grading.
ExcessPasteResult excess_paste_of(const MixInputs& inputs, std::optional<double> zeta = std::nullopt,
                                  PasteDefinition paste = PasteDefinition::CementPaste,
                                  LayerModel layer = LayerModel::Proportional);

}  // namespace pumpsim::dem
