// `pumpsim diagnose`: residual -> structure -> missing effect -> corrected model (validation/diagnose).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <memory>
#include <sstream>

#include "models/dem/cache/result_cache.hpp"
#include "models/dem/pump/pipe_path.hpp"
#include "src/core/units.hpp"
#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/cli/case_flags.hpp"
#include "src/cli/data_flags.hpp"
#include "src/io/number.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"
#include "validation/diagnose/dem_evidence.hpp"
#include "validation/diagnose/diagnose.hpp"
#include "validation/diagnose/report.hpp"
#include "validation/effects/library.hpp"

namespace pumpsim::cli {

namespace {

std::string effect_help() {
  std::string s = "effects of the library (each a physical term the model may lack):\n";
  for (const auto& e : effect_catalogue()) {
    std::string params;
    for (const auto& p : e.parameters) params += fmt::format("{}{} [{}]", params.empty() ? "" : ", ", p.name, p.unit);
    std::string equation = e.equation;
    if (e.kind == "covariate_linear") equation = "dP/dL += a + b (x - x_ref), x_ref = mean of column x";
    if (e.kind == "covariate_via")
      equation = fmt::format("t -> t s exp(b (x - x_ref)), t one of {} (for the layer: e = e0 exp(...))",
                             fmt::join(covariate_via_targets(), ", "));
    s += fmt::format("  {:<24} {}\n  {:<24}   params: {}\n", e.kind + (e.needs_target ? "[x:t]" : e.needs_covariate ? "[x]" : ""),
                     equation, "", params);
  }
  return s;
}

}  // namespace

int cmd_diagnose(const Args& args) {
  po::options_description options("options");
  options.add_options()
      ("data", po::value<std::string>(), "measurement table (CSV, schema of data/README.md); default: the bundled pumping test")
      ("model", po::value<std::string>()->default_value("kaplan"), "base model (see `pumpsim models`)")
      ("out", po::value<std::string>(), "output folder (required)")
      ("dem-summary", po::value<std::string>()->value_name("FILE"),
       "a DEM pump summary (summary.json of `pumpsim dem pump`, or a DEM cache file) quoted in \"What the DEM "
       "sees\"; default: the newest cached B1 result at 0.53 m/s, if any (`pumpsim dem cache --list`); 'none': "
       "leave it out")
      ("cv-groups", po::value<std::string>()->default_value("mix"), "cross-validation leaves out whole groups: mix | series")
      ("permutations", po::value<std::string>(), "permutations of the residual for the structure tests (default 999)")
      ("seed", po::value<std::string>(), "random seed for permutations, sampling and folds (default 1)")
      ("sample-rows", po::value<std::string>(), "larger tables are fitted and cross-validated on a random sample of this many rows (default 2000)")
      ("covariate-columns", po::value<std::string>(), "how many of the most telling columns get covariate candidates (default 3)")
      ("effects", po::value<std::string>(), "library effects to try, comma-separated (default: all)")
      ("slump-table", po::value<std::string>(),
       "also the DEM slump rows of this table (`pumpsim dem slump`, e.g. data/dem/slump_table.csv): their residual "
       "per quantity, bias, MAPE and structure against the mix columns, in a section of diagnosis.md")
      ("no-pairs", "do not try pairs of effects")
      ("max-steps", po::value<std::string>(), "forward-selection steps at most (default 4; 1: one effect, as a single search)")
      ("no-outliers", "do not name outliers nor search again without them")
      ("quiet", "no progress lines on stderr");
  po::variables_map vm;
  const std::string description =
      "Closes the loop on a measurement table: the base model's residual, its structure (against every\n"
      "numeric column and the mix / series groupings, family-wise minP permutation p-values, and a constant\n"
      "part), candidate effects from the library and terms in the most telling columns (directly, or through\n"
      "one of the model's inputs), each fitted by nonlinear least squares (GSL) and compared by\n"
      "leave-group-out cross-validated MAPE, AICc as second opinion. An effect is kept only if it beats the\n"
      "base model's per-fold errors (paired t-test, Bonferroni over the candidates). Writes DIR/diagnosis.md,\n"
      "diagnosis.json, rows.csv, residual plots, and corrected_model.json, usable as --model in predict and\n"
      "validate.\n\n" + effect_help();
  if (!parse_args(args, options, vm, "pumpsim diagnose --out DIR [--data FILE] [--model NAME] [options]", description,
                  "  pumpsim diagnose --out out/diag\n"
                  "  pumpsim diagnose --model jgj --out out/diag-jgj --cv-groups series\n"
                  "  pumpsim synth --effect yield_wall_stress --param c=10 --out /tmp/s.csv && \\\n"
                  "    pumpsim diagnose --data /tmp/s.csv --out /tmp/diag\n"
                  "  pumpsim validate --models kaplan,out/diag/corrected_model.json --out out/report2"))
    return kExitOk;
  if (!vm.count("out")) throw UsageError("--out DIR is required");
  DiagnoseOptions o;
  const std::string groups = vm["cv-groups"].as<std::string>();
  if (groups != "mix" && groups != "series")
    throw UsageError(fmt::format("--cv-groups must be 'mix' or 'series', got '{}'", groups));
  o.cv_groups = groups == "mix" ? GroupBy::Mix : GroupBy::Series;
  o.permutations = static_cast<int>(whole_number(vm, "permutations", 999, 0, 1000000));
  o.seed = static_cast<std::uint64_t>(whole_number(vm, "seed", 1, 0, 4294967295L));
  o.sample_rows = static_cast<std::size_t>(whole_number(vm, "sample-rows", 2000, 20, 10000000));
  o.covariate_columns = static_cast<int>(whole_number(vm, "covariate-columns", 3, 0, 1000));
  o.pairs = !vm.count("no-pairs");
  o.max_steps = static_cast<int>(whole_number(vm, "max-steps", 4, 1, 20));
  o.outliers = !vm.count("no-outliers");
  if (vm.count("effects")) {
    std::stringstream in(vm["effects"].as<std::string>());
    std::string item;
    while (std::getline(in, item, ',')) {
      const std::string kind(trim(item));
      if (kind.empty()) continue;
      bool known = false;
      for (const auto& e : effect_catalogue()) known = known || e.kind == kind;
      if (!known) make_effect(kind);  // throws UsageError listing the library
      o.effect_kinds.push_back(kind);
    }
  }
  if (!vm.count("quiet")) o.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };

  const std::string data = vm.count("data") ? vm["data"].as<std::string>() : data_path("pumping_test.csv");
  const std::vector<MeasuredCase> rows = load_measurements(data);
  // What the DEM sees, read before the diagnosis runs (a bad file stops it with nothing written).
  const std::string dem_flag = vm.count("dem-summary") ? vm["dem-summary"].as<std::string>() : std::string();
  std::optional<DemEvidence> dem_evidence;
  if (!dem_flag.empty() && dem_flag != "none")
    dem_evidence = load_dem_evidence(dem_flag);
  else if (dem_flag.empty())
    if (const auto cached = dem::newest_cached(dem::DemResultCache(), "B1", 0.53)) dem_evidence = load_dem_evidence(cached->path);
  // The DEM is quoted only on data that hold its pipe and its mix (a row of the DEM's mix in the
  // DEM's pipe diameter); otherwise what it sees says nothing about these rows.
  std::string dem_note;
  if (dem_evidence) {
    const double dem_diameter_m = dem_tables(vm)->pipe.diameter_m;
    const bool holds = std::any_of(rows.begin(), rows.end(), [&](const MeasuredCase& r) {
      return r.mix_id == dem_evidence->mix_id && std::fabs(r.diameter_m - dem_diameter_m) <= 1e-3 * dem_diameter_m;
    });
    if (holds) {
      match_measured_row(*dem_evidence, rows);
    } else {
      if (!dem_flag.empty())
        dem_note = fmt::format("The DEM summary {} is not quoted: the data hold no row of its mix {} in its {:g} mm pipe.",
                               dem_evidence->file, dem_evidence->mix_id, units::m_to_mm(dem_diameter_m));
      dem_evidence.reset();
    }
  }
  // Read and checked before the diagnosis runs, so that a bad table stops it with nothing written.
  const std::string slump_file = vm.count("slump-table") ? vm["slump-table"].as<std::string>() : std::string();
  const std::vector<dem::SlumpComparisonRow> slump_rows =
      slump_file.empty() ? std::vector<dem::SlumpComparisonRow>{} : dem::load_slump_comparison(slump_file);
  const std::string model_name = vm["model"].as<std::string>();
  std::shared_ptr<const PressureModel> base =
      ModelRegistry::global().make(model_name, {}, model_tables(vm, {model_name}));
  const std::string out = vm["out"].as<std::string>();
  check_output_folder(out);
  OutputFolder folder(out);  // written whole or not at all; a second run into it is refused
  Diagnosis d = diagnose(base, rows, o);
  d.dem_evidence = dem_evidence;
  if (!dem_note.empty()) d.notes.push_back(dem_note);
  if (!slump_file.empty()) d.slump = analyse_slump_residuals(slump_file, slump_rows, o.permutations, o.seed, o.alpha);
  const std::vector<std::string> written = write_diagnosis(d, folder.path());
  folder.commit();

  fmt::print("{} on {} ({} rows), CV {}\n", d.model, data, d.rows, d.cv_grouping);
  fmt::print("  before: MAPE {:.2f} %, CV MAPE {:.2f} %\n", d.before.mape_percent, d.before_cv_mape_percent);
  if (!d.outliers.empty()) {
    std::vector<std::string> ids;
    for (const auto& row : d.outliers) ids.push_back(fmt::format("{} ({:+.1f} %)", row.test_id, 100 * row.residual));
    fmt::print("  outliers ({}): {}{}\n", d.outliers.size(), fmt::join(ids, ", "),
               d.with_outliers ? fmt::format("; with every row the search keeps {}",
                                             d.with_outliers->model.effects.empty() ? std::string("no effect")
                                                                                    : d.with_outliers->model.name())
                               : std::string());
  }
  if (!d.chosen_candidate.effects.empty()) {
    fmt::print("  effect: {}\n", d.chosen_candidate.name());
    for (std::size_t i = 0; i < d.steps.size(); ++i)
      fmt::print("    step {}: + {} (CV MAPE {:.2f} % -> {:.2f} %, p = {:.3g})\n", i + 1, d.steps[i].added,
                 d.steps[i].previous_cv_mape_percent, d.steps[i].cv_mape_percent, d.steps[i].p_vs_previous);
    for (const auto& e : d.final_fit.estimates) fmt::print("    {}\n", estimate_text(e, 5));
    if (!d.ties.empty()) fmt::print("  ties in step 1 (equally good): {}\n", fmt::format("{}", fmt::join(d.ties, ", ")));
  } else {
    fmt::print("  effect: none supported (no candidate beats the base model beyond noise)\n");
  }
  fmt::print("  after:  MAPE {:.2f} %, CV MAPE {:.2f} %\n", d.after.mape_percent, d.after_cv_mape_percent);
  fmt::print("  residual after: {}\n", d.after_structure.verdict);
  if (!d.stop_reason.empty()) fmt::print("  {}\n", d.stop_reason);
  if (d.slump)
    for (const auto& q : d.slump->quantities)
      fmt::print("  slump test (DEM), {}: {} rows, bias {:+.2f} %, MAPE {:.2f} %; {}\n", q.quantity, q.mix_ids.size(),
                 q.bias_percent, q.mape_percent, q.structure.verdict.empty() ? "too few rows to test" : q.structure.verdict);
  fmt::print("wrote {} files in {} (diagnosis.md, diagnosis.json, rows.csv, corrected_model.json, plots)\n",
             written.size(), out);
  return kExitOk;
}

}  // namespace pumpsim::cli
