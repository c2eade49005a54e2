// pumpsim sweep: every model's loss per metre of straight pipe over a range of one input.
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "src/cli/case_flags.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/cli/dem_gate.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/number.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::cli {

int cmd_sweep(const Args& args) {
  po::options_description options("options");
  add_case_flags(options, CaseFlagSet::LossPerMetre);
  options.add_options()("vary", po::value<std::string>()->value_name("INPUT"),
                        "the input to vary: flow-m3h, diameter-mm, e-mm, k, tau0-pa, tau0-ll-pa, "
                        "mu-pas, mu-ll-pas, slump-mm")(
      "from", po::value<std::string>()->value_name("NUM"), "first value, in the input's unit")(
      "to", po::value<std::string>()->value_name("NUM"), "last value, in the input's unit")(
      "steps", po::value<std::string>()->default_value("8")->value_name("N"),
      "number of values, evenly spaced (2 to 1000)")(
      "models", po::value<std::string>()->default_value("all")->value_name("LIST"),
      "models, comma-separated, or 'all'")(
      "run-dem", "let the dem model start DEM runs (minutes each); without it dem uses cached or bundled results only")(
      "out", po::value<std::string>()->value_name("DIR"), "also write DIR/sweep.csv and DIR/sweep.svg/.png");
  add_model_option_flag(options);
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim sweep --vary INPUT --from A --to B [options]",
                  "Varies one numeric input over a range and prints every model's pressure loss per metre of\n"
                  "straight horizontal pipe (and kaplan's regime) at each value. The other inputs are set as for\n"
                  "`pumpsim predict` (a --mix, or rheology flags); the pipe defaults to 100 mm and the flow to 15\n"
                  "m3/h. A model option is given as --model-option MODEL.KEY=VALUE. dem starts no DEM run without\n"
                  "--run-dem (it says how many and how long). Exit codes: 0 done, 1 run failed, 2 bad command line,\n"
                  "3 bad input file (nothing written), 4 refused before running (DEM runs without --run-dem).",
                  "  pumpsim sweep --mix B1 --vary flow-m3h --from 5 --to 40 --steps 8 --models all\n"
                  "  pumpsim sweep --mix C1 --vary e-mm --from 0.2 --to 5 --steps 25 --models kaplan "
                  "--out out/sweep-e"))
    return kExitOk;
  if (!vm.count("vary") || !vm.count("from") || !vm.count("to"))
    throw UsageError("--vary, --from and --to are required");
  const NumericFlag& flag = numeric_flag(vm["vary"].as<std::string>());
  if (!flag.sweepable) throw UsageError(fmt::format("--vary: '{}' cannot be swept", flag.name));
  const double from = parse_flag_value("from", vm["from"].as<std::string>(), flag.unit, flag.min, flag.max);
  const double to = parse_flag_value("to", vm["to"].as<std::string>(), flag.unit, flag.min, flag.max);
  const double steps_value = parse_flag_value("steps", vm["steps"].as<std::string>(), "", 2, 1000);
  if (steps_value != std::floor(steps_value))
    throw UsageError(fmt::format("--steps: expected a whole number of values, got {}", steps_value));
  const int steps = static_cast<int>(steps_value);
  if (from == to) throw UsageError(fmt::format("--from and --to are both {}: nothing to sweep", from));
  if (vm.count(flag.name))
    throw UsageError(fmt::format("--{} is the input being swept (--from/--to); leave the flag out", flag.name));
  std::string out;
  if (vm.count("out")) {
    out = vm["out"].as<std::string>();
    check_output_folder(out);
  }

  CaseInputs base = case_inputs_from(vm, CaseFlagSet::LossPerMetre);
  if (!base.diameter_m) base.diameter_m = units::mm_to_m(100.0);
  if (!(base.flow_m3_s > 0)) base.flow_m3_s = units::m3h_to_m3s(15.0);
  const auto names = model_list(vm["models"].as<std::string>());
  auto options_by_model = model_options_by_model(vm, names);
  const DataTables tables = model_tables(vm, names);
  {
    std::vector<Case> cases;
    for (int i = 0; i < steps; ++i) {
      CaseInputs in = base;
      flag.set(in, from + (to - from) * i / (steps - 1));
      cases.push_back(make_case(in));
    }
    gate_dem_runs(names, options_by_model, tables, cases, vm.count("run-dem") > 0, "sweep");
  }
  std::vector<std::unique_ptr<PressureModel>> models;
  for (const auto& name : names) models.push_back(ModelRegistry::global().make(name, options_by_model[name], tables));

  // Every point of every model first; nothing is printed or written if one fails.
  std::vector<double> values;
  std::vector<std::vector<double>> loss(models.size());
  std::vector<std::vector<std::string>> regime(models.size());
  for (int i = 0; i < steps; ++i) {
    const double v = from + (to - from) * i / (steps - 1);
    values.push_back(v);
    CaseInputs in = base;
    flag.set(in, v);
    const Case c = make_case(in);
    for (size_t m = 0; m < models.size(); ++m) {
      const auto b = models[m]->predict(c);
      loss[m].push_back(b.sections.front().pressure_loss_Pa_per_m);
      regime[m].push_back(b.sections.front().regime);
    }
  }

  const std::string unit = flag.unit.empty() ? "" : " " + flag.unit;
  std::string header = fmt::format("{:>14}", flag.name);
  std::string csv = flag.name;  // the flag's name carries its unit: flow-m3h -> flow_m3h
  for (auto& ch : csv)
    if (ch == '-') ch = '_';
  for (size_t m = 0; m < models.size(); ++m) {
    header += fmt::format(" {:>12}", models[m]->name() + " MPa/m");
    csv += fmt::format(",{}_MPa_per_m", models[m]->name());
    if (models[m]->name() == "kaplan") {
      header += fmt::format(" {:>8}", "regime");
      csv += ",kaplan_regime";
    }
  }
  std::string table = fmt::format("loss per metre of straight horizontal pipe, {} from {} to {}{}\n{}\n",
                                  flag.name, from, to, unit, header);
  csv += "\n";
  for (size_t i = 0; i < values.size(); ++i) {
    table += fmt::format("{:>14.6g}", values[i]);
    csv += fmt::format("{:.6g}", values[i]);
    for (size_t m = 0; m < models.size(); ++m) {
      table += fmt::format(" {:>12.5f}", units::pa_to_mpa(loss[m][i]));
      csv += fmt::format(",{:.6g}", units::pa_to_mpa(loss[m][i]));
      if (models[m]->name() == "kaplan") {
        table += fmt::format(" {:>8}", regime[m][i]);
        csv += "," + regime[m][i];
      }
    }
    table += "\n";
    csv += "\n";
  }
  std::fputs(table.c_str(), stdout);
  if (!out.empty()) {
    OutputFolder folder(out);  // written whole or not at all; a second run into it is refused
    const std::string staged = folder.path();
    write_file_atomic(join_path(staged, "sweep.csv"), csv);
    PlotSpec spec;
    // The fixed inputs in the title: the concrete, and the pipe and flow unless they are swept.
    std::string fixed = base.mix_id.empty() ? std::string("rheology from flags") : "mix " + base.mix_id;
    if (flag.name != "diameter-mm") fixed += fmt::format(", {:g} mm pipe", units::m_to_mm(*base.diameter_m));
    if (flag.name != "flow-m3h") fixed += fmt::format(", {:g} m3/h", units::m3s_to_m3h(base.flow_m3_s));
    spec.title = fmt::format("Loss per metre of straight pipe against the {} ({})", flag.meaning, fixed);
    spec.width_px = 1150;
    spec.x_label = flag.unit.empty() ? flag.meaning : fmt::format("{}, {}", flag.meaning, flag.unit);
    spec.key_position = "outside right top";
    spec.y_label = "pressure loss per metre of straight horizontal pipe, MPa/m";
    spec.y_min = 0.0;
    const int points[] = {7, 5, 9, 11, 13, 15};
    for (size_t m = 0; m < models.size(); ++m) {
      PlotSeries s;
      s.title = models[m]->name();
      s.style = "linespoints";
      s.point_type = points[m % 6];
      for (size_t i = 0; i < values.size(); ++i) {
        // No line across a change of regime (kaplan's plug/sheared switch is a jump, not a slope).
        if (i > 0 && regime[m][i] != regime[m][i - 1]) {
          s.x.push_back(std::nan(""));
          s.y.push_back(std::nan(""));
        }
        s.x.push_back(values[i]);
        s.y.push_back(units::pa_to_mpa(loss[m][i]));
      }
      spec.series.push_back(std::move(s));
    }
    // The measured points where the bundled data hold them: the same mix in a straight horizontal pipe
    // of the same diameter, against flow.
    if (flag.name == "flow-m3h" && !base.mix_id.empty()) {
      PlotSeries measured;
      measured.title = fmt::format("measured, mix {} (data/pumping_test.csv)", base.mix_id);
      measured.point_type = 6;
      for (const auto& row : load_measurements(data_path("pumping_test.csv")))
        if (row.mix_id == base.mix_id && row.section == MeasuredSection::Horizontal &&
            std::abs(row.diameter_m - *base.diameter_m) < 1e-9) {
          measured.x.push_back(units::m3s_to_m3h(row.flow_m3_s));
          measured.y.push_back(units::pa_to_mpa(row.measured_Pa_per_m));
        }
      if (!measured.x.empty()) spec.series.push_back(std::move(measured));
    }
    const bool drawn = render_plot(spec, join_path(staged, "sweep"));
    folder.commit();
    if (drawn)
      fmt::print("wrote {}/sweep.csv and {}/sweep.svg/.png\n", out, out);
    else
      fmt::print("wrote {}/sweep.csv and {}/sweep.gp; the plot sweep.svg/.png is missing (gnuplot failed)\n", out, out);
  }
  return kExitOk;
}

}  // namespace pumpsim::cli
