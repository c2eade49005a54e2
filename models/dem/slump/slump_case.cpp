#include "models/dem/slump/slump_case.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fmt/format.h>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include "models/dem/engine/limits.hpp"
#include "models/dem/output/checkpoint.hpp"
#include "models/dem/output/progress.hpp"
#include "models/dem/output/vtk.hpp"
#include "models/dem/mix/particle_classes.hpp"
#include "models/dem/mix/packing.hpp"
#include "src/core/errors.hpp"
#include "src/io/tables.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

namespace {

ElasticMaterial elastic_material(const std::string& name, const Material& m, double density_kg_m3,
                                 double shear_modulus_scale, const std::string& materials_file) {
  if (!m.shear_modulus_Pa || !m.poisson_ratio)
    throw InputError(materials_file, 0, 0,
                     fmt::format("material '{}' needs shear_modulus_GPa and poisson_ratio for the DEM", m.name));
  ElasticMaterial e;
  e.name = name;
  e.density_kg_m3 = density_kg_m3;
  e.poisson_ratio = *m.poisson_ratio;
  e.youngs_modulus_Pa = 2 * (*m.shear_modulus_Pa * shear_modulus_scale) * (1 + e.poisson_ratio);  // E = 2 G (1 + nu)
  return e;
}

// The bulk's cell (measure.hpp heap_bulk). Assumed: a quarter of the smallest sphere's diameter at
// the shared default (8 mm MP), which gives the closed forms within 1 % (tests/dem_slump). Its core
// (bulk_core_radius below) is the cone's top radius less one largest diameter: inside it the fill's
// surface is its flat top, not the cone's steep wall, and the heap's is its thick centre.
constexpr double kBulkCell_m = 0.002;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double total_mass(const Particles& p) {
  double m = 0;
  for (double x : p.mass) m += x;
  return m;
}

const char* stage_name(SlumpStage s) {
  switch (s) {
    case SlumpStage::Settle: return "settle";
    case SlumpStage::Lift: return "lift";
    case SlumpStage::Flow: return "flow";
  }
  return "?";
}

// Checkpoints (models/dem/output/checkpoint.hpp): what the procedure has measured so far besides the
// simulation; the set-up's fields are made again by the resumed run from the same spec and seed.
void save_progress(StateWriter& w, const SlumpResult& r) {
  w.vec(r.history);
  w.strings(r.notes);
  w.pod(r.settled);
  w.pod(r.settle_end_s);
  w.pod(r.settle_steps);
  w.pod(r.settle_wall_s);
  w.pod(r.struck_off);
  w.pod(r.particles);
  w.pod(r.cap_particles);
  w.pod(r.mp_particles);
  w.pod(r.particle_mass_kg);
  w.pod(r.concrete_density_kg_m3);
  w.pod(r.fill_height_m);
  w.vec(r.fill_profile.s_m);
  w.vec(r.fill_profile.height_m);
  w.pod(r.lift_start_s);
  w.pod(r.cone_cleared_s);
  w.pod(r.fill_bulk);
}

void load_progress(StateReader& in, SlumpResult& r) {
  in.vec(r.history);
  r.notes = in.strings();
  in.into(r.settled);
  in.into(r.settle_end_s);
  in.into(r.settle_steps);
  in.into(r.settle_wall_s);
  in.into(r.struck_off);
  in.into(r.particles);
  in.into(r.cap_particles);
  in.into(r.mp_particles);
  in.into(r.particle_mass_kg);
  in.into(r.concrete_density_kg_m3);
  in.into(r.fill_height_m);
  in.vec(r.fill_profile.s_m);
  in.vec(r.fill_profile.height_m);
  in.into(r.lift_start_s);
  in.into(r.cone_cleared_s);
  in.into(r.fill_bulk);
}

}  // namespace

MaterialSet mix_material_set(const MixInputs& inputs, const ExcessPasteResult& ept,
                             const MixContactParameters& contact, double shear_modulus_scale,
                             const SlumpPlate& plate) {
  if (!(plate.friction_scale >= 0) || !(plate.surface_energy_scale >= 0) || !std::isfinite(plate.friction_scale) ||
      !std::isfinite(plate.surface_energy_scale))
    throw UsageError(fmt::format("the plate's friction and surface-energy scales must be finite and >= 0 (got {:g}, {:g})",
                                 plate.friction_scale, plate.surface_energy_scale));
  const Material& coarse = find_material(inputs.materials, "coarse_glass");
  const Material& fine = find_material(inputs.materials, "fine_glass");
  const Material& steel = find_material(inputs.materials, "stainless_steel");
  MaterialSet m;
  m.phases.resize(2);
  const std::string& file = inputs.materials_file;
  m.phases[kPhaseCap] = elastic_material("CAP", coarse, ept.cap_density_kg_m3, shear_modulus_scale, file);
  m.phases[kPhaseMp] = elastic_material("MP", fine, ept.mp_density_kg_m3, shear_modulus_scale, file);
  const ElasticMaterial steel_e = elastic_material("stainless steel", steel, steel.density_kg_m3, shear_modulus_scale, file);
  m.walls = {steel_e, steel_e};
  m.walls[kSlumpPlateMaterial].name = "stainless steel (plate)";
  m.set_pair(kPhaseCap, kPhaseCap, contact[PairType::CapCap]);
  m.set_pair(kPhaseCap, kPhaseMp, contact[PairType::MpCap]);
  m.set_pair(kPhaseMp, kPhaseMp, contact[PairType::MpMp]);
  for (const auto& [phase, type] : {std::pair{kPhaseCap, PairType::CapWall}, std::pair{kPhaseMp, PairType::MpWall}}) {
    m.set_wall_pair(phase, kSlumpConeMaterial, contact[type]);
    InteractionCoefficients c = contact[type];
    c.static_friction *= plate.friction_scale;
    c.surface_energy_J_m2 *= plate.surface_energy_scale;
    m.set_wall_pair(phase, kSlumpPlateMaterial, c);
  }
  if (plate.lubricating_layer) {
    const Rheology& rh = inputs.mix.rheology;
    if (!(rh.tau0_ll_Pa >= 0) || !(rh.mu_ll_Pas > 0) || !(plate.layer_thickness_m > 0) || !(plate.layer_patch_m > 0))
      throw UsageError(fmt::format("the plate's lubricating layer needs the mix's tribometer values (tau0_ll_Pa >= 0, "
                                   "mu_ll_Pas > 0; got {:g} Pa, {:g} Pa.s) and a thickness and patch > 0 m",
                                   rh.tau0_ll_Pa, rh.mu_ll_Pas));
    for (int phase : {kPhaseCap, kPhaseMp})
      m.set_wall_layer(phase, kSlumpPlateMaterial, kaplan_layer(rh.tau0_ll_Pa, rh.mu_ll_Pas, plate.layer_thickness_m));
    m.layer_patch_m = plate.layer_patch_m;
  }
  return m;
}

ContactModel slump_contact_model() { return make_contact_model("jkr", "viscous", "mindlin", "cdt", "none"); }

SlumpFilling make_slump_filling(const SlumpSpec& spec, const std::function<void()>& before_packing) {
  if (!(spec.fill_height_factor >= 1)) throw UsageError("the fill height factor must be >= 1");
  SlumpFilling f;
  // The mix's particles (EPT) and coefficients.
  if (!spec.tables) throw std::invalid_argument("make_slump_filling: the spec carries no data tables");
  f.inputs = spec.tables->mix_inputs(spec.mix_id);
  f.ept = excess_paste_of(f.inputs);
  f.contact = spec.tables->contacts(spec.mix_id);
  f.classes = particle_classes(f.ept, spec.reduction.mp_diameter_m);
  const std::vector<ParticleClass>& classes = f.classes;
  // Refused before the run (models/dem/engine/limits.hpp): the largest particle must pass the
  // cone's top opening, where the concrete goes in.
  const auto largest = std::max_element(classes.begin(), classes.end(), [](const auto& a, const auto& b) {
    return a.diameter_m < b.diameter_m;
  });
  if (largest != classes.end())
    check_fits_opening(largest->diameter_m,
                       fmt::format("the largest particle ({}{})", to_string(largest->kind),
                                   largest->kind == ParticleKind::CAP ? ": aggregate with its paste layer" : ""),
                       2 * spec.cone.top_radius_m, "the slump cone's top opening");

  if (before_packing) before_packing();
  // Filling: a random packing in the cone continued upwards (the collar).
  const SlumpCone& cone = spec.cone;
  f.fill_height_m = cone.height_m * spec.fill_height_factor;
  f.fill_top_radius_m = cone.radius_at_height(f.fill_height_m);
  if (!(f.fill_top_radius_m > 0)) throw UsageError("the fill height factor leaves no opening at the top of the collar");
  PackingSpec packing_spec;
  packing_spec.region = frustum_region(cone.bottom_radius_m, f.fill_top_radius_m, f.fill_height_m);
  packing_spec.classes = classes;
  packing_spec.seed = spec.reduction.seed;
  {  // ... and the filling must fit in memory (2 walls: the plate and the cone)
    std::size_t total = 0;
    for (long n : particle_counts(classes, packing_spec.region.volume_m3 * spec.fill_solid_fraction))
      total += static_cast<std::size_t>(n);
    check_memory(total, 2, spec.reduction.threads, "the slump cone's filling",
                 "use a larger " + param("mp_diameter_m") + ", a smaller " + param("cone_scale") + " or fewer " +
                     param("threads"));
  }
  // A small cone (walls close to the largest CAP) may not pack at the fraction asked: retry 10 %
  // lower, up to three times (the fill settles and is struck off anyway).
  f.solid_fraction = spec.fill_solid_fraction;
  for (int attempt = 0;; ++attempt) {
    packing_spec.counts = particle_counts(classes, packing_spec.region.volume_m3 * f.solid_fraction);
    try {
      f.packing = pack_region(packing_spec);
      break;
    } catch (const InfeasibleError& e) {
      if (attempt == 3) throw;
      f.notes.push_back(fmt::format("the filling did not pack at solid fraction {:.3f} ({}); retried at {:.3f}",
                                    f.solid_fraction, e.what(), 0.9 * f.solid_fraction));
      f.solid_fraction *= 0.9;
    }
  }
  return f;
}

SlumpResult run_slump(const SlumpSpec& spec) {
  RunControl no_checkpoints;
  return run_slump(spec, no_checkpoints);
}

SlumpResult run_slump(const SlumpSpec& spec, RunControl& control) {
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  if (!(spec.lift_speed_m_s > 0)) throw UsageError("the cone's lift speed must be > 0 m/s");
  SlumpResult r;
  r.mix_id = spec.mix_id;
  r.reduction = spec.reduction;
  r.cone = spec.cone;

  // The mix's particles (EPT), coefficients and the cone's filling (make_slump_filling).
  const SlumpFilling filling = make_slump_filling(spec, [&] {
    if (control.enabled())  // a CLI run: the packing can take minutes (--mp-diameter-mm 1), say so
      announce_setup(fmt::format("dem slump {}: setting up the case: packing the cone with CAP and {:g} mm MP spheres "
                                 "(long with small MPs; SIGINT/SIGTERM stop it)",
                                 spec.mix_id, spec.reduction.mp_diameter_m * 1e3));
  });
  const MixInputs& inputs = filling.inputs;
  const ExcessPasteResult& ept = filling.ept;
  const MixContactParameters& contact = filling.contact;
  const SlumpCone& cone = spec.cone;
  const double fill_height = filling.fill_height_m;
  const double fill_top_radius = filling.fill_top_radius_m;
  const Packing& packing = filling.packing;
  r.fill_solid_fraction = filling.solid_fraction;
  r.mix_density_kg_m3 = inputs.volumes.concrete_density_kg_m3;
  r.notes = filling.notes;

  r.packing_wall_s = seconds_since(wall_start);

  SimulationConfig config;
  config.threads = spec.reduction.threads;
  config.rayleigh_safety = spec.rayleigh_safety;
  config.time_step_s = spec.reduction.time_step_s;  // 0: the automatic one
  const MaterialSet materials =
      mix_material_set(inputs, ept, contact, spec.reduction.shear_modulus_scale, spec.plate);
  MaterialSet settle_materials = materials;  // a dense fill settles without friction and adhesion
  if (spec.dense_fill)
    for (auto& c : settle_materials.pair_table) c.static_friction = c.rolling_friction = c.surface_energy_J_m2 = 0;
  Simulation sim(settle_materials, slump_contact_model(), config);
  r.contact_model = sim.contact_model().describe();
  {
    Wall plate = make_plane("plate", kSlumpPlateMaterial, {0, 0, 0}, {0, 0, 1});
    plate.radius = spec.plate_half_width_m;  // the extent a lubricating layer divides (walls.hpp)
    sim.add_wall(plate);
  }
  const std::size_t cone_wall = sim.add_wall(make_cone("cone", kSlumpConeMaterial, {0, 0, 0}, {0, 0, 1},
                                                       cone.bottom_radius_m, fill_top_radius, fill_height));
  for (const auto& s : packing.spheres)
    sim.add_particle(s.position, {}, s.radius_m, phase_of(s.kind));
  sim.initialize();
  check_time_step(sim);  // a fixed --time-step-s above the stability limit is refused here
  r.generated = static_cast<long>(sim.particles().size());
  r.time_step_s = sim.time_step_s();
  const double dt = sim.time_step_s();
  const std::int64_t sample_every = std::max<std::int64_t>(1, std::llround(spec.sample_interval_s / dt));
  const SlumpGauge gauge = gauge_for(sim.particles().radius, cone.top_radius_m);
  SlumpGauge history_gauge = gauge;
  history_gauge.angle_step_deg = 5;
  const double d_max = gauge.column_m;
  const double bulk_core_radius = std::max(0.0, cone.top_radius_m - d_max);

  std::unique_ptr<VtkSnapshotObserver> snapshots;
  if (!spec.snapshot_folder.empty() && spec.snapshot_interval_s > 0)
    snapshots = std::make_unique<VtkSnapshotObserver>(
        spec.snapshot_folder, "slump", std::max<std::int64_t>(1, std::llround(spec.snapshot_interval_s / dt)));

  double particle_steps = 0;
  // The progress line (output/progress.hpp): open-ended, the run stops by its stop rule; the detail is
  // the last sample's.
  std::optional<ProgressObserver> progress;
  SlumpSample last_sample;
  if (spec.progress) {
    progress.emplace("slump " + spec.mix_id, 0);
    progress->set_detail([&] {
      return fmt::format("{} cone +{:.0f} mm  top {:.0f} mm  flow {:.0f} mm  v_rms {:.4f} m/s  {} particles",
                         stage_name(last_sample.stage), units::m_to_mm(last_sample.cone_lift_m),
                         units::m_to_mm(last_sample.top_height_m), units::m_to_mm(last_sample.slump_flow_m),
                         last_sample.rms_speed_m_s, sim.particles().size());
    });
  }
  SlumpStage stage = SlumpStage::Settle;
  FlowStopMonitor settle(spec.settle_stop), stop(spec.flow_stop);
  // Checkpoints (models/dem/output/checkpoint.hpp): written before a step, when every step before it
  // is done (samples, monitors); resuming, the saved state replaces the fresh set-up's simulation
  // (same spec and seed: the same gauge, sampling and snapshot intervals).
  const auto save_state = [&](StateWriter& w) {
    w.pod(stage);
    w.pod(settle);
    w.pod(stop);
    w.pod(particle_steps);
    save_progress(w, r);
  };
  if (control.resuming()) {
    sim = control.load_simulation();
    StateReader saved = control.case_state();
    saved.into(stage);
    saved.into(settle);
    saved.into(stop);
    saved.into(particle_steps);
    load_progress(saved, r);
    saved.expect_end();
    if (snapshots) snapshots->continue_from(sim);
  }
  auto sample = [&](double fill_top) {
    const auto& p = sim.particles();
    SlumpSample s;
    s.time_s = sim.time_s();
    s.stage = stage;
    s.cone_lift_m = sim.walls()[cone_wall].origin.z;
    s.kinetic_energy_J = sim.kinetic_energy_J();
    s.rms_speed_m_s = rms_speed_m_s(s.kinetic_energy_J, total_mass(p));
    s.top_height_m = top_height_m(p.position, p.radius, gauge);
    s.slump_m = stage == SlumpStage::Settle ? 0.0 : fill_top - s.top_height_m;
    s.spread_x_m = spread_diameter_m(p.position, p.radius, gauge, 0);
    s.spread_y_m = spread_diameter_m(p.position, p.radius, gauge, 0.5 * units::pi);
    s.slump_flow_m = slump_flow(p.position, p.radius, history_gauge).mean_m;
    for (const auto& x : p.position)
      if (std::fabs(x.x) > spec.plate_half_width_m || std::fabs(x.y) > spec.plate_half_width_m) ++s.off_plate;
    r.history.push_back(s);
    last_sample = s;
    return s;
  };
  auto advance = [&]() {
    control.between_steps(sim, save_state);
    sim.step();
    particle_steps += static_cast<double>(sim.particles().size());
    if (snapshots) snapshots->on_step(sim);
    if (progress) progress->on_step(sim);
  };

  auto flow_start = std::chrono::steady_clock::now();
  if (stage == SlumpStage::Settle) {  // (a run resumed after the lift started goes on at 3.)
    // 1. Settling with the cone fixed.
    const auto settle_start = std::chrono::steady_clock::now();
    while (sim.time_s() < spec.settle_max_s) {
      advance();
      if (sim.step_count() % sample_every != 0) continue;
      const SlumpSample s = sample(0);
      if (settle.update(s.time_s, s.rms_speed_m_s, s.time_s >= spec.settle_min_s)) break;
    }
    r.settled = settle.stopped();
    r.settle_end_s = sim.time_s();
    r.settle_steps = sim.step_count();
    r.settle_wall_s = seconds_since(settle_start);
    if (!r.settled)
      r.notes.push_back(fmt::format("the fill did not come to rest (rms speed below {:g} m/s) within {:g} s; "
                                    "the lift started anyway",
                                    spec.settle_stop.speed_m_s, spec.settle_max_s));

    if (spec.dense_fill) sim.change_model(materials, sim.contact_model(), sim.config());
    // 2. Strike-off at the rim.
    const std::size_t before = sim.particles().size();
    sim.remove_particles([&](std::size_t i) { return sim.particles().position[i].z <= cone.height_m; });
    r.struck_off = static_cast<long>(before - sim.particles().size());
    const auto& p0 = sim.particles();
    r.particles = static_cast<long>(p0.size());
    for (auto ph : p0.phase) (ph == kPhaseCap ? r.cap_particles : r.mp_particles) += 1;
    r.particle_mass_kg = total_mass(p0);
    r.concrete_density_kg_m3 = r.particle_mass_kg / cone.volume_m3();
    r.fill_height_m = top_height_m(p0.position, p0.radius, gauge);
    r.fill_profile = height_profile(p0.position, p0.radius, gauge, 0, 1.5 * cone.bottom_radius_m, 0.5 * d_max);
    r.fill_bulk = heap_bulk(p0.position, p0.radius, kBulkCell_m, bulk_core_radius);
    if (!spec.snapshot_folder.empty()) {  // the struck-off fill, as the lift starts
      ensure_directory(spec.snapshot_folder);
      write_vtk_snapshot(join_path(spec.snapshot_folder, "slump_fill.vtk"), p0, sim.time_s());
    }
    if (r.fill_height_m < 0.97 * cone.height_m)
      r.notes.push_back(fmt::format("the settled fill reaches {:.0f} mm at the axis, below the {:.0f} mm rim; the "
                                    "slump, from the cone's height as the standard's, includes that shortfall",
                                    units::m_to_mm(r.fill_height_m), units::m_to_mm(cone.height_m)));

    // 3. Lift, then flow until it stops.
    flow_start = std::chrono::steady_clock::now();
    sim.wall(cone_wall).velocity = {0, 0, spec.lift_speed_m_s};
    if (spec.rest_bond_scale > 1) sim.bond_touching_pairs(spec.rest_bond_scale);  // in the next step
    stage = SlumpStage::Lift;
    r.lift_start_s = sim.time_s();
  }
  while (sim.time_s() - r.lift_start_s < spec.max_flow_time_s) {
    advance();
    if (sim.step_count() % sample_every != 0) continue;
    const SlumpSample s = sample(cone.height_m);
    if (stage == SlumpStage::Lift && s.cone_lift_m > s.top_height_m + d_max) {
      stage = SlumpStage::Flow;
      r.cone_cleared_s = s.time_s;
    }
    if (stop.update(s.time_s, s.rms_speed_m_s, stage == SlumpStage::Flow)) break;
  }
  r.flow_stopped = stop.stopped();
  r.bonded_pairs_at_end = sim.bonded_pairs();
  r.flow_wall_s = seconds_since(flow_start);
  r.end_s = sim.time_s();
  r.steps = sim.step_count();
  if (!r.flow_stopped)
    r.notes.push_back(fmt::format("the flow had not stopped {:g} s after the lift started (rms speed {:.4f} m/s); "
                                  "the final figures are those of that moment",
                                  spec.max_flow_time_s, r.history.empty() ? 0.0 : r.history.back().rms_speed_m_s));

  // 4. Final measures.
  const auto& p = sim.particles();
  r.top_height_m = top_height_m(p.position, p.radius, gauge);
  r.slump_m = cone.height_m - r.top_height_m;  // GB/T 50080: the cone height minus the highest point
  r.flow = slump_flow(p.position, p.radius, gauge);
  r.heap_bulk = heap_bulk(p.position, p.radius, kBulkCell_m, bulk_core_radius);
  const double half_length = std::max(0.6 * r.flow.largest_m + 0.05, 1.5 * cone.bottom_radius_m);
  r.final_profile_largest = height_profile(p.position, p.radius, gauge, r.flow.largest_angle_rad, half_length, 0.5 * d_max);
  r.final_profile_perpendicular = height_profile(p.position, p.radius, gauge, r.flow.largest_angle_rad + 0.5 * units::pi,
                                                 half_length, 0.5 * d_max);
  const double rim = sim.walls()[cone_wall].origin.z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if (std::fabs(x.x) > spec.plate_half_width_m || std::fabs(x.y) > spec.plate_half_width_m) ++r.off_plate;
    if (x.z < 0) ++r.below_plate;
    if (x.z > rim) ++r.carried_by_cone;
  }
  r.particles_at_end = static_cast<long>(p.size());
  r.mass_at_end_kg = total_mass(p);
  r.stages = flow_stages([&] {
    std::vector<double> t;
    for (const auto& s : r.history) t.push_back(s.time_s);
    return t;
  }(), [&] {
    std::vector<double> e;
    for (const auto& s : r.history) e.push_back(s.kinetic_energy_J);
    return e;
  }(), r.lift_start_s);
  if (!spec.snapshot_folder.empty()) {
    ensure_directory(spec.snapshot_folder);  // also without periodic snapshots (--snapshot-interval-s 0)
    write_vtk_snapshot(join_path(spec.snapshot_folder, "slump_final.vtk"), p, sim.time_s());
    r.snapshots = (snapshots ? snapshots->snapshots_written() : 0) + 1;
  }
  if (progress) progress->on_finish(sim);
  r.wall_time_s = seconds_since(wall_start) + control.wall_seconds_before();  // + sessions before a resume
  r.cpu_time_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  r.particle_steps_per_s = r.wall_time_s > 0 ? particle_steps / r.wall_time_s : 0;
  return r;
}

std::string slump_history_csv(const SlumpResult& r) {
  std::string out =
      "time_s,stage,cone_lift_mm,kinetic_energy_J,rms_speed_m_s,top_height_mm,slump_mm,spread_x_mm,spread_y_mm,"
      "slump_flow_mm,off_plate\n";
  for (const auto& s : r.history)
    out += fmt::format("{:.5f},{},{:.2f},{:.6e},{:.6e},{:.2f},{:.2f},{:.2f},{:.2f},{:.2f},{}\n", s.time_s,
                       stage_name(s.stage), units::m_to_mm(s.cone_lift_m), s.kinetic_energy_J, s.rms_speed_m_s,
                       units::m_to_mm(s.top_height_m), units::m_to_mm(s.slump_m), units::m_to_mm(s.spread_x_m),
                       units::m_to_mm(s.spread_y_m), units::m_to_mm(s.slump_flow_m), s.off_plate);
  return out;
}

}  // namespace pumpsim::dem
