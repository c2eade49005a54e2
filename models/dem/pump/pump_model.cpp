#include "models/dem/pump/pump_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "models/dem/mix/contact_parameters.hpp"
#include "models/dem/engine/limits.hpp"
#include "models/dem/engine/simulation.hpp"
#include "models/dem/pump/pipe_path.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/tables.hpp"  // find_mix

namespace pumpsim::dem {

double piston_speed_for_flow(double flow_m3_s, double diameter_m) {
  return flow_m3_s / (units::pi * 0.25 * diameter_m * diameter_m);
}

namespace {

constexpr const char* kModel = "dem";

double checked(const ModelOptions& o, const std::string& key, double fallback, double min, double max,
               bool whole = false) {
  const double v = option_or(o, key, fallback);
  if (!(v >= min && v <= max))
    throw UsageError(fmt::format("model '{}': option {} must be in [{:g}, {:g}], got {:g}", kModel, key, min, max, v));
  if (whole && v != std::floor(v))
    throw UsageError(fmt::format("model '{}': option {} must be a whole number, got {:g}", kModel, key, v));
  return v;
}

}  // namespace

std::unique_ptr<PressureModel> DemPressureModel::make(const ModelOptions& options, const DataTables& tables) {
  return make_with_cache(options, parse_dem_tables(tables), std::make_shared<DemResultCache>());
}

std::unique_ptr<DemPressureModel> DemPressureModel::make_with_cache(const ModelOptions& options,
                                                                    std::shared_ptr<const DemTables> tables,
                                                                    std::shared_ptr<const DemResultCache> cache) {
  require_known_options(kModel, options,
                        {"mp_diameter_m", "shear_modulus_scale", "seed", "threads", "end_time_s", "startup_s",
                         "plug_length_m", "cached_only", "wall_layer", "layer_thickness_m", "layer_patch_m",
                         "cap_reach_through", "bulk_yield_factor", "rayleigh_safety"});
  PumpCaseSpec base = default_pump_case();
  base.setup.tables = std::move(tables);
  DemReduction& r = base.setup.reduction;
  r.shear_modulus_scale = kHorizontalStageShearModulusScale;  // the model runs the horizontal stage only
  r.mp_diameter_m = checked(options, "mp_diameter_m", r.mp_diameter_m, 1e-3, 0.05);
  r.shear_modulus_scale = checked(options, "shear_modulus_scale", r.shear_modulus_scale, 1e-6, 1);
  r.seed = static_cast<std::uint64_t>(checked(options, "seed", static_cast<double>(r.seed), 0, 1e15, true));
  r.threads = static_cast<int>(checked(options, "threads", r.threads, 1, 256, true));
  base.startup_s = checked(options, "startup_s", base.startup_s, 0, 100);
  const PipePath& path = base.setup.tables->pipe;
  const double plug = checked(options, "plug_length_m", base.setup.plug_length_m, 0.02, path.horizontal_length_m);
  // A shorter plug keeps its front where the default plug's front is (before the bend).
  base.setup.piston_start_m = std::max(0.0, base.setup.piston_start_m + base.setup.plug_length_m - plug);
  base.setup.plug_length_m = plug;
  PipeLayerSpec& layer = base.setup.layer;
  layer.enabled = checked(options, "wall_layer", layer.enabled ? 1 : 0, 0, 1, true) > 0;
  layer.thickness_m = checked(options, "layer_thickness_m", layer.thickness_m, 1e-5, 0.05);
  layer.patch_m = checked(options, "layer_patch_m", layer.patch_m, 1e-3, 0.2);
  layer.cap_reach_through = checked(options, "cap_reach_through", layer.cap_reach_through ? 1 : 0, 0, 1, true) > 0;
  layer.bulk_yield_factor = checked(options, "bulk_yield_factor", layer.bulk_yield_factor, 0, 1000);
  base.rayleigh_safety = checked(options, "rayleigh_safety", base.rayleigh_safety, 0.01, kMaxTimeStepRayleighFraction);
  std::optional<double> end;
  if (options.count("end_time_s")) end = checked(options, "end_time_s", 0, 1e-6, 100);
  base.vtk_snapshots = 0;
  base.out_dir.clear();
  auto model = std::make_unique<DemPressureModel>(base, end, std::move(cache));
  model->cached_only_ = checked(options, "cached_only", 0, 0, 1, true) > 0;
  return model;
}

DemPressureModel::DemPressureModel(PumpCaseSpec base, std::optional<double> end_time_s,
                                   std::shared_ptr<const DemResultCache> cache)
    : base_(std::move(base)), end_time_s_(end_time_s), cache_(std::move(cache)) {}

std::string DemPressureModel::summary() const {
  return fmt::format("reduced DEM of the pump case (Hao et al. 2021, 3.4.2), horizontal stage only: "
                     "{:g} m plug, {}; results cached in {}",
                     base_.setup.plug_length_m, base_.setup.reduction.describe(), cache_->dir());
}

PumpCaseSpec DemPressureModel::case_spec(const std::string& mix_id, double piston_speed_m_s) const {
  PumpCaseSpec spec = base_;
  spec.setup.mix_id = mix_id;
  spec.setup.piston_speed_m_s = piston_speed_m_s;
  const PipePath& path = base_.setup.tables->pipe;
  // The front reaches the bend after travelling the gap between them (from the geometry).
  const double gap = path.horizontal_length_m - spec.setup.piston_start_m - spec.setup.plug_length_m;
  const double front_at_bend_s = time_to_travel_s(gap, piston_speed_m_s, spec.piston_ramp_s);
  spec.end_time_s = end_time_s_ ? *end_time_s_ : std::min(spec.startup_s + kHorizontalWindow_s, front_at_bend_s);
  if (!(*spec.end_time_s > spec.startup_s + spec.sample_interval_s))
    throw InfeasibleError(fmt::format(
        "model 'dem': the run ends at {:.3f} s, before the horizontal stage begins (start-up {:.3f} s; the front "
        "reaches the bend at {:.3f} s at {:.3f} m/s): give a later end_time_s or a shorter startup_s",
        *spec.end_time_s, spec.startup_s, front_at_bend_s, piston_speed_m_s));
  return spec;
}

PumpCaseSpec DemPressureModel::spec_for_case(const Case& c) const {
  const std::string where = fmt::format("model 'dem', case '{}'", c.id);
  if (!(c.operating.flow_m3_s > 0))
    throw UsageError(fmt::format("{}: the flow must be positive, got {} m3/s", where, c.operating.flow_m3_s));
  if (c.circuit.sections.empty()) throw UsageError(fmt::format("{}: the circuit has no sections", where));
  const DemTables& tables = *base_.setup.tables;
  const PipePath& path = tables.pipe;
  for (const auto& s : c.circuit.sections) {
    if (std::fabs(s.diameter_m - path.diameter_m) > 1e-6)
      throw InfeasibleError(fmt::format(
          "{}: section '{}' is {:g} mm; the DEM pipe is {:g} mm ({}), the only diameter the dem model predicts",
          where, s.label, units::m_to_mm(s.diameter_m), units::m_to_mm(path.diameter_m), tables.pipe_table.file));
  }
  const std::string& mix = c.concrete.mix_id;
  if (mix.empty())
    throw InfeasibleError(fmt::format(
        "{}: the dem model needs a mix of the mix table {} (its proportions make the particles); this case gives "
        "only a rheology", where, tables.mixes_table.file));
  (void)find_mix(tables.mixes, mix);  // UsageError naming the known mixes
  try {
    (void)tables.contacts(mix);
  } catch (const UsageError& e) {
    throw InfeasibleError(fmt::format("{}: mix '{}' has no contact parameters: {}", where, mix, e.what()));
  }

  const double speed = piston_speed_for_flow(c.operating.flow_m3_s, path.diameter_m);
  PumpCaseSpec spec = case_spec(mix, speed);
  spec.progress_label = fmt::format("dem {} ({} {:.3f} m/s)", c.id, mix, speed);
  return spec;
}

DemCacheKey DemPressureModel::cache_key(const Case& c) const { return dem_cache_key(spec_for_case(c)); }

std::vector<DemCacheKey> DemPressureModel::cache_keys(const Case& c) const {
  const PumpCaseSpec spec = spec_for_case(c);
  std::vector<DemCacheKey> keys = {dem_cache_key(spec)};
  bool needs_whole = false;
  for (const auto& s : c.circuit.sections) needs_whole = needs_whole || s.is_bend() || s.rise_m != 0;
  if (needs_whole) keys.push_back(dem_cache_key(whole_case_spec(spec.setup.mix_id, spec.setup.piston_speed_m_s)));
  return keys;
}

PumpCaseSpec DemPressureModel::whole_case_spec(const std::string& mix_id, double piston_speed_m_s) const {
  PumpCaseSpec spec = base_;
  spec.setup.mix_id = mix_id;
  spec.setup.piston_speed_m_s = piston_speed_m_s;
  spec.end_time_s.reset();  // tail out of the bend plus the vertical run
  spec.progress_label = fmt::format("dem whole case ({} {:.3f} m/s)", mix_id, piston_speed_m_s);
  return spec;
}

DemResultCache::Outcome DemPressureModel::run_or_cached(const PumpCaseSpec& spec, const std::string& where) const {
  const DemCacheKey key = dem_cache_key(spec);
  const std::string& mix = spec.setup.mix_id;
  const double speed = spec.setup.piston_speed_m_s;
  if (cached_only_ && !cache_->find(key).hit)
    throw InfeasibleError(fmt::format(
        "{}: no cached or bundled DEM result for mix {} at {:.4f} m/s with this reduction{} (cached_only=1: not "
        "run; {} and {} hold none for it, so the data or the reduction changed since they were made): run "
        "scripts/dem_pump_batch.sh (minutes per row), or leave dem out of the models compared",
        where, mix, speed, spec.end_time_s ? "" : " (the whole case, for the circuit's bends and rise)", cache_->dir(),
        cache_->bundled_dir().empty() ? "no bundled folder" : cache_->bundled_dir()));
  return cache_->get_or_compute(key, [&spec, &where] {
    const auto run = [](const PumpCaseSpec& run_spec) {
      const PumpResult r = run_pump_case(run_spec);
      if (!(r.stages.samples[0] > 0))
        throw std::runtime_error(fmt::format(
            "model 'dem': the run of mix {} at {:.3f} m/s ended at {:.3f} s without a horizontal-stage sample "
            "(the front reached the bend during the start-up?)", run_spec.setup.mix_id,
            run_spec.setup.piston_speed_m_s, r.samples.empty() ? 0.0 : r.samples.back().time_s));
      return pump_summary_json(run_spec, r);
    };
    try {
      return run(spec);
    } catch (const InstabilityError& e) {
      // The overlap guard stops a soft plug at its break-out peak: one retry at the stiffer modulus
      // (kRetryShearModulusScale), recorded in the result.
      if (spec.setup.reduction.shear_modulus_scale >= kRetryShearModulusScale) throw;
      PumpCaseSpec stiffer = spec;
      stiffer.setup.reduction.shear_modulus_scale = kRetryShearModulusScale;
      const std::string first = e.what();
      const std::string first_line = first.substr(0, first.find('\n'));
      std::fprintf(stderr, "%s: %s\n%s: retrying once at shear-modulus scale %g (the dem model's rule)\n",
                   where.c_str(), first_line.c_str(), where.c_str(), kRetryShearModulusScale);
      nlohmann::json j = nlohmann::json::parse(run(stiffer));
      j["retried_at_stiffer_modulus"] = {{"first_reduction", spec.setup.reduction.describe()},
                                         {"first_run_stopped", first_line}};
      return j.dump();
    }
  });
}

namespace {
// A stage mean of a whole-case summary (Pa); refuses a stage the run did not reach.
double stage_mean_Pa(const CachedDemResult& r, const char* stage, const std::string& where) {
  const auto& st = r.summary.at("stage_mean_pressure_MPa");
  if (!st.contains(stage) || !st[stage].is_number())
    throw InfeasibleError(fmt::format("{}: the whole DEM case ({}) has no {} stage: its bend and rise cannot be "
                                      "taken from it", where, r.path, stage));
  return units::mpa_to_pa(st[stage].get<double>());
}
}  // namespace

PressureBreakdown DemPressureModel::predict(const Case& c) const {
  const std::string where = fmt::format("model 'dem', case '{}'", c.id);
  const PumpCaseSpec spec = spec_for_case(c);
  const std::string& mix = spec.setup.mix_id;
  const double speed = spec.setup.piston_speed_m_s;
  const DemResultCache::Outcome got = run_or_cached(spec, where);
  PressureBreakdown out;
  out.model = name();
  if (!got.problem.empty()) {
    out.warnings.push_back(got.problem);
    std::fprintf(stderr, "%s: %s\n", where.c_str(), got.problem.c_str());
  }
  // Bends and rise from the whole case, when the circuit has them.
  bool needs_whole = false;
  for (const auto& s : c.circuit.sections) needs_whole = needs_whole || s.is_bend() || s.rise_m != 0;
  double bend_Pa_per_rad = 0, rise_Pa_per_m = 0;
  std::string whole_note;
  if (needs_whole) {
    const DemResultCache::Outcome whole = run_or_cached(whole_case_spec(mix, speed), where);
    if (!whole.problem.empty()) out.warnings.push_back(whole.problem);
    const double h = stage_mean_Pa(whole.result, "horizontal", where), b = stage_mean_Pa(whole.result, "bend", where),
                 v = stage_mean_Pa(whole.result, "vertical", where);
    bend_Pa_per_rad = (b - h) / (0.5 * units::pi);
    rise_Pa_per_m = (v - h) / spec.setup.plug_length_m;
    whole_note = fmt::format("whole case: horizontal {:.4f}, bend {:.4f}, vertical {:.4f} MPa; {} {}",
                             units::pa_to_mpa(h), units::pa_to_mpa(b), units::pa_to_mpa(v),
                             whole.hit ? "cached" : "computed, cached as", whole.result.path);
  }
  const double loss = got.result.horizontal_loss_Pa_per_m;
  for (const auto& s : c.circuit.sections) {
    SectionResult r;
    r.kind = s.kind;
    r.label = s.label;
    r.length_m = s.length_m;
    r.rise_m = s.rise_m;
    r.friction_Pa = loss * s.length_m;
    if (s.is_bend()) r.bend_Pa = bend_Pa_per_rad * s.bend_angle_rad;
    r.lift_Pa = rise_Pa_per_m * s.rise_m;
    r.velocity_m_s = speed;
    r.wall_shear_stress_Pa = 0.5 * s.radius_m() * loss;  // force balance on a straight plug
    const auto& summary = got.result.summary;
    const bool retried = summary.contains("retried_at_stiffer_modulus");
    const std::string reduction = summary.value("reduction", spec.setup.reduction.describe());
    r.notes.push_back(fmt::format("dem: horizontal stage of a {:g} m plug at {:.4f} m/s, {}{}, end {:.3f} s; {} {}",
                                  spec.setup.plug_length_m, speed, reduction,
                                  retried ? " (retried: the requested modulus broke the overlap guard)" : "",
                                  *spec.end_time_s, got.hit ? "cached" : "computed, cached as", got.result.path));
    if (s.is_bend())
      r.notes.push_back(fmt::format("dem: bend excess {:.4g} MPa per 90 deg from the whole case's bend stage (its bend: "
                                    "radius 0.35 m; this one {:g} m is not resolved); {}",
                                    units::pa_to_mpa(bend_Pa_per_rad * 0.5 * units::pi), s.bend_radius_m, whole_note));
    if (s.rise_m != 0)
      r.notes.push_back(fmt::format("dem: rise {:.4g} MPa/m from the whole case's vertical stage over the plug length{}; {}",
                                    units::pa_to_mpa(rise_Pa_per_m),
                                    c.concrete.density_kg_m3
                                        ? fmt::format(" (rho g of the concrete: {:.4g} MPa/m)",
                                                      units::pa_to_mpa(*c.concrete.density_kg_m3 * 9.81))
                                        : std::string(),
                                    whole_note));
    out.sections.push_back(std::move(r));
  }
  out.finalize();
  return out;
}

}  // namespace pumpsim::dem
