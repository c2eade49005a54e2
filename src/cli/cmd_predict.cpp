// pumpsim predict: the pressure of one pipeline (or one straight pipe) by one model or all.
#include <cstdio>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "src/cli/case_flags.hpp"
#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/number.hpp"

namespace pumpsim::cli {

namespace {

struct PumpCheck {
  double max_pressure_Pa = 0;
  bool enough = false;
  double horizontal_loss_Pa_per_m = 0;  // straight horizontal pipe at the circuit's first diameter
  double max_horizontal_length_m = 0;   // L_max = P_max / (dP/L), JGJ/T 10
};

PumpCheck check_pump(const PressureModel& model, const Case& c, const PressureBreakdown& b,
                     double max_pressure_Pa) {
  PumpCheck out;
  out.max_pressure_Pa = max_pressure_Pa;
  out.enough = b.total_pressure_Pa <= max_pressure_Pa;
  Case one_metre = c;
  one_metre.circuit = Circuit::single_straight(c.circuit.sections.front().diameter_m, 1.0);
  out.horizontal_loss_Pa_per_m = model.predict(one_metre).sections.front().pressure_loss_Pa_per_m;
  out.max_horizontal_length_m = max_pressure_Pa / out.horizontal_loss_Pa_per_m;
  return out;
}

nlohmann::json to_json(const PressureBreakdown& b, const Case& c, const std::optional<PumpCheck>& pump) {
  nlohmann::json j;
  j["model"] = b.model;
  j["flow_m3_s"] = c.operating.flow_m3_s;
  j["total_pressure_Pa"] = b.total_pressure_Pa;
  j["sections"] = nlohmann::json::array();
  for (const auto& s : b.sections) {
    nlohmann::json js = {{"label", s.label},
                         {"kind", to_string(s.kind)},
                         {"length_m", s.length_m},
                         {"rise_m", s.rise_m},
                         {"friction_Pa", s.friction_Pa},
                         {"bend_Pa", s.bend_Pa},
                         {"lift_Pa", s.lift_Pa},
                         {"pressure_Pa", s.pressure_Pa},
                         {"pressure_loss_Pa_per_m", s.pressure_loss_Pa_per_m},
                         {"wall_shear_stress_Pa", s.wall_shear_stress_Pa},
                         {"velocity_m_s", s.velocity_m_s},
                         {"notes", s.notes}};
    if (!s.regime.empty()) js["regime"] = s.regime;
    j["sections"].push_back(js);
  }
  j["warnings"] = b.warnings;
  if (pump)
    j["pump"] = {{"max_pressure_Pa", pump->max_pressure_Pa},
                 {"enough", pump->enough},
                 {"horizontal_loss_Pa_per_m", pump->horizontal_loss_Pa_per_m},
                 {"max_horizontal_length_m", pump->max_horizontal_length_m}};
  return j;
}

void print_table(const PressureModel& model, const PressureBreakdown& b, const Case& c,
                 const std::optional<PumpCheck>& pump) {
  fmt::print("\nmodel {}: {}\n", model.name(), model.summary());
  fmt::print("  {:<24} {:<8} {:>8} {:>7} {:>10} {:>9} {:>8} {:>8} {:>9} {:<8} {:>8} {:>6}\n",
             "section", "kind", "length", "rise", "loss", "friction", "bend", "lift", "pressure",
             "regime", "tau_w", "U");
  fmt::print("  {:<24} {:<8} {:>8} {:>7} {:>10} {:>9} {:>8} {:>8} {:>9} {:<8} {:>8} {:>6}\n", "",
             "", "m", "m", "MPa/m", "MPa", "MPa", "MPa", "MPa", "", "Pa", "m/s");
  for (const auto& s : b.sections)
    fmt::print("  {:<24} {:<8} {:>8.3f} {:>7.2f} {:>10.5f} {:>9.4f} {:>8.4f} {:>8.4f} {:>9.4f} {:<8} "
               "{:>8.1f} {:>6.3f}\n",
               s.label.substr(0, 24), to_string(s.kind), s.length_m, s.rise_m,
               units::pa_to_mpa(s.pressure_loss_Pa_per_m), units::pa_to_mpa(s.friction_Pa),
               units::pa_to_mpa(s.bend_Pa), units::pa_to_mpa(s.lift_Pa),
               units::pa_to_mpa(s.pressure_Pa), s.regime.empty() ? "-" : s.regime,
               s.wall_shear_stress_Pa, s.velocity_m_s);
  fmt::print("  total: {:.4f} MPa over {:.2f} m\n", units::pa_to_mpa(b.total_pressure_Pa),
             c.circuit.total_length_m());
  for (const auto& w : b.warnings) fmt::print("  warning: {}\n", w);
  if (pump)
    fmt::print("  pump of {} MPa: {} (the pipeline needs {:.1f} % of it); the longest horizontal "
               "{} mm pipe it could push: {:.0f} m (L_max = P_max / {:.5f} MPa/m)\n",
               units::pa_to_mpa(pump->max_pressure_Pa), pump->enough ? "enough" : "NOT enough",
               100.0 * b.total_pressure_Pa / pump->max_pressure_Pa,
               units::m_to_mm(c.circuit.sections.front().diameter_m), pump->max_horizontal_length_m,
               units::pa_to_mpa(pump->horizontal_loss_Pa_per_m));
}

}  // namespace

int cmd_predict(const Args& args) {
  po::options_description options("options");
  add_case_flags(options, CaseFlagSet::Pipeline);
  options.add_options()("model", po::value<std::string>()->default_value("kaplan")->value_name("NAME"),
                        "model name (see `pumpsim models`), or 'all'")(
      "pump-max-mpa", po::value<std::string>()->value_name("NUM"),
      "maximum pump pressure, MPa: says whether it is enough and the longest horizontal pipe")(
      "json", "print one JSON object instead of the table (for --model all: {\"models\": [...]})")(
      "column", po::value<std::vector<std::string>>()->composing()->value_name("NAME=VALUE"),
      "an extra data column of the case, as in a measurement table (a number: a covariate; text: a grouping "
      "level), read by a corrected model's effects (covariate_linear[x], group_factor[x]); repeatable");
  add_model_option_flag(options);
  po::variables_map vm;
  if (!parse_args(
          args, options, vm, "pumpsim predict [options]",
          "Predicts the pumping pressure of a pipeline: per section the loss per metre, the friction, bend\n"
                  "and lift terms, the pressure, the regime (kaplan), the wall shear stress and the mean velocity;\n"
                  "then the total. The concrete is a mix of the data (--mix) or given by its rheology (--tau0-pa\n"
                  "--mu-pas --tau0-ll-pa --mu-ll-pas, and --slump-mm for jgj); flags given with --mix override the\n"
                  "mix's values. The pipe is a circuit table (--circuit) or one straight horizontal pipe\n"
                  "(--diameter-mm, --length-m). Exit codes: 0 done, 1 run failed, 2 bad command line, 3 bad input\n"
                  "file (nothing written).",
          "  pumpsim predict --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 50\n"
          "  pumpsim predict --mix B1 --flow-m3h 15 --circuit data/circuits/pumping_test.csv "
          "--model all --pump-max-mpa 7\n"
          "  pumpsim predict --tau0-pa 28 --mu-pas 20.1 --tau0-ll-pa 12.2 --mu-ll-pas 2.2 "
          "--flow-m3h 20 --diameter-mm 125 --e-mm 1 --json\n"
          "  pumpsim predict --model out/diag/corrected_model.json --mix B1 --flow-m3h 15 --diameter-mm 100 "
          "--column fines_pct=4 --column pipe_line=L2"))
    return kExitOk;
  const CaseInputs inputs = case_inputs_from(vm, CaseFlagSet::Pipeline);
  Case c = make_case(inputs);
  if (vm.count("column"))
    for (const auto& spec : vm["column"].as<std::vector<std::string>>()) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
        throw UsageError(fmt::format("--column expects NAME=VALUE (e.g. fines_pct=4 or pipe_line=L2), got '{}'", spec));
      const std::string name = spec.substr(0, eq), value = spec.substr(eq + 1);
      if (const auto number = parse_number(value)) c.covariates[name] = *number;
      else c.labels[name] = value;
    }
  const auto pump_max_Pa = optional_quantity(vm, "pump-max-mpa", "MPa", 0.01, 1000);
  const ModelOptions model_options = model_options_from(vm);
  const std::string model_flag = vm["model"].as<std::string>();
  const std::vector<std::string> names =
      model_flag == "all" ? ModelRegistry::global().names_in_all() : std::vector<std::string>{model_flag};
  auto options_by_model = model_options_by_model(vm, names);

  // Predict everything before printing anything.
  struct Result {
    std::unique_ptr<PressureModel> model;
    PressureBreakdown breakdown;
    std::optional<PumpCheck> pump;
  };
  std::vector<Result> results;
  for (const auto& name : names) {
    Result r;
    ModelOptions combined = model_options;
    combined.insert(options_by_model[name].begin(), options_by_model[name].end());
    r.model = ModelRegistry::global().make(name, combined);
    r.breakdown = r.model->predict(c);
    if (pump_max_Pa) r.pump = check_pump(*r.model, c, r.breakdown, units::mpa_to_pa(*pump_max_Pa));
    results.push_back(std::move(r));
  }
  if (vm.count("json")) {
    if (results.size() == 1) {
      fmt::print("{}\n", to_json(results[0].breakdown, c, results[0].pump).dump(2));
    } else {
      nlohmann::json all = {{"models", nlohmann::json::array()}};
      for (const auto& r : results) all["models"].push_back(to_json(r.breakdown, c, r.pump));
      fmt::print("{}\n", all.dump(2));
    }
    return kExitOk;
  }
  fmt::print("{}\n", describe(inputs, c));
  for (const auto& r : results) print_table(*r.model, r.breakdown, c, r.pump);
  return kExitOk;
}

}  // namespace pumpsim::cli
