// The flags that describe a prediction request, shared by `pumpsim predict` and `pumpsim sweep`:
// the concrete (a mix from the data, or rheology flags), the pipe (a circuit file or one straight
// section), the flow, and the per-case overrides e and k. One table of numeric flags, so that a
// sweep can vary any of them with the same units and ranges.
#pragma once
#include <map>
#include <optional>
#include <random>
#include <utility>
#include <string>
#include <vector>

#include "src/cli/cli.hpp"
#include "src/core/case.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim::cli {

// What the flags said, in SI; optional where a flag may be left out.
struct CaseInputs {
  std::string mix_id;          // "" when the rheology came from flags only
  std::string mix_source;      // where the mix's numbers came from (file)
  std::optional<double> tau0_Pa, mu_Pas, tau0_ll_Pa, mu_ll_Pas;
  std::optional<double> slump_m, density_kg_m3, layer_thickness_m, filling_coefficient;
  bool density_from_mix = false;  // from the mix's masses and absolute volume (mix_density.hpp)
  double flow_m3_s = 0;
  std::optional<double> diameter_m;
  double length_m = 1.0;
  std::string circuit_file;     // "" for a single straight section
  // Uncertainty given as VALUE+-SD on a numeric flag (flag name -> mean and standard deviation,
  // in the flag's unit), and --rheology-sd-percent (one standard deviation, percent of each of
  // tau0, mu, tau0_LL, mu_LL and the slump).
  std::map<std::string, std::pair<double, double>> uncertain;
  std::optional<double> rheology_sd_percent;
  // Rheology or slump flags given with --mix: the mix's density is then another concrete's.
  std::vector<std::string> mix_overridden;
  std::vector<std::string> warnings;  // about the inputs (density), printed with every model
};

// A numeric flag: its name (also its unit's carrier), unit, range, and where it lands in CaseInputs.
struct NumericFlag {
  std::string name;  // "flow-m3h"
  std::string unit;  // "m3/h"
  double min, max;
  std::string meaning;
  bool sweepable;
  void (*set)(CaseInputs&, double value);  // converts to SI
};
const std::vector<NumericFlag>& numeric_flags();
const NumericFlag& numeric_flag(const std::string& name);  // UsageError listing the names

// Which flags a command takes: a whole pipeline (predict: --mix, --mixes, --materials, every
// numeric flag, --circuit, --bends), or the loss per metre of one straight horizontal pipe
// (sweep: --mix, --mixes and the sweepable numeric flags; no length, density or circuit).
enum class CaseFlagSet { Pipeline, LossPerMetre };
void add_case_flags(po::options_description& options, CaseFlagSet set);
// Reads them (the mix table is loaded when --mix is given). Flags override the mix's values. With
// CaseFlagSet::Pipeline the mix's density is computed (mix_density.hpp) unless --density-kg-m3.
CaseInputs case_inputs_from(const po::variables_map& vm, CaseFlagSet set);
// The request: checks that the concrete is given (all four rheology values, or a slump alone for
// jgj: the rheology is then NaN and kaplan refuses it) and loads the circuit file. Throws UsageError.
// A numeric flag's value may be VALUE+-SD (a standard deviation, in the flag's unit).
Case make_case(const CaseInputs& inputs);
// Sets the case's concrete, flow and (without a circuit file) its straight pipe from the inputs; the
// circuit file is not read again (what a band's draws use).
void apply_inputs(Case& c, const CaseInputs& inputs);
// Whether the inputs carry any uncertainty (+-, or --rheology-sd-percent).
bool has_uncertainty(const CaseInputs& inputs);
// One draw of the inputs: every uncertain flag from a normal (mean, sd) inside the flag's range,
// and the rheology and slump scaled by a normal factor 1 +- percent / 100 (each its own).
CaseInputs draw_inputs(const CaseInputs& inputs, std::mt19937_64& rng);
// Model options implied by the flags (--bends equivalent-length).
ModelOptions model_options_from(const po::variables_map& vm);
// The repeatable --model-option MODEL.KEY=VALUE (e.g. dem.shear_modulus_scale=0.1; keys and values
// in SI, as each model documents them), by model. UsageError for a malformed word, a value that is
// not a finite number, a key given twice, or a model not among `models`; each model then refuses
// keys it does not know.
void add_model_option_flag(po::options_description& options);
std::map<std::string, ModelOptions> model_options_by_model(const po::variables_map& vm,
                                                           const std::vector<std::string>& models);
// One line saying what is being predicted.
std::string describe(const CaseInputs& inputs, const Case& c);

}  // namespace pumpsim::cli

namespace pumpsim::cli {
// Refuses (UsageError) an output folder that cannot be made: an existing file of that name, or a
// nearest existing parent that is not a writable folder. Creates nothing.
void check_output_folder(const std::string& folder);
}  // namespace pumpsim::cli
