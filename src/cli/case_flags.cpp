#include "src/cli/case_flags.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "src/cli/data_flags.hpp"
#include "src/core/errors.hpp"
#include "src/core/mix_density.hpp"
#include "src/core/units.hpp"
#include "validation/band.hpp"
#include "src/io/number.hpp"
#include "src/io/tables.hpp"

#include <unistd.h>

namespace pumpsim::cli {

const std::vector<NumericFlag>& numeric_flags() {
  static const std::vector<NumericFlag> table = {
      {"flow-m3h", "m3/h", 0.01, 1000, "pumping flow rate", true,
       [](CaseInputs& c, double v) { c.flow_m3_s = units::m3h_to_m3s(v); }},
      {"diameter-mm", "mm", 10, 2000, "inner diameter of the single straight pipe", true,
       [](CaseInputs& c, double v) { c.diameter_m = units::mm_to_m(v); }},
      {"length-m", "m", 0.001, 1e5, "length of the single straight pipe (default 1 m)", false,
       [](CaseInputs& c, double v) { c.length_m = v; }},
      {"tau0-pa", "Pa", 0, 1e5, "yield stress of the bulk concrete", true,
       [](CaseInputs& c, double v) { c.tau0_Pa = v; }},
      {"mu-pas", "Pa.s", 1e-3, 1e5, "plastic viscosity of the bulk concrete", true,
       [](CaseInputs& c, double v) { c.mu_Pas = v; }},
      {"tau0-ll-pa", "Pa", 0, 1e5, "yield stress of the lubricating layer", true,
       [](CaseInputs& c, double v) { c.tau0_ll_Pa = v; }},
      {"mu-ll-pas", "Pa.s", 1e-3, 1e5, "plastic viscosity of the lubricating layer", true,
       [](CaseInputs& c, double v) { c.mu_ll_Pas = v; }},
      {"slump-mm", "mm", 0, 350, "slump (used by jgj)", true,
       [](CaseInputs& c, double v) { c.slump_m = units::mm_to_m(v); }},
      {"density-kg-m3", "kg/m3", 100, 10000, "fresh density, for the lift rho g h", false,
       [](CaseInputs& c, double v) {
         c.density_kg_m3 = v;
         c.density_from_mix = false;
       }},
      {"e-mm", "mm", 0.01, 50, "lubricating-layer thickness e of eq. (13) (model default 3 mm)", true,
       [](CaseInputs& c, double v) { c.layer_thickness_m = units::mm_to_m(v); }},
      {"k", "", 0.01, 1, "pipe-filling coefficient k of eq. (13) (model default 1)", true,
       [](CaseInputs& c, double v) { c.filling_coefficient = v; }},
  };
  return table;
}

const NumericFlag& numeric_flag(const std::string& name) {
  std::string names;
  for (const auto& f : numeric_flags()) {
    if (f.name == name) return f;
    if (f.sweepable) names += (names.empty() ? "" : ", ") + f.name;
  }
  throw UsageError(fmt::format("unknown input '{}'; one of: {}", name, names));
}

void add_case_flags(po::options_description& options, CaseFlagSet set) {
  const bool pipeline = set == CaseFlagSet::Pipeline;
  options.add_options()("mix", po::value<std::string>()->value_name("ID"),
                        pipeline ? "mix id from the mix table (A1 ... C3): its rheology, slump and density"
                                 : "mix id from the mix table (A1 ... C3): its rheology and slump")(
      "mixes", po::value<std::string>()->value_name("FILE"),
      "mix table (default: the bundled data/mixes.csv)");
  add_contact_table_option(options);  // for the dem model's mixes
  if (pipeline)
    options.add_options()("materials", po::value<std::string>()->value_name("FILE"),
                          "material table for the mix's density (default: the bundled data/materials.csv)");
  for (const auto& f : numeric_flags()) {
    if (!pipeline && !f.sweepable) continue;
    const std::string help =
        f.unit.empty() ? f.meaning : fmt::format("{}, {}", f.meaning, f.unit);
    options.add_options()(f.name.c_str(), po::value<std::string>()->value_name(f.unit.empty() ? "NUM" : f.unit),
                          help.c_str());
  }
  if (pipeline)
    options.add_options()("circuit", po::value<std::string>()->value_name("FILE"),
                          "circuit table (one row per section), instead of --diameter-mm/--length-m")(
        "bends", po::value<std::string>()->default_value("table")->value_name("METHOD"),
        "bend term: 'table' (JGJ/T 10, 0.1 MPa per 90 deg) or 'equivalent-length' "
        "(12 m per 90 deg at R 0.5 m, 9 m at R 1 m)");
}

CaseInputs case_inputs_from(const po::variables_map& vm, CaseFlagSet set) {
  CaseInputs in;
  if (vm.count("mix")) {
    const std::string file =
        vm.count("mixes") ? vm["mixes"].as<std::string>() : data_path("mixes.csv");
    const auto mixes = load_mixes(file);
    const Mix& mix = find_mix(mixes, vm["mix"].as<std::string>());
    in.mix_id = mix.id;
    in.mix_source = file;
    in.tau0_Pa = mix.rheology.tau0_Pa;
    in.mu_Pas = mix.rheology.mu_Pas;
    in.tau0_ll_Pa = mix.rheology.tau0_ll_Pa;
    in.mu_ll_Pas = mix.rheology.mu_ll_Pas;
    in.slump_m = mix.slump_m;
    // Fresh density: batch mass over absolute volume (src/core/mix_density.hpp); a
    // --density-kg-m3 flag replaces it, so the material table is read only when it is needed.
    if (set == CaseFlagSet::Pipeline && mix.kg_per_m3.total() > 0 && !vm.count("density-kg-m3")) {
      const std::string materials_file =
          vm.count("materials") ? vm["materials"].as<std::string>() : data_path("materials.csv");
      in.density_kg_m3 = concrete_density_kg_m3(mix, load_materials(materials_file), materials_file);
      in.density_from_mix = true;
    }
  } else if (vm.count("mixes") || vm.count("materials")) {
    throw UsageError(fmt::format("--{} gives a table for a mix; pick the mix with --mix",
                                 vm.count("mixes") ? "mixes" : "materials"));
  }
  for (const auto& f : numeric_flags()) {
    if (!vm.count(f.name)) continue;
    const std::string text = vm[f.name].as<std::string>();
    const auto pm = text.find("+-");
    if (pm == std::string::npos) {
      f.set(in, quantity(vm, f.name, f.unit, f.min, f.max));
      continue;
    }
    const double mean = parse_flag_value(f.name, text.substr(0, pm), f.unit, f.min, f.max);
    const double sd = parse_flag_value(f.name + " (the +- standard deviation)", text.substr(pm + 2), f.unit, 0, f.max);
    f.set(in, mean);
    if (sd > 0) in.uncertain[f.name] = {mean, sd};
  }
  if (!in.mix_id.empty())
    for (const char* name : {"tau0-pa", "mu-pas", "tau0-ll-pa", "mu-ll-pas", "slump-mm"})
      if (vm.count(name)) in.mix_overridden.push_back(std::string("--") + name);
  if (in.density_from_mix && !in.mix_overridden.empty())
    in.warnings.push_back(fmt::format(
        "the density {:.0f} kg/m3 is mix {}'s, but {} changed the concrete: give --density-kg-m3 for this concrete",
        *in.density_kg_m3, in.mix_id, fmt::join(in.mix_overridden, ", ")));
  if (vm.count("circuit")) {
    if (vm.count("diameter-mm") || vm.count("length-m"))
      throw UsageError("give either --circuit or --diameter-mm/--length-m, not both");
    in.circuit_file = vm["circuit"].as<std::string>();
  }
  return in;
}

Case make_case(const CaseInputs& in) {
  std::vector<std::string> missing;
  if (!in.tau0_Pa) missing.push_back("--tau0-pa");
  if (!in.mu_Pas) missing.push_back("--mu-pas");
  if (!in.tau0_ll_Pa) missing.push_back("--tau0-ll-pa");
  if (!in.mu_ll_Pas) missing.push_back("--mu-ll-pas");
  const bool slump_only = missing.size() == 4 && in.slump_m;
  if (!missing.empty() && !slump_only)
    throw UsageError(fmt::format("the concrete is incomplete: give --mix ID, all four rheology flags "
                                 "(missing: {}) for kaplan, or --slump-mm alone for jgj", fmt::join(missing, ", ")));
  if (!(in.flow_m3_s > 0)) throw UsageError("--flow-m3h is required");
  Case c;
  c.id = in.mix_id.empty() ? "flags" : in.mix_id;
  c.concrete.mix_id = in.mix_id;
  if (!in.circuit_file.empty())
    c.circuit = load_circuit(in.circuit_file);
  else if (!in.diameter_m)
    throw UsageError("the pipe is missing: give --circuit FILE, or --diameter-mm (and --length-m)");
  apply_inputs(c, in);
  return c;
}

void apply_inputs(Case& c, const CaseInputs& in) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.concrete.rheology = {in.tau0_Pa.value_or(nan), in.mu_Pas.value_or(nan), in.tau0_ll_Pa.value_or(nan),
                         in.mu_ll_Pas.value_or(nan)};
  c.concrete.slump_m = in.slump_m;
  c.concrete.density_kg_m3 = in.density_kg_m3;
  c.concrete.layer_thickness_m = in.layer_thickness_m;
  c.concrete.filling_coefficient = in.filling_coefficient;
  c.operating.flow_m3_s = in.flow_m3_s;
  if (in.circuit_file.empty() && in.diameter_m)
    c.circuit = Circuit::single_straight(*in.diameter_m, in.length_m, 0.0, "straight pipe");
}

bool has_uncertainty(const CaseInputs& in) { return !in.uncertain.empty() || in.rheology_sd_percent.has_value(); }

CaseInputs draw_inputs(const CaseInputs& in, std::mt19937_64& rng) {
  CaseInputs out = in;
  for (const auto& [name, mean_sd] : in.uncertain) {
    const NumericFlag& f = numeric_flag(name);
    f.set(out, draw_truncated_normal(rng, mean_sd.first, mean_sd.second, f.min, f.max));
  }
  if (in.rheology_sd_percent) {
    const double sd = *in.rheology_sd_percent / 100.0;
    for (std::optional<double>* v : {&out.tau0_Pa, &out.mu_Pas, &out.tau0_ll_Pa, &out.mu_ll_Pas, &out.slump_m})
      if (*v) **v *= draw_truncated_normal(rng, 1.0, sd, 0.01, 10.0);
  }
  return out;
}

ModelOptions model_options_from(const po::variables_map& vm) {
  ModelOptions options;
  if (!vm.count("bends")) return options;
  const std::string bends = vm["bends"].as<std::string>();
  if (bends == "equivalent-length")
    options["bend_equivalent_length"] = 1.0;
  else if (bends != "table")
    throw UsageError(fmt::format("--bends: expected 'table' or 'equivalent-length', got '{}'", bends));
  return options;
}

void add_model_option_flag(po::options_description& options) {
  options.add_options()("model-option", po::value<std::vector<std::string>>()->composing()->value_name("MODEL.KEY=VALUE"),
                        "an option of one model, repeatable, keys and values in SI (e.g. dem.shear_modulus_scale=0.1, "
                        "dem.seed=2, dem.threads=2; a key the model does not take is refused with the list of those it takes)");
}

std::map<std::string, ModelOptions> model_options_by_model(const po::variables_map& vm,
                                                           const std::vector<std::string>& models) {
  std::map<std::string, ModelOptions> by_model;
  if (!vm.count("model-option")) return by_model;
  for (const auto& word : vm["model-option"].as<std::vector<std::string>>()) {
    const auto dot = word.find('.'), equals = word.find('=');
    if (dot == std::string::npos || equals == std::string::npos || dot == 0 || equals < dot + 2)
      throw UsageError(fmt::format("--model-option '{}': expected MODEL.KEY=VALUE, e.g. dem.seed=2", word));
    const std::string model = word.substr(0, dot), key = word.substr(dot + 1, equals - dot - 1);
    if (std::find(models.begin(), models.end(), model) == models.end())
      throw UsageError(fmt::format("--model-option '{}': model '{}' is not among the models run ({})", word, model,
                                   fmt::format("{}", fmt::join(models, ", "))));
    const auto value = parse_number(word.substr(equals + 1));
    if (!value)
      throw UsageError(fmt::format("--model-option '{}': expected a finite number after '=', got '{}'", word,
                                   word.substr(equals + 1)));
    if (!by_model[model].emplace(key, *value).second)
      throw UsageError(fmt::format("--model-option: {}.{} given twice", model, key));
  }
  return by_model;
}

std::string describe(const CaseInputs& in, const Case& c) {
  std::string concrete = in.mix_id.empty() ? std::string("rheology from flags")
                                           : fmt::format("mix {} ({})", in.mix_id, in.mix_source);
  const auto& r = c.concrete.rheology;
  if (in.mix_id.empty() && std::isnan(r.tau0_Pa)) concrete = "concrete given by its slump only";
  std::string text = std::isnan(r.tau0_Pa)
                         ? concrete + ": no rheology (kaplan needs tau0, mu, tau0_LL, mu_LL)"
                         : fmt::format("{}: tau0 = {} Pa, mu = {} Pa.s, tau0_LL = {} Pa, mu_LL = {} Pa.s",
                                       concrete, r.tau0_Pa, r.mu_Pas, r.tau0_ll_Pa, r.mu_ll_Pas);
  for (const auto& [name, mean_sd] : in.uncertain)
    text += fmt::format("; --{} {} +- {} {} (one standard deviation)", name, mean_sd.first, mean_sd.second,
                        numeric_flag(name).unit);
  if (in.rheology_sd_percent)
    text += fmt::format("; rheology and slump +- {} % (one standard deviation)", *in.rheology_sd_percent);
  if (c.concrete.slump_m) text += fmt::format(", slump {} mm", units::m_to_mm(*c.concrete.slump_m));
  if (c.concrete.density_kg_m3)
    text += fmt::format(", density {:.1f} kg/m3{}", *c.concrete.density_kg_m3,
                        in.density_from_mix ? " (Table 4 batch mass / absolute volume, assumed no air)" : "");
  if (c.concrete.layer_thickness_m)
    text += fmt::format(", e = {} mm", units::m_to_mm(*c.concrete.layer_thickness_m));
  if (c.concrete.filling_coefficient) text += fmt::format(", k = {}", *c.concrete.filling_coefficient);
  text += fmt::format("\nflow {} m3/h; ", units::m3s_to_m3h(c.operating.flow_m3_s));
  if (in.circuit_file.empty())
    text += fmt::format("one straight pipe, {} mm, {} m", units::m_to_mm(c.circuit.sections[0].diameter_m),
                        c.circuit.sections[0].length_m);
  else
    text += fmt::format("circuit {} ({} sections, {:.2f} m, rise {:.2f} m)", in.circuit_file,
                        c.circuit.sections.size(), c.circuit.total_length_m(), c.circuit.total_rise_m());
  return text;
}

}  // namespace pumpsim::cli

namespace pumpsim::cli {

void check_output_folder(const std::string& folder) {
  namespace fs = std::filesystem;
  if (folder.empty()) throw UsageError("--out: the output folder name is empty");
  std::error_code ec;
  fs::path path = fs::absolute(folder, ec);
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    throw UsageError(fmt::format("--out: '{}' exists and is not a folder", folder));
  fs::path parent = path;
  while (!fs::exists(parent, ec) && parent.has_parent_path() && parent != parent.parent_path())
    parent = parent.parent_path();
  if (!fs::is_directory(parent, ec))
    throw UsageError(fmt::format("--out: cannot make '{}': '{}' is not a folder", folder, parent.string()));
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw UsageError(fmt::format("--out: cannot make '{}': no write permission in '{}'", folder,
                                 parent.string()));
}

}  // namespace pumpsim::cli
