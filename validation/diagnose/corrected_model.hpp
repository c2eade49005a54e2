// A corrected model saved by `pumpsim diagnose` (DIR/corrected_model.json) and loaded by name: a
// registry resolver makes `--model out/diag/corrected_model.json` work in predict and validate.
//
// File format (JSON):
//   {"pumpsim_corrected_model": 1, "base_model": "kaplan", "base_options": {},
//    "effects": [{"kind": "yield_wall_stress", "covariate": "", "target": "",
//                 "covariate_reference": 0, "parameters": {"c": 12.3}}], ...}
// Effects apply in order (forward selection writes one item per kept effect); an empty list is the
// base model itself (no effect was supported). A grouping effect adds "levels": ["L1", "L2"] with
// one parameter "f[L1]" per level; herschel_bulkley_layer keeps U0 (m/s) in covariate_reference.
// Files of version 1 without these keys (one effect) read as before; another version is refused.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "src/core/pressure_model.hpp"
#include "validation/effects/effect.hpp"

namespace pumpsim {

struct SavedEffect {
  std::shared_ptr<const Effect> effect;
  std::vector<double> values;
};

// The JSON text of a corrected model. `extra` keys (fit statistics) are merged in for the reader.
std::string corrected_model_json(const std::string& base_model, const std::vector<SavedEffect>& effects,
                                 const std::string& extra_json_object = "{}");

// Builds the model a saved file describes; base models come from `registry`. Throws InputError
// naming the file and what is wrong.
std::unique_ptr<PressureModel> load_corrected_model(const std::string& path, const ModelRegistry& registry);

// Adds the resolver: a model name ending in ".json" is loaded as a saved corrected model
// (UsageError when the file does not exist).
void register_corrected_model_resolver(ModelRegistry& registry);

}  // namespace pumpsim
