// pumpsim validate: every model on every measured row, side by side with the measured values and
// the paper's reference predictions; writes report.md/csv/json and plots.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "src/cli/case_flags.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/cli/dem_gate.hpp"
#include "src/io/output.hpp"
#include "src/core/errors.hpp"
#include "src/io/tables.hpp"
#include "validation/report.hpp"

namespace pumpsim::cli {

int cmd_validate(const Args& args) {
  po::options_description options("options");
  options.add_options()("data", po::value<std::string>()->value_name("FILE"),
                        "measurement table (default: the bundled data/pumping_test.csv)")(
      "references", po::value<std::string>()->value_name("FILE"),
      "reference predictions shown beside the models (default: data/reference_predictions.csv "
      "with the bundled data file, none with other data; 'none' to leave them out)")(
      "mixes", po::value<std::string>()->value_name("FILE"),
      "mix table giving vertical rows without density_kg_m3 their mix's density, and the dem model its mixes "
      "(default: the bundled data/mixes.csv with the bundled data file, none with other data; dem: the bundled)")(
      "materials", po::value<std::string>()->value_name("FILE"),
      "material table for those densities and the dem model (default: the bundled data/materials.csv)")(
      "models", po::value<std::string>()->default_value("all")->value_name("LIST"),
      "models, comma-separated, or 'all' (every registered model but dem, whose rows are DEM runs: name it, "
      "e.g. kaplan,jgj,dem)")(
      "slump-table", po::value<std::string>()->value_name("FILE"),
      "slump comparison table of `pumpsim dem slump` shown in a section \"Slump test (DEM)\" (default: the "
      "bundled data/dem/slump_table.csv with the bundled data file, none with other data; 'none' to leave it out)")(
      "run-dem", "let the dem model start DEM runs for rows without a cached or bundled result (minutes each)")(
      "out", po::value<std::string>()->value_name("DIR"), "output folder (required)");
  add_model_option_flag(options);
  add_contact_table_option(options);
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim validate --out DIR [options]",
                  "Runs every model on every measured row and writes DIR/report.md (per-row table, per-model MAPE,\n"
                  "bias, RMSE and largest error, the Table 7 reconciliation), report.csv, report.json, a parity\n"
                  "plot (parity.svg/.png) and loss against flow per mix (loss_vs_flow_<mix>.svg/.png), and a section\n"
                  "\"Slump test (DEM)\" from a slump table (--slump-table; the bundled data/dem/slump_table.csv). The paper's\n"
                  "own Table 7 rows are shown as references, labelled as the paper's numbers. Every input is\n"
                  "checked and every prediction made before anything is written: on a bad input the command exits\n"
                  "non-zero and writes nothing; a row a model refuses (no slump for jgj) is reported as refused for that\n"
                  "model. dem starts no DEM run without --run-dem. Exit codes: 0 done, 1 run failed, 2 bad command line,\n"
                  "3 bad input file (nothing written), 4 refused before running (DEM runs without --run-dem).",
                  "  pumpsim validate --out out/report\n"
                  "  pumpsim validate --data mydata.csv --models kaplan --out out/mine\n"
                  "  pumpsim validate --models kaplan,jgj --references none --out out/models-only\n"
                  "  pumpsim validate --models kaplan,jgj,dem --model-option dem.seed=2 --out out/report-dem-seed2"))
    return kExitOk;
  if (!vm.count("out")) throw UsageError("--out DIR is required (the folder the report goes to)");
  const std::string out = vm["out"].as<std::string>();
  check_output_folder(out);

  const std::string bundled_data = data_path("pumping_test.csv");
  const std::string data_file = vm.count("data") ? vm["data"].as<std::string>() : bundled_data;
  std::error_code same_error;
  const bool bundled = std::filesystem::equivalent(data_file, bundled_data, same_error);
  std::string references_file = bundled ? data_path("reference_predictions.csv") : std::string();
  if (vm.count("references"))
    references_file = vm["references"].as<std::string>() == "none" ? std::string()
                                                                      : vm["references"].as<std::string>();

  const std::vector<std::string> names = model_list(vm["models"].as<std::string>());
  auto options_by_model = model_options_by_model(vm, names);
  const DataTables tables = model_tables(vm, names);
  if (std::find(names.begin(), names.end(), "dem") != names.end()) {
    std::vector<Case> cases;
    for (const auto& row : load_measurements(data_file)) cases.push_back(row.to_case());
    gate_dem_runs(names, options_by_model, tables, cases, vm.count("run-dem") > 0, "validate");
  }
  std::vector<std::unique_ptr<PressureModel>> models;
  std::vector<const PressureModel*> pointers;
  for (const auto& name : names) {
    models.push_back(ModelRegistry::global().make(name, options_by_model[name], tables));
    pointers.push_back(models.back().get());
  }
  auto rows = load_measurements(data_file);
  const auto references =
      references_file.empty() ? std::vector<ReferencePrediction>{} : load_reference_predictions(references_file);
  const std::string mixes_file =
      vm.count("mixes") ? vm["mixes"].as<std::string>() : bundled ? data_path("mixes.csv") : std::string();
  if (mixes_file.empty() && vm.count("materials"))
    throw UsageError("--materials is for the densities of a mix table: give --mixes FILE with it");
  const bool needs_density = std::any_of(rows.begin(), rows.end(), [](const MeasuredCase& row) {
    return row.section == MeasuredSection::Vertical && !row.density_kg_m3;
  });
  std::string density_note;
  if (!mixes_file.empty() && needs_density) {  // the tables are read only when a row needs them
    const std::string materials_file =
        vm.count("materials") ? vm["materials"].as<std::string>() : data_path("materials.csv");
    density_note = fill_densities_from_mixes(rows, load_mixes(mixes_file), mixes_file,
                                             load_materials(materials_file), materials_file);
  }

  // The bundled table is shown when it is there (a data folder of one's own may not have it).
  const std::string bundled_slump = data_path("dem/slump_table.csv");
  std::string slump_file = bundled && std::filesystem::exists(bundled_slump) ? bundled_slump : std::string();
  if (vm.count("slump-table"))
    slump_file = vm["slump-table"].as<std::string>() == "none" ? std::string() : vm["slump-table"].as<std::string>();
  std::optional<SlumpSection> slump;
  if (!slump_file.empty()) slump = load_slump_section(slump_file);  // checked before anything is written

  ValidationReport report = build_validation_report(
      data_file, std::move(rows), references_file, references, pointers,
      [](const std::string& line) { std::fprintf(stderr, "validate: %s\n", line.c_str()); });
  if (!density_note.empty()) report.notes.insert(report.notes.begin(), density_note);
  std::string command = "pumpsim validate";
  for (const auto& a : args) command += " " + a;
  report.command = command;
  report.slump = slump;

  OutputFolder folder(out);  // written whole or not at all; a second run into it is refused
  const auto written = write_validation_report(report, folder.path());
  folder.commit();
  size_t width = 9;
  for (const auto* group : {&report.models, &report.references})
    for (const auto& c : *group) width = std::max(width, c.name.size() + (c.reference ? 8 : 0));
  fmt::print("{:<{}} {:>4} {:>9} {:>9} {:>11} {:>10}\n", "predictor", width, "n", "MAPE %", "bias %",
             "RMSE MPa/m", "largest %");
  for (const auto* group : {&report.models, &report.references})
    for (const auto& c : *group)
      fmt::print("{:<{}} {:>4} {:>9.2f} {:>+9.2f} {:>11.4f} {:>10.1f}\n",
                 c.reference ? c.name + " (paper)" : c.name, width, c.metrics.n, c.metrics.mape_percent,
                 c.metrics.bias_percent, c.metrics.rmse * 1e-6, c.metrics.max_abs_percent);
  if (report.table7 && report.table7->fitted_layer_thickness_m)
    fmt::print("Table 7: the calculated row is the plug form of eq. (13) with e = {:.3f} mm\n",
               *report.table7->fitted_layer_thickness_m * 1e3);
  if (report.slump)
    for (const auto& e : report.slump->errors)
      fmt::print("slump test (DEM), {}: pumpsim MAPE {:.2f} % over {} mixes, the paper's {:.2f} % ({})\n", e.quantity,
                 e.pumpsim_mape_percent, e.n, e.paper_mape_percent, report.slump->file);
  fmt::print("wrote {} files to {} (start with {}/report.md)\n", written.size(), out, out);
  return kExitOk;
}

}  // namespace pumpsim::cli
