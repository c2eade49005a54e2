// `pumpsim synth`: a synthetic measurement table from a model plus an injected effect (validation/synth).
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <memory>
#include <sstream>

#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/number.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"
#include "validation/effects/library.hpp"
#include "validation/synth.hpp"

namespace pumpsim::cli {

namespace {

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!trim(item).empty()) out.emplace_back(trim(item));
  return out;
}

std::vector<double> number_list(const po::variables_map& vm, const std::string& flag, std::string_view unit,
                                double min, double max) {
  std::vector<double> out;
  for (const auto& item : split_commas(vm[flag].as<std::string>()))
    out.push_back(parse_flag_value(flag, item, unit, min, max));
  if (out.empty()) throw UsageError(fmt::format("--{} needs at least one value", flag));
  return out;
}

// "KIND[column:target] NAME=VALUE ... [ref=X_REF]": one effect to inject, as the reports name it.
// group_factor's levels come from its parameters f[LEVEL]=VALUE, in the order given.
std::shared_ptr<const PressureModel> add_effect_spec(std::shared_ptr<const PressureModel> model, const std::string& spec,
                                                     std::string* described) {
  std::stringstream in(spec);
  std::string head, token;
  in >> head;
  const auto bad = [&](const std::string& why) {
    return UsageError(fmt::format("--add-effect expects 'KIND[COLUMN:TARGET] NAME=VALUE ...' (e.g. "
                                  "'covariate_linear[fines_pct] a=0 b=400'); {} in '{}'", why, spec));
  };
  if (head.empty()) throw bad("no effect named");
  std::string kind = head, column, target;
  if (const auto open = head.find('['); open != std::string::npos) {
    if (head.back() != ']') throw bad("a '[' without its ']'");
    kind = head.substr(0, open);
    const std::string inside = head.substr(open + 1, head.size() - open - 2);
    const auto colon = inside.find(':');
    column = inside.substr(0, colon);
    if (colon != std::string::npos) target = inside.substr(colon + 1);
  }
  std::vector<std::pair<std::string, double>> given;
  double reference = 0.0;
  while (in >> token) {
    const auto eq = token.find('=');
    const auto value = eq == std::string::npos ? std::nullopt : parse_number(token.substr(eq + 1));
    if (!value || eq == 0) throw bad(fmt::format("'{}' is not NAME=VALUE", token));
    if (token.substr(0, eq) == "ref") reference = *value;
    else given.emplace_back(token.substr(0, eq), *value);
  }
  std::vector<std::string> levels;
  if (kind == "group_factor")
    for (const auto& [name, value] : given) {
      (void)value;
      if (name.size() < 4 || name.compare(0, 2, "f[") != 0 || name.back() != ']')
        throw bad(fmt::format("group_factor takes f[LEVEL]=FACTOR, got '{}'", name));
      levels.push_back(name.substr(2, name.size() - 3));
    }
  const auto effect = make_effect(kind, column, target, reference, 1.0, levels);
  std::vector<double> values;
  std::string expected;
  for (const auto& p : effect->parameters()) {
    expected += fmt::format("{}{} ({}, {})", expected.empty() ? "" : ", ", p.name, p.meaning, p.unit);
    for (const auto& [name, value] : given)
      if (name == p.name) values.push_back(value);
  }
  if (values.size() != effect->parameters().size() || given.size() != values.size())
    throw UsageError(fmt::format("effect '{}' takes exactly: {}", effect->name(), expected));
  std::string params;
  for (const auto& [name, value] : given) params += fmt::format(" {}={:g}", name, value);
  *described += fmt::format(" + injected {}:{} ({})", effect->name(), params, effect->equation());
  return std::make_shared<EffectModel>(std::move(model), effect, values);
}

}  // namespace

int cmd_synth(const Args& args) {
  po::options_description options("options");
  options.add_options()
      ("out", po::value<std::string>(), "CSV file to write (required)")
      ("model", po::value<std::string>()->default_value("kaplan"), "base model (see `pumpsim models`)")
      ("effect", po::value<std::string>(), "effect to inject (see `pumpsim diagnose --help`); default: none")
      ("param", po::value<std::vector<std::string>>()->composing(), "effect parameter NAME=VALUE in SI (repeat for each)")
      ("covariate", po::value<std::string>(), "column read by covariate_linear / covariate_via")
      ("target", po::value<std::string>(), "model input covariate_via acts through (layer_thickness, tau0, mu, tau0_ll, mu_ll, slump)")
      ("covariate-reference", po::value<std::string>(), "x_ref of a covariate effect (default 0)")
      ("mixes", po::value<std::string>()->default_value("all"), "mix ids from data/mixes.csv, comma-separated, or all")
      ("flows-m3h", po::value<std::string>()->default_value("10,15,20,25"), "flow rates, m3/h, comma-separated")
      ("diameters-mm", po::value<std::string>()->default_value("100"), "pipe inner diameters, mm, comma-separated")
      ("replicates", po::value<std::string>(), "rows per design point (default 1)")
      ("rows", po::value<std::string>(), "cycle over the design points until this many rows (overrides --replicates)")
      ("add-effect", po::value<std::vector<std::string>>()->composing(),
       "a further effect on top, 'KIND[COLUMN:TARGET] NAME=VALUE ...' (ref=X_REF for a covariate's reference or "
       "herschel_bulkley_layer's U0 in m/s; group_factor[COLUMN] f[LEVEL]=FACTOR ...); repeatable, applied in order "
       "after --effect")
      ("random-covariate", po::value<std::vector<std::string>>()->composing(), "extra column NAME=LOW:HIGH, uniform per row (repeatable)")
      ("random-label", po::value<std::vector<std::string>>()->composing(),
       "extra text column NAME=LEVEL1,LEVEL2,... (a grouping: pipe line, pump, operator), one level drawn per row (repeatable)")
      ("blunders", po::value<std::string>(), "this many rows recorded wrongly (default 0): measured x --blunder-factor")
      ("blunder-factor", po::value<std::string>(), "the factor of a blunder (default 2.5)")
      ("noise-percent", po::value<std::string>()->default_value("2"), "relative noise sigma, %")
      ("seed", po::value<std::string>(), "random seed (default 1)");
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim synth --out FILE [--model NAME] [--effect KIND --param N=V ...] [design]",
                  "Writes a synthetic measurement table (the schema of data/README.md, loadable by every command):\n"
                  "the model, plus the injected effect, predicts each design point's loss per metre of horizontal pipe,\n"
                  "then measured = predicted x (1 + sigma N(0,1)). Mix columns (coarse_aggregate_kg_m3, binder_kg_m3,\n"
                  "water_kg_m3, sand_rate, w_c, surface_energy_J_m2; density_kg_m3 from the mix's absolute volumes) come\nfrom data/mixes.csv and data/materials.csv; random\n"
                  "covariates are columns no model or effect knows unless you inject a term in them.",
                  "  pumpsim synth --effect yield_wall_stress --param c=10 --out /tmp/wall.csv\n"
                  "  pumpsim synth --effect covariate_linear --covariate fines_pct --param a=0 --param b=400 \\\n"
                  "      --random-covariate fines_pct=0:10 --replicates 2 --out /tmp/fines.csv\n"
                  "  pumpsim synth --rows 100000 --diameters-mm 80,100,125,150 --out /tmp/big.csv\n"
                  "  pumpsim synth --effect yield_wall_stress --param c=5 --random-label pipe_line=L1,L2 \\\n"
                  "      --add-effect 'group_factor[pipe_line] f[L1]=1 f[L2]=1.3' --diameters-mm 100,125 --out /tmp/line.csv\n"
                  "  pumpsim synth --add-effect 'herschel_bulkley_layer s=1 n=0.5 ref=0.5' --out /tmp/hb.csv\n"
                  "  pumpsim synth --blunders 3 --out /tmp/blunders.csv"))
    return kExitOk;
  if (!vm.count("out")) throw UsageError("--out FILE is required");

  SynthDesign design;
  const std::vector<Mix> mixes = load_mixes(data_path("mixes.csv"));
  design.materials_file = data_path("materials.csv");
  design.materials = load_materials(design.materials_file);
  const std::string mix_text = vm["mixes"].as<std::string>();
  if (mix_text == "all") design.mixes = mixes;
  else
    for (const auto& id : split_commas(mix_text)) design.mixes.push_back(find_mix(mixes, id));
  for (double q : number_list(vm, "flows-m3h", "m3/h", 0.1, 1000)) design.flows_m3_s.push_back(units::m3h_to_m3s(q));
  for (double dmm : number_list(vm, "diameters-mm", "mm", 10, 2000)) design.diameters_m.push_back(units::mm_to_m(dmm));
  design.replicates = static_cast<int>(whole_number(vm, "replicates", 1, 1, 1000000));
  design.rows = static_cast<std::size_t>(whole_number(vm, "rows", 0, 1, 100000000));
  if (vm.count("random-covariate"))
    for (const auto& spec : vm["random-covariate"].as<std::vector<std::string>>()) {
      const auto eq = spec.find('='), colon = spec.find(':');
      const auto bad = [&] {
        return UsageError(fmt::format("--random-covariate expects NAME=LOW:HIGH (e.g. fines_pct=0:10), got '{}'", spec));
      };
      if (eq == std::string::npos || colon == std::string::npos || colon < eq || eq == 0) throw bad();
      const auto low = parse_number(spec.substr(eq + 1, colon - eq - 1));
      const auto high = parse_number(spec.substr(colon + 1));
      if (!low || !high || !(*high > *low)) throw bad();
      design.random_covariates.push_back({spec.substr(0, eq), *low, *high});
    }

  if (vm.count("random-label"))
    for (const auto& spec : vm["random-label"].as<std::vector<std::string>>()) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos || eq == 0)
        throw UsageError(fmt::format("--random-label expects NAME=LEVEL1,LEVEL2,... (e.g. pipe_line=L1,L2), got '{}'", spec));
      RandomLabel label{spec.substr(0, eq), split_commas(spec.substr(eq + 1))};
      for (const auto& level : label.levels)
        if (parse_number(level))
          throw UsageError(fmt::format("--random-label {}: level '{}' is a number; a text column needs text levels "
                                       "(a numeric column is read as a covariate)", label.name, level));
      if (label.levels.size() < 2) throw UsageError(fmt::format("--random-label {} needs at least two levels", label.name));
      design.random_labels.push_back(std::move(label));
    }

  SynthOptions o;
  o.blunders = static_cast<int>(whole_number(vm, "blunders", 0, 0, 100000000));
  if (vm.count("blunder-factor"))
    o.blunder_factor = parse_flag_value("blunder-factor", vm["blunder-factor"].as<std::string>(), "", 0.01, 100);
  o.noise_relative = parse_flag_value("noise-percent", vm["noise-percent"].as<std::string>(), "%", 0, 30) / 100.0;
  o.seed = static_cast<std::uint64_t>(whole_number(vm, "seed", 1, 0, 4294967295L));

  const std::string model_name = vm["model"].as<std::string>();
  // The bundled tables: this command's --mixes is a list of mix ids, not a file.
  std::shared_ptr<const PressureModel> model = ModelRegistry::global().make(
      model_name, {}, read_data_tables(ModelRegistry::global().tables_for({model_name})));
  o.description = fmt::format("model {}", model_name);
  if (vm.count("effect")) {
    const std::string cov = vm.count("covariate") ? vm["covariate"].as<std::string>() : "";
    const std::string target = vm.count("target") ? vm["target"].as<std::string>() : "";
    const double reference = vm.count("covariate-reference")
                                 ? parse_flag_value("covariate-reference", vm["covariate-reference"].as<std::string>(),
                                                    "", -1e12, 1e12)
                                 : 0.0;
    const auto effect = make_effect(vm["effect"].as<std::string>(), cov, target, reference);
    std::map<std::string, double> given;
    if (vm.count("param"))
      for (const auto& p : vm["param"].as<std::vector<std::string>>()) {
        const auto eq = p.find('=');
        const auto value = eq == std::string::npos ? std::nullopt : parse_number(p.substr(eq + 1));
        if (!value) throw UsageError(fmt::format("--param expects NAME=VALUE, got '{}'", p));
        given[p.substr(0, eq)] = *value;
      }
    std::vector<double> values;
    std::string expected, described;
    for (const auto& spec : effect->parameters()) {
      expected += fmt::format("{}{} ({}, {})", expected.empty() ? "" : ", ", spec.name, spec.meaning, spec.unit);
      if (!given.count(spec.name)) continue;
      values.push_back(given.at(spec.name));
      described += fmt::format(" {}={:g}", spec.name, given.at(spec.name));
    }
    if (values.size() != effect->parameters().size() || given.size() != values.size())
      throw UsageError(fmt::format("effect '{}' takes --param for exactly: {}", effect->name(), expected));
    model = std::make_shared<EffectModel>(model, effect, values);
    o.description += fmt::format(" + injected {}:{} ({})", effect->name(), described, effect->equation());
  } else {
    for (const char* flag : {"param", "covariate", "target", "covariate-reference"})
      if (vm.count(flag)) throw UsageError(fmt::format("--{} needs --effect", flag));
    if (!vm.count("add-effect")) o.description += " (no injected effect)";
  }
  if (vm.count("add-effect"))
    for (const auto& spec : vm["add-effect"].as<std::vector<std::string>>())
      model = add_effect_spec(model, spec, &o.description);
  if (o.blunders > 0) o.description += fmt::format(", {} blunder(s) x {:g}", o.blunders, o.blunder_factor);
  for (char& c : o.description)
    if (c == '"') c = '\'';
  o.description += fmt::format(", noise {:g} %, seed {}", 100 * o.noise_relative, o.seed);

  const std::string csv = synth_measurements_csv(*model, design, o);
  const std::string out = vm["out"].as<std::string>();
  write_file_atomic(out, csv);
  std::size_t lines = 0;  // data rows: lines that are neither comments nor the header
  std::stringstream text(csv);
  for (std::string l; std::getline(text, l);) lines += !l.empty() && l[0] != '#';
  fmt::print("wrote {} ({} rows): {}\n", out, lines - 1, o.description);
  return kExitOk;
}

}  // namespace pumpsim::cli
