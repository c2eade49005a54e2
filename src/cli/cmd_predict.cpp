// pumpsim predict: the pressure of one pipeline (or one straight pipe) by one model or several,
// each with its band, the domain of a corrected model, the pump's reach and the feasibility checks;
// several models end with a side-by-side summary and a recommendation (docs/estimates.md).
#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "src/cli/case_flags.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/cli/dem_gate.hpp"
#include "src/core/errors.hpp"
#include "src/core/feasibility.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"
#include "src/io/tables.hpp"
#include "validation/band.hpp"
#include "validation/diagnose/corrected_model.hpp"
#include "src/io/number.hpp"

namespace pumpsim::cli {

namespace {

using Json = nlohmann::ordered_json;

// The pump's reach: after the circuit itself, the longest extra horizontal pipe of the circuit's
// main diameter the pump could still push, and the total length at that diameter alone.
struct Reach {
  double max_pressure_Pa = 0;
  bool enough = false;
  double main_diameter_m = 0;
  double horizontal_loss_Pa_per_m = 0;  // straight horizontal pipe at the main diameter
  double extra_length_m = 0;            // (P_max - total) / (dP/L), 0 when the pump is not enough
  double circuit_length_at_main_m = 0;  // the circuit's own length at the main diameter
  double total_length_at_main_m = 0;    // the two together
};

Reach reach_of(const PressureModel& model, const Case& c, const PressureBreakdown& b, double max_pressure_Pa) {
  Reach r;
  r.max_pressure_Pa = max_pressure_Pa;
  r.enough = b.total_pressure_Pa <= max_pressure_Pa;
  r.main_diameter_m = main_diameter_m(c.circuit);
  Case one_metre = c;
  one_metre.circuit = Circuit::single_straight(r.main_diameter_m, 1.0);
  r.horizontal_loss_Pa_per_m = model.predict(one_metre).sections.front().pressure_loss_Pa_per_m;
  r.extra_length_m = r.enough ? (max_pressure_Pa - b.total_pressure_Pa) / r.horizontal_loss_Pa_per_m : 0.0;
  for (const auto& s : c.circuit.sections)
    if (std::abs(s.diameter_m - r.main_diameter_m) < 1e-9) r.circuit_length_at_main_m += s.length_m;
  r.total_length_at_main_m = r.circuit_length_at_main_m + r.extra_length_m;
  return r;
}

// One model's estimate for the case.
struct Estimate {
  std::string name;
  std::unique_ptr<PressureModel> model;
  std::optional<PressureBreakdown> breakdown;
  std::string refused;  // why the model could not run this case
  std::optional<ResidualModel> residual;
  std::optional<Band> band;
  std::vector<std::string> band_notes;
  std::vector<DomainViolation> violations;
  bool has_domain = false;
  std::optional<Reach> reach;
  std::optional<feasibility::Check> pump_check;
  std::vector<std::string> warnings;
};

// (b): draws of a corrected model's parameters from the normal of its fit coordinates.
std::function<std::unique_ptr<PressureModel>(std::mt19937_64&)> parameter_draws(const PressureModel& model) {
  const CorrectedModelInfo* info = corrected_model_info(model);
  if (!info || info->covariance.empty() || info->parameters.empty()) return nullptr;
  const auto p = static_cast<Eigen::Index>(info->parameters.size());
  Eigen::MatrixXd cov(p, p);
  for (Eigen::Index a = 0; a < p; ++a)
    for (Eigen::Index b = 0; b < p; ++b) cov(a, b) = info->covariance[static_cast<std::size_t>(a * p + b)];
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success) return nullptr;
  const Eigen::MatrixXd L = llt.matrixL();
  return [&model, info, L, p](std::mt19937_64& rng) {
    std::normal_distribution<double> normal;
    Eigen::VectorXd z(p);
    for (Eigen::Index i = 0; i < p; ++i) z(i) = normal(rng);
    const Eigen::VectorXd dz = L * z;
    std::vector<double> values;
    for (Eigen::Index i = 0; i < p; ++i)
      values.push_back(from_fit_coordinate(info->parameters[static_cast<std::size_t>(i)],
                                           info->coordinates[static_cast<std::size_t>(i)] + dz(i)));
    return with_parameter_values(model, values, ModelRegistry::global());
  };
}

double mpa(double pa) { return units::pa_to_mpa(pa); }

std::string band_method(const ResidualModel& r) {
  return fmt::format("log-normal prediction interval of log(measured / predicted) over {} rows of {}: mean {:+.3f}, "
                     "sd {:.3f}; a new case's ratio m + s sqrt(1 + 1/n) t(n - 1) (the small-sample correction)",
                     r.n, r.source, r.mean_log_ratio, r.sd_log_ratio);
}

Json percentiles_json(const Percentiles& p) { return {{"p5", p.p5}, {"p50", p.p50}, {"p95", p.p95}}; }

Json estimate_json(const Estimate& e, const Case& c, const std::vector<feasibility::Check>& checks) {
  Json j;
  j["model"] = e.name;
  j["flow_m3_s"] = c.operating.flow_m3_s;
  if (!e.breakdown) {
    j["refused"] = e.refused;
    return j;
  }
  const PressureBreakdown& b = *e.breakdown;
  j["total_pressure_Pa"] = b.total_pressure_Pa;
  j["sections"] = Json::array();
  for (const auto& s : b.sections) {
    Json js = {{"label", s.label},
               {"kind", to_string(s.kind)},
               {"length_m", s.length_m},
               {"rise_m", s.rise_m},
               {"friction_Pa", s.friction_Pa},
               {"friction_loss_Pa_per_m", s.friction_loss_Pa_per_m()},
               {"bend_Pa", s.bend_Pa},
               {"fitting_Pa", s.fitting_Pa},
               {"lift_Pa", s.lift_Pa},
               {"pressure_Pa", s.pressure_Pa},
               {"pressure_loss_Pa_per_m", s.pressure_loss_Pa_per_m},
               {"wall_shear_stress_Pa", s.wall_shear_stress_Pa},
               {"velocity_m_s", s.velocity_m_s},
               {"notes", s.notes}};
    if (!s.regime.empty()) js["regime"] = s.regime;
    j["sections"].push_back(js);
  }
  j["warnings"] = e.warnings;
  if (e.band) {
    Json band;
    band["total_Pa"] = percentiles_json(e.band->total_Pa);
    if (e.reach) {
      const double m = e.reach->max_pressure_Pa / 100.0;
      band["pump_share_percent"] = {{"p5", e.band->total_Pa.p5 / m},
                                    {"p50", e.band->total_Pa.p50 / m},
                                    {"p95", e.band->total_Pa.p95 / m}};
    }
    Json sources = Json::object();
    for (const auto& [name, p] : e.band->by_source) {
      Json s = {{"total_Pa", percentiles_json(p)}};
      if (name == kSourceModelError && e.residual) s["method"] = band_method(*e.residual);
      if (name == kSourceParameters) s["method"] = "normal in the fit coordinates with the fit's covariance (corrected_model.json)";
      if (name == kSourceInputs) s["method"] = "normal draws of the inputs given with +- (one standard deviation)";
      sources[name] = s;
    }
    band["sources"] = sources;
    band["samples"] = e.band->samples;
    band["seed"] = e.band->seed;
    band["notes"] = e.band_notes;
    j["band"] = band;
  } else {
    j["band"] = nullptr;
    j["band_notes"] = e.band_notes;
  }
  if (e.residual)
    j["validation"] = {{"data", e.residual->source}, {"rows", e.residual->n},
                       {"mape_percent", e.residual->mape_percent}, {"bias_percent", e.residual->bias_percent}};
  if (e.has_domain || !e.violations.empty()) {
    Json v = Json::array();
    for (const auto& d : e.violations)
      v.push_back({{"input", d.input}, {"value", d.value}, {"min", d.range.min}, {"max", d.range.max},
                   {"unit", d.range.unit}, {"message", d.message}});
    j["domain_violations"] = v;
  }
  if (e.reach) {
    const Reach& r = *e.reach;
    j["pump"] = {{"max_pressure_Pa", r.max_pressure_Pa},
                 {"enough", r.enough},
                 {"main_diameter_m", r.main_diameter_m},
                 {"horizontal_loss_Pa_per_m", r.horizontal_loss_Pa_per_m},
                 {"extra_horizontal_length_m", r.extra_length_m},
                 {"circuit_length_at_main_diameter_m", r.circuit_length_at_main_m},
                 {"total_length_at_main_diameter_m", r.total_length_at_main_m}};
    if (e.band) {
      j["pump"]["enough_at_band_p50"] = e.band->total_Pa.p50 <= r.max_pressure_Pa;
      j["pump"]["enough_at_band_p95"] = e.band->total_Pa.p95 <= r.max_pressure_Pa;
    }
  }
  Json cj = Json::array();
  for (const auto& ch : checks) cj.push_back({{"name", ch.name}, {"passed", ch.passed}, {"message", ch.message}, {"rule", ch.rule}});
  if (e.pump_check)
    cj.push_back({{"name", e.pump_check->name}, {"passed", e.pump_check->passed}, {"message", e.pump_check->message},
                  {"rule", e.pump_check->rule}});
  j["checks"] = cj;
  return j;
}

void print_estimate(const Estimate& e, const Case& c) {
  fmt::print("\nmodel {}: {}\n", e.name, e.model->summary());
  if (!e.breakdown) {
    fmt::print("  refused: {}\n", e.refused);
    return;
  }
  const PressureBreakdown& b = *e.breakdown;
  std::size_t width = 7;
  for (const auto& s : b.sections) width = std::max(width, s.label.size());
  const auto row = [&](const std::vector<std::string>& cells) {
    fmt::print("  {:<{}} {:<8} {:>8} {:>7} {:>10} {:>9} {:>8} {:>8} {:>8} {:>9} {:<8} {:>8} {:>6}\n", cells[0], width,
               cells[1], cells[2], cells[3], cells[4], cells[5], cells[6], cells[7], cells[8], cells[9], cells[10],
               cells[11], cells[12]);
  };
  row({"section", "kind", "length", "rise", "friction", "friction", "bend", "fitting", "lift", "pressure", "regime",
       "tau_w", "U"});
  row({"", "", "m", "m", "MPa/m", "MPa", "MPa", "MPa", "MPa", "MPa", "", "Pa", "m/s"});
  for (const auto& s : b.sections)
    row({s.label, to_string(s.kind), fmt::format("{:.3f}", s.length_m), fmt::format("{:.2f}", s.rise_m),
         fmt::format("{:.5f}", mpa(s.friction_loss_Pa_per_m())), fmt::format("{:.4f}", mpa(s.friction_Pa)),
         s.kind == SectionKind::Bend ? fmt::format("{:.4f}", mpa(s.bend_Pa)) : "-",
         s.kind != SectionKind::Bend && s.kind != SectionKind::Straight ? fmt::format("{:.4f}", mpa(s.fitting_Pa))
                                                                        : "-",
         fmt::format("{:.4f}", mpa(s.lift_Pa)), fmt::format("{:.4f}", mpa(s.pressure_Pa)),
         s.regime.empty() ? "-" : s.regime, fmt::format("{:.1f}", s.wall_shear_stress_Pa),
         fmt::format("{:.3f}", s.velocity_m_s)});
  double friction = 0, bend = 0, fitting = 0, lift = 0;
  for (const auto& s : b.sections) {
    friction += s.friction_Pa;
    bend += s.bend_Pa;
    fitting += s.fitting_Pa;
    lift += s.lift_Pa;
  }
  fmt::print("  total: {:.4f} MPa over {:.2f} m (friction {:.3f}, bends {:.3f}, fittings {:.3f}, lift {:.3f} MPa)\n",
             mpa(b.total_pressure_Pa), c.circuit.total_length_m(), mpa(friction), mpa(bend), mpa(fitting), mpa(lift));
  if (e.band) {
    const Band& band = *e.band;
    fmt::print("  band P5 / P50 / P95: {:.2f} / {:.2f} / {:.2f} MPa", mpa(band.total_Pa.p5), mpa(band.total_Pa.p50),
               mpa(band.total_Pa.p95));
    if (e.reach) {
      const double m = e.reach->max_pressure_Pa / 100.0;
      fmt::print("; pump share {:.0f} / {:.0f} / {:.0f} %", band.total_Pa.p5 / m, band.total_Pa.p50 / m,
                 band.total_Pa.p95 / m);
    }
    fmt::print(" ({} seeded draws, seed {})\n", band.samples, band.seed);
    for (const auto& [name, p] : band.by_source) {
      std::string how;
      if (name == kSourceModelError && e.residual)
        how = fmt::format("the model's error on {} rows of {} (MAPE {:.1f} %, bias {:+.1f} %): log-normal prediction "
                          "interval with the small-sample factor sqrt(1 + 1/n) and t({})",
                          e.residual->n, e.residual->source, e.residual->mape_percent, e.residual->bias_percent,
                          e.residual->n - 1);
      if (name == kSourceParameters) how = "the fitted parameters' covariance (corrected_model.json)";
      if (name == kSourceInputs) how = "the inputs given with +- (normal, one standard deviation)";
      fmt::print("    from {:<11} alone: {:.2f} / {:.2f} / {:.2f} MPa  ({})\n", name, mpa(p.p5), mpa(p.p50), mpa(p.p95),
                 how);
    }
  }
  for (const auto& n : e.band_notes) fmt::print("  band: {}\n", n);
  for (const auto& w : e.warnings) fmt::print("  warning: {}\n", w);
  if (e.reach) {
    const Reach& r = *e.reach;
    fmt::print("  pump of {} MPa: {} (the pipeline needs {:.1f} % of it)", mpa(r.max_pressure_Pa),
               r.enough ? "enough" : "NOT enough", 100.0 * b.total_pressure_Pa / r.max_pressure_Pa);
    if (r.enough)
      fmt::print("; after this circuit it could push {:.0f} m more of horizontal {:.0f} mm pipe ({:.5f} MPa/m), "
                 "{:.0f} m of {:.0f} mm pipe in all",
                 r.extra_length_m, units::m_to_mm(r.main_diameter_m), mpa(r.horizontal_loss_Pa_per_m),
                 r.total_length_at_main_m, units::m_to_mm(r.main_diameter_m));
    if (e.band)
      fmt::print("; at the band's P50 {:.2f} MPa it is {}, at its P95 {:.2f} MPa {}", mpa(e.band->total_Pa.p50),
                 e.band->total_Pa.p50 <= r.max_pressure_Pa ? "enough" : "NOT enough", mpa(e.band->total_Pa.p95),
                 e.band->total_Pa.p95 <= r.max_pressure_Pa ? "enough" : "NOT enough");
    fmt::print("\n");
  }
}

// The recommendation among the models that ran, with its reason.
struct Guidance {
  std::string recommended;  // "" when none can be
  std::string reason;
};

Guidance recommend(const std::vector<Estimate>& estimates, const std::vector<std::string>& outside_validation) {
  Guidance g;
  std::vector<std::string> out_of_domain;
  for (const auto& e : estimates) {
    if (!e.breakdown || !e.has_domain) continue;
    if (e.violations.empty()) {
      const CorrectedModelInfo* info = corrected_model_info(*e.model);
      g.recommended = e.name;
      g.reason = fmt::format("the corrected model was fitted on measured data and this case lies inside the range "
                             "of every input it was fitted on");
      if (info && info->cv_mape_percent)
        g.reason += fmt::format("; its error under cross-validation is {:.1f} %", *info->cv_mape_percent);
      return g;
    }
    std::vector<std::string> inputs;
    for (const auto& v : e.violations) inputs.push_back(v.input);
    out_of_domain.push_back(fmt::format("{} (outside its domain in {})", e.name, fmt::join(inputs, ", ")));
  }
  const Estimate* best = nullptr;
  for (const auto& e : estimates)
    if (e.breakdown && e.residual && !e.has_domain && (!best || e.residual->mape_percent < best->residual->mape_percent))
      best = &e;
  if (!best) {
    g.reason = "no model that ran has an error measured on data: none can be recommended";
    return g;
  }
  g.recommended = best->name;
  g.reason = fmt::format("the lowest error on the validation data ({}: MAPE {:.1f} %) among the base models; its "
                         "known bias there is {:+.1f} %, so quote its band (P50 {:.2f} MPa, which corrects that "
                         "bias, and P95 {:.2f} MPa), not its raw total",
                         best->residual->source, best->residual->mape_percent, best->residual->bias_percent,
                         best->band ? mpa(best->band->total_Pa.p50) : 0.0,
                         best->band ? mpa(best->band->total_Pa.p95) : 0.0);
  if (!out_of_domain.empty()) g.reason += fmt::format("; not recommended: {}", fmt::join(out_of_domain, "; "));
  if (!outside_validation.empty())
    g.reason += fmt::format(". Caution: this case lies outside the validation data ({}), so the bias correction "
                            "is carried beyond the data it was measured on; measured losses of this pump and mix, "
                            "given as --calibration-data FILE, would replace that extrapolation",
                            fmt::join(outside_validation, "; "));
  return g;
}

void print_guidance(const std::vector<Estimate>& estimates, const Guidance& g) {
  fmt::print("\nsummary (totals in MPa; bias and MAPE: the model on the validation data, predicted vs measured)\n");
  std::size_t width = 6;
  for (const auto& e : estimates) width = std::max(width, e.name.size());
  fmt::print("  {:<{}} {:>8} {:>22} {:>9} {:>8}  {}\n", "model", width, "total", "band P5 / P50 / P95", "bias %",
             "MAPE %", "status");
  for (const auto& e : estimates) {
    const std::string total = e.breakdown ? fmt::format("{:.2f}", mpa(e.breakdown->total_pressure_Pa)) : "-";
    const std::string band = e.band ? fmt::format("{:.2f} / {:.2f} / {:.2f}", mpa(e.band->total_Pa.p5),
                                                  mpa(e.band->total_Pa.p50), mpa(e.band->total_Pa.p95))
                                    : "-";
    const std::string bias = e.residual ? fmt::format("{:+.1f}", e.residual->bias_percent) : "-";
    const std::string mape = e.residual ? fmt::format("{:.1f}", e.residual->mape_percent) : "-";
    std::string status = !e.breakdown           ? "refused"
                         : !e.violations.empty() ? fmt::format("outside its domain ({} inputs)", e.violations.size())
                         : e.has_domain           ? "inside its domain"
                                                  : "ran";
    if (e.name == g.recommended) status += "; RECOMMENDED";
    fmt::print("  {:<{}} {:>8} {:>22} {:>9} {:>8}  {}\n", e.name, width, total, band, bias, mape, status);
  }
  if (g.recommended.empty())
    fmt::print("  recommendation: none: {}\n", g.reason);
  else
    fmt::print("  recommendation: {}: {}\n", g.recommended, g.reason);
}

// The circuit breakdown chart (friction, bends, fittings, lift per section) for --out DIR: the files
// written (names inside `dir`), and in `missing` the charts gnuplot did not draw (their .gp is written).
std::vector<std::string> write_breakdown_chart(const std::vector<Estimate>& estimates, const std::string& dir,
                                               std::vector<std::string>& missing) {
  std::vector<std::string> written;
  ensure_directory(dir);
  for (const auto& e : estimates) {
    if (!e.breakdown) continue;
    const PressureBreakdown& b = *e.breakdown;
    // Each component summed from the pump along the circuit, and their total: where the pressure goes.
    PlotSpec spec;
    spec.title = fmt::format("Where the pressure goes along the circuit, model {}", e.name);
    spec.x_label = "distance along the pipe from the pump, m";
    spec.y_label = "pressure spent since the pump, MPa";
    std::vector<double> x{0.0};
    std::vector<std::vector<double>> y(5, std::vector<double>{0.0});
    double at = 0;
    std::array<double, 5> sum{};
    for (const auto& s : b.sections) {
      at += s.length_m;
      sum[0] += s.friction_Pa;
      sum[1] += s.bend_Pa;
      sum[2] += s.fitting_Pa;
      sum[3] += s.lift_Pa;
      sum[4] += s.pressure_Pa;
      x.push_back(at);
      for (std::size_t k = 0; k < 5; ++k) y[k].push_back(mpa(sum[k]));
    }
    const char* titles[] = {"pipe friction", "bends", "fittings (hose, reducer, valve)", "lift (rho g h)", "total"};
    const int points[] = {7, 5, 9, 11, 13};
    for (std::size_t k = 0; k < 5; ++k) spec.series.push_back({titles[k], x, y[k], "linespoints", points[k]});
    spec.key_position = "outside right top";
    spec.width_px = 1100;
    // A corrected model's name holds its effects' data columns ("kaplan+group_factor[w/c]"): made safe.
    const std::string name = "circuit_" + safe_file_name(e.name);
    const std::string base = join_path(dir, name);
    written.push_back(name + ".gp");
    if (render_plot(spec, base))
      written.insert(written.end(), {name + ".svg", name + ".png"});
    else
      missing.push_back(name);
    // The components, as a table beside the chart.
    std::string csv = "section,kind,length_m,friction_MPa,bend_MPa,fitting_MPa,lift_MPa,pressure_MPa\n";
    for (const auto& s : b.sections)
      csv += fmt::format("\"{}\",{},{:.4f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", s.label, to_string(s.kind), s.length_m,
                         mpa(s.friction_Pa), mpa(s.bend_Pa), mpa(s.fitting_Pa), mpa(s.lift_Pa), mpa(s.pressure_Pa));
    write_file_atomic(base + ".csv", csv);
    written.push_back(name + ".csv");
  }
  return written;
}

}  // namespace

int cmd_predict(const Args& args) {
  po::options_description options("options");
  add_case_flags(options, CaseFlagSet::Pipeline);
  options.add_options()("model", po::value<std::string>()->default_value("kaplan")->value_name("NAME"),
                        "model name (see `pumpsim models`), a saved corrected model (DIR/corrected_model.json), a "
                        "comma-separated list of them, or 'all' (every model but dem)")(
      "pump-max-mpa", po::value<std::string>()->value_name("MPa"),
      "maximum pump pressure, MPa: whether it is enough, its share, and the reach (the extra horizontal pipe of the "
      "circuit's main diameter it could still push)")(
      "rheology-sd-percent", po::value<std::string>()->value_name("PERCENT"),
      "uncertainty of tau0, mu, tau0_LL, mu_LL and the slump, one standard deviation in percent of each (or give "
      "one flag as VALUE+-SD, e.g. --tau0-pa 600+-60)")(
      "calibration-data", po::value<std::string>()->value_name("FILE"),
      "measurement table whose residuals make each model's error band (default: the bundled data/pumping_test.csv)")(
      "samples", po::value<std::string>()->default_value("2000")->value_name("N"), "draws of the band (100 to 100000)")(
      "seed", po::value<std::string>()->default_value("1")->value_name("N"), "seed of the band's draws")(
      "strict-domain", "refuse (exit 4) a corrected model's prediction outside the inputs it was fitted on, instead of "
                       "warning")(
      "max-aggregate-mm", po::value<std::string>()->value_name("mm"),
      "largest coarse aggregate, mm: checked against the smallest pipe (JGJ/T 10 ratio by pumping height)")(
      "aggregate", po::value<std::string>()->default_value("crushed")->value_name("crushed|gravel"),
      "coarse aggregate shape, for the aggregate check")(
      "run-dem", "let the dem model start DEM runs (minutes each); without it dem uses cached or bundled results only")(
      "out", po::value<std::string>()->value_name("DIR"),
      "also write DIR/circuit_MODEL.svg/.png (pressure along the circuit) and .csv (its components) and DIR/predict.json")(
      "json", "print one JSON object instead of the table (several models: {\"models\": [...], \"guidance\": {...}})")(
      "column", po::value<std::vector<std::string>>()->composing()->value_name("NAME=VALUE"),
      "an extra data column of the case, as in a measurement table (a number: a covariate; text: a grouping "
      "level), read by a corrected model's effects (covariate_linear[x], group_factor[x]); repeatable");
  add_model_option_flag(options);
  po::variables_map vm;
  if (!parse_args(
          args, options, vm, "pumpsim predict [options]",
          "Predicts the pumping pressure of a pipeline: per section the friction loss per metre, the friction, bend,\n"
          "fitting (hose, reducer, valve) and lift terms, the pressure, the regime (kaplan), the wall shear stress and\n"
          "the mean velocity; then the total with its band P5 / P50 / P95 (the model's error on measured data, a\n"
          "corrected model's parameter covariance, and the inputs' +- uncertainty), the pump's share and reach, and\n"
          "the feasibility checks (aggregate size, pump share, slump range). Several models end with a side-by-side\n"
          "summary and the model pumpsim recommends. The concrete is a mix of the data (--mix), its rheology (--tau0-pa\n"
          "--mu-pas --tau0-ll-pa --mu-ll-pas), or a slump alone (--slump-mm, for jgj); flags given with --mix override\n"
          "the mix's values. The pipe is a circuit table (--circuit; kinds straight, bend, hose, reducer, valve) or one\n"
          "straight horizontal pipe (--diameter-mm, --length-m). Exit codes: 0 done, 1 run failed, 2 bad command line,\n"
          "3 bad input file (nothing written), 4 refused before running (--strict-domain outside the domain, a DEM run\n"
          "without --run-dem).",
          "  pumpsim predict --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 50\n"
          "  pumpsim predict --slump-mm 180 --density-kg-m3 2400 --flow-m3h 40 --circuit data/circuits/site_job.csv "
          "--model all --pump-max-mpa 8.5\n"
          "  pumpsim predict --tau0-pa 600+-60 --mu-pas 40 --tau0-ll-pa 60 --mu-ll-pas 4 --rheology-sd-percent 10 "
          "--flow-m3h 40 --diameter-mm 125 --length-m 100 --json\n"
          "  pumpsim predict --model out/diag/corrected_model.json --mix B1 --flow-m3h 15 --diameter-mm 100 "
          "--column fines_pct=4 --column pipe_line=L2"))
    return kExitOk;
  CaseInputs inputs = case_inputs_from(vm, CaseFlagSet::Pipeline);
  if (vm.count("rheology-sd-percent"))
    inputs.rheology_sd_percent = quantity(vm, "rheology-sd-percent", "%", 0, 50);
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
  const auto max_aggregate_mm = optional_quantity(vm, "max-aggregate-mm", "mm", 1, 200);
  const std::string aggregate_word = vm["aggregate"].as<std::string>();
  if (aggregate_word != "crushed" && aggregate_word != "gravel")
    throw UsageError(fmt::format("--aggregate: expected 'crushed' or 'gravel', got '{}'", aggregate_word));
  const double samples_value = quantity(vm, "samples", "", 100, 100000);
  const double seed_value = quantity(vm, "seed", "", 0, 1e15);
  if (samples_value != std::floor(samples_value) || seed_value != std::floor(seed_value))
    throw UsageError("--samples and --seed take whole numbers");
  const int samples = static_cast<int>(samples_value);
  const auto seed = static_cast<std::uint64_t>(seed_value);
  std::string out;
  if (vm.count("out")) {
    out = vm["out"].as<std::string>();
    check_output_folder(out);
  }
  const std::string calibration =
      vm.count("calibration-data") ? vm["calibration-data"].as<std::string>() : data_path("pumping_test.csv");
  const std::vector<MeasuredCase> calibration_rows = load_measurements(calibration);

  const ModelOptions model_options = model_options_from(vm);
  const std::vector<std::string> names = model_list(vm["model"].as<std::string>());
  auto options_by_model = model_options_by_model(vm, names);
  const DataTables tables = model_tables(vm, names);
  const bool run_dem = gate_dem_runs(names, options_by_model, tables, {c}, vm.count("run-dem") > 0, "predict");

  // Where the case leaves the validation data (what the model-error band is measured on).
  std::vector<std::string> calibration_outside;
  for (const auto& v : domain_violations(fitted_domain(calibration_rows), c))
    calibration_outside.push_back(fmt::format("{} {:.4g} {} against {:.4g} to {:.4g}", v.input, v.value, v.range.unit,
                                              v.range.min, v.range.max));

  // The case-level checks.
  std::vector<feasibility::Check> checks;
  if (max_aggregate_mm)
    checks.push_back(feasibility::aggregate_check(c.circuit, units::mm_to_m(*max_aggregate_mm),
                                                  aggregate_word == "gravel" ? feasibility::Aggregate::Gravel
                                                                             : feasibility::Aggregate::Crushed));
  if (c.concrete.slump_m) checks.push_back(feasibility::slump_check(c.circuit, *c.concrete.slump_m));

  // Predict everything before printing anything.
  std::vector<Estimate> estimates;
  for (const auto& name : names) {
    Estimate e;
    ModelOptions combined = model_options;
    combined.insert(options_by_model[name].begin(), options_by_model[name].end());
    e.model = ModelRegistry::global().make(name, combined, tables);
    e.name = e.model->name();
    try {
      e.breakdown = e.model->predict(c);
    } catch (const UsageError& error) {
      if (names.size() == 1) throw;
      e.refused = error.what();
    } catch (const InfeasibleError& error) {
      if (names.size() == 1) throw;
      e.refused = error.what();
    }
    if (const CorrectedModelInfo* info = corrected_model_info(*e.model)) {
      e.has_domain = info->domain.has_value();
      if (info->domain) e.violations = domain_violations(*info->domain, c);
      if (!e.violations.empty() && vm.count("strict-domain")) {
        std::string text;
        for (const auto& v : e.violations) text += "\n  " + v.message;
        throw InfeasibleError(fmt::format("--strict-domain: model {} is outside its domain:{}", e.name, text));
      }
    }
    if (!e.breakdown) {
      estimates.push_back(std::move(e));
      continue;
    }
    for (const auto& w : inputs.warnings) e.warnings.push_back(w);
    for (const auto& w : e.breakdown->warnings) e.warnings.push_back(w);
    for (const auto& ch : checks)
      if (!ch.passed) e.warnings.push_back(fmt::format("{} [rule: {}]", ch.message, ch.rule));
    // The band.
    BandSources sources;
    if (name == "dem") {
      e.band_notes.push_back("dem: no residual band (its validation rows are DEM runs; `pumpsim validate --models dem` "
                             "gives its error)");
    } else {
      try {
        const ResidualModel residual = residual_model(*e.model, calibration_rows);
        sources.residual = residual;
        e.residual = residual;
        if (residual.refused > 0)
          e.band_notes.push_back(fmt::format("{} rows of {} the model could not run were left out", residual.refused,
                                             calibration));
        if (!calibration_outside.empty())
          e.band_notes.push_back(fmt::format("this case lies outside the validation data ({}): the model-error band "
                                             "carries the error measured there to this case, an extrapolation",
                                             fmt::join(calibration_outside, "; ")));
      } catch (const std::exception& error) {
        e.band_notes.push_back(fmt::format("no model-error band: {}", error.what()));
      }
      if (corrected_model_info(*e.model)) {
        sources.draw_model = parameter_draws(*e.model);
        if (!sources.draw_model)
          e.band_notes.push_back("the corrected model records no parameter covariance: the band leaves it out");
        else if (sources.residual && calibration_rows.front().file == corrected_model_info(*e.model)->fitted_on)
          e.band_notes.push_back("the model error is its in-fit residual on the data it was fitted on (its error under "
                                 "cross-validation, in corrected_model.json, is the honest figure)");
      }
    }
    if (has_uncertainty(inputs))
      sources.draw_case = [&inputs, &c](std::mt19937_64& rng) {
        Case drawn = c;
        apply_inputs(drawn, draw_inputs(inputs, rng));
        return drawn;
      };
    if (sources.residual || sources.draw_model || sources.draw_case) {
      e.band = prediction_band(*e.model, c, sources, samples, seed);
      if (e.band->failed > 0)
        e.band_notes.push_back(fmt::format("{} of {} draws the model refused were left out", e.band->failed, samples));
    }
    if (pump_max_Pa) {
      e.reach = reach_of(*e.model, c, *e.breakdown, units::mpa_to_pa(*pump_max_Pa));
      e.pump_check = feasibility::pump_share_check(
          e.breakdown->total_pressure_Pa, e.band ? std::optional<double>(e.band->total_Pa.p95) : std::nullopt,
          units::mpa_to_pa(*pump_max_Pa));
      if (!e.pump_check->passed) e.warnings.push_back(fmt::format("{} [rule: {}]", e.pump_check->message, e.pump_check->rule));
    }
    estimates.push_back(std::move(e));
  }
  (void)run_dem;
  const Guidance guidance = recommend(estimates, calibration_outside);

  Json result;
  if (estimates.size() == 1) {
    result = estimate_json(estimates[0], c, checks);
  } else {
    result["models"] = Json::array();
    for (const auto& e : estimates) result["models"].push_back(estimate_json(e, c, checks));
    Json rows = Json::array();
    for (const auto& e : estimates)
      rows.push_back({{"model", e.name},
                      {"total_pressure_Pa", e.breakdown ? Json(e.breakdown->total_pressure_Pa) : Json(nullptr)},
                      {"band_total_Pa", e.band ? percentiles_json(e.band->total_Pa) : Json(nullptr)},
                      {"bias_percent", e.residual ? Json(e.residual->bias_percent) : Json(nullptr)},
                      {"mape_percent", e.residual ? Json(e.residual->mape_percent) : Json(nullptr)},
                      {"refused", e.breakdown ? Json(nullptr) : Json(e.refused)},
                      {"domain_violations", e.violations.size()}});
    result["guidance"] = {{"summary", rows},
                          {"recommended", guidance.recommended.empty() ? Json(nullptr) : Json(guidance.recommended)},
                          {"reason", guidance.reason}};
  }
  std::vector<std::string> written;
  if (!out.empty()) {
    std::vector<std::string> missing;
    OutputFolder folder(out);  // written whole or not at all; a second run into it is refused
    for (const auto& name : write_breakdown_chart(estimates, folder.path(), missing))
      written.push_back(join_path(out, name));
    write_file_atomic(join_path(folder.path(), "predict.json"), result.dump(2) + "\n");
    written.push_back(join_path(out, "predict.json"));
    folder.commit();
    for (const auto& m : missing)
      std::fprintf(stderr, "predict: the chart %s.svg/.png is missing (gnuplot failed; its script %s.gp is written)\n",
                   join_path(out, m).c_str(), join_path(out, m).c_str());
  }
  if (vm.count("json")) {
    fmt::print("{}\n", result.dump(2));
    return kExitOk;
  }
  fmt::print("{}\n", describe(inputs, c));
  for (const auto& ch : checks) fmt::print("check {}: {}: {}\n", ch.passed ? "ok" : "FAILED", ch.name, ch.message);
  for (const auto& e : estimates) print_estimate(e, c);
  if (estimates.size() > 1) print_guidance(estimates, guidance);
  for (const auto& w : written) fmt::print("wrote {}\n", w);
  return kExitOk;
}

}  // namespace pumpsim::cli
