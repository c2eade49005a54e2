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
// Effects apply in order; an empty list is the base model itself (no effect was supported).
// Optional keys: "domain" {"tau0_Pa": {"min": 19, "max": 38, "unit": "Pa"}, ...}, the range of every
// input over the rows it was fitted on (a prediction outside it warns, naming the input and the
// range); "parameter_covariance" {"parameters": ["c"], "coordinates": [...], "matrix": [[...]],
// "dof": n - p}, the covariance of the fitted parameters in their fit coordinates (effect.hpp).
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "src/core/pressure_model.hpp"
#include "validation/diagnose/fit.hpp"
#include "validation/domain.hpp"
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
// naming the file and what is wrong: its format, a base_model cycle, a parameter outside the physical
// range its effect declares (named, with the range and its reason). The base model is built from
// `tables` (the data tables the registry says it takes).
std::unique_ptr<PressureModel> load_corrected_model(const std::string& path, const ModelRegistry& registry,
                                                    const DataTables& tables = {});

// The "domain" and "parameter_covariance" objects of the file format.
nlohmann::ordered_json domain_json(const Domain& domain);
nlohmann::ordered_json parameter_covariance_json(const std::vector<EffectParameter>& parameters,
                                                 const FitResult& fit, int rows);

// What a loaded corrected model knows beyond its predictions (nullptr for any other model).
struct CorrectedModelInfo {
  std::string path;
  std::optional<Domain> domain;  // nullopt: the file records none (written by an older pumpsim)
  std::vector<EffectParameter> parameters;  // every effect's, in order
  std::vector<std::size_t> parameter_effect; // which effect (0-based, file order) each belongs to
  std::vector<double> values;               // fitted values, in that order
  std::vector<double> coordinates, covariance;  // fit coordinates and their p x p covariance; empty: none
  int dof = 0;
  std::optional<double> mape_percent, cv_mape_percent;  // in fit and under cross-validation, if recorded
  std::string fitted_on;
};
const CorrectedModelInfo* corrected_model_info(const PressureModel& model);

// The same corrected model with other parameter values (one per parameter, in order): what a band
// samples (b). Throws std::invalid_argument for a model that is not a loaded corrected model, and
// UsageError (a refused draw) for a value outside its parameter's declared physical range.
std::unique_ptr<PressureModel> with_parameter_values(const PressureModel& model, const std::vector<double>& values,
                                                     const ModelRegistry& registry);

// Adds the resolver: a model name ending in ".json" is loaded as a saved corrected model
// (UsageError when the file does not exist).
void register_corrected_model_resolver(ModelRegistry& registry);

}  // namespace pumpsim
