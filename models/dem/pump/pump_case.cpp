#include "models/dem/pump/pump_case.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>
#include <unordered_map>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <omp.h>

#include "models/dem/cases/calibration.hpp"
#include "models/dem/engine/limits.hpp"
#include "models/dem/engine/simulation.hpp"
#include "models/dem/output/checkpoint.hpp"
#include "models/dem/output/progress.hpp"
#include "models/dem/output/vtk.hpp"
#include "models/dem/mix/contact_parameters.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"

namespace pumpsim::dem {

const char* counted_pair_name(int index) {
  // The pair names of the inputs (data/contact_parameters.csv, mix/contact_parameters.hpp).
  return to_string(kCountedPairs[static_cast<std::size_t>(index)]);
}

double ramped_piston_speed_m_s(double time_s, double speed_m_s, double ramp_s) {
  if (time_s <= 0) return 0;
  return time_s < ramp_s ? speed_m_s * time_s / ramp_s : speed_m_s;
}

double ramped_piston_travel_m(double time_s, double speed_m_s, double ramp_s) {
  if (time_s <= 0) return 0;
  if (time_s < ramp_s) return 0.5 * speed_m_s * time_s * time_s / ramp_s;  // integral of V t / T
  return speed_m_s * (time_s - 0.5 * ramp_s);
}

double time_to_travel_s(double distance_m, double speed_m_s, double ramp_s) {
  if (distance_m <= 0) return 0;
  const double during_ramp = 0.5 * speed_m_s * ramp_s;  // travel when the ramp ends
  if (distance_m < during_ramp) return std::sqrt(2 * distance_m * ramp_s / speed_m_s);
  return distance_m / speed_m_s + 0.5 * ramp_s;
}

PumpCaseSpec default_pump_case() {
  PumpCaseSpec s;
  // Reduced span: the front starts 0.4 m before the bend (the paper: 2.265 m), so the horizontal
  // stage still has 0.55 s after the 0.2 s start-up.
  s.setup.piston_start_m = 3.2 - 0.935 - 0.4;
  // Stiffer than the shared default (G x 0.01), an assumption measured in docs/dem-pump.md:
  // the full 0.935 m plug jams against the piston (the pressure rises at ~1.4 MPa/s
  // for 0.1 s, no start-up spike) and at G x 0.01 an MP-MP contact 33 mm ahead of the piston
  // passes the 20 % overlap guard at 0.14 MPa; at a given overlap the force scales with E, so
  // G x 0.03 carries three times that, enough for the horizontal stage, and G x 0.1 the bend's
  // 0.65 MPa (largest overlap 13.6-15.5 %; at G x 0.03 it would be about 35 %).
  s.setup.reduction.shear_modulus_scale = kPumpShearModulusScale;
  // The pipe wall's law: the lubricating layer (docs/dem-pump.md: the Coulomb wall's plug is a
  // Janssen plug, its loss grows exponentially with its length; the layer's is linear, as the
  // test's).
  s.setup.layer.enabled = true;
  // With it 35 % of the Rayleigh step (EDEM's guidance: 20-40 %): 1.40e-5 s at G x 0.1, 2.55e-5 s
  // at G x 0.03 (the shared default's 2.5e-5 s: 0.35 / sqrt(3) = 0.2 x 1.01).
  s.rayleigh_safety = kPumpRayleighSafety;
  return s;
}

namespace {

constexpr int kWallHorizontal = 0, kWallBend = 1, kWallVertical = 2, kWallPiston = 3;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// Piston pose at travel s along the centreline.
void place_piston(const PipePath& path, double s, double speed, Wall& w) {
  w.origin = path.point(s);
  w.axis = path.tangent(s);
  w.velocity = w.axis * speed;
  const bool in_bend = s > path.horizontal_length_m && s < path.horizontal_length_m + path.bend_length_m();
  w.angular_velocity = in_bend ? Vec3{0, -speed / path.bend_radius_m, 0} : Vec3{};
}

// Calls touching(i, j, overlap, thread) for every pair of spheres that overlap (i < j): after a
// step from the engine's neighbour list (which then holds every such pair), before the first (the
// sample at t = 0) from a cell grid of cell 2 R_max; the spheres i split between `threads` OpenMP
// threads (touching must then be safe to call at once from them: `thread` indexes its own
// accumulators).
template <class F>
void for_each_contact(const Simulation& sim, F&& touching, int threads = 1) {
  const Particles& p = sim.particles();
  const auto n = static_cast<std::int64_t>(p.size());
  const auto overlap_of = [&](size_t i, size_t j) {
    return p.radius[i] + p.radius[j] - norm(p.position[i] - p.position[j]);
  };
  const Simulation::NeighbourPairs list = sim.neighbour_pairs();
  if (list.spheres == p.size()) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<size_t>(ii);
      const int thread = omp_get_thread_num();
      for (std::int32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
        const auto j = static_cast<size_t>(list.neighbours[k]);
        const double overlap = overlap_of(i, j);
        if (overlap > 0) touching(static_cast<int>(i), static_cast<int>(j), overlap, thread);
      }
    }
    return;
  }
  double r_max = 0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  if (r_max <= 0) return;
  const double cell = 2 * r_max;
  std::unordered_map<long long, std::vector<int>> grid;
  const auto key = [](long long x, long long y, long long z) { return (x * 100003LL + y) * 100019LL + z; };
  const auto cell_of = [&](double c) { return static_cast<long long>(std::floor(c / cell)); };
  for (size_t i = 0; i < p.size(); ++i)
    grid[key(cell_of(p.position[i].x), cell_of(p.position[i].y), cell_of(p.position[i].z))].push_back(
        static_cast<int>(i));
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t ii = 0; ii < n; ++ii) {
    const auto i = static_cast<size_t>(ii);
    const int thread = omp_get_thread_num();
    const long long cx = cell_of(p.position[i].x), cy = cell_of(p.position[i].y), cz = cell_of(p.position[i].z);
    for (long long dx = -1; dx <= 1; ++dx)
      for (long long dy = -1; dy <= 1; ++dy)
        for (long long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(key(cx + dx, cy + dy, cz + dz));
          if (it == grid.end()) continue;
          for (int j : it->second) {
            if (j <= static_cast<int>(i)) continue;
            const double overlap = overlap_of(i, static_cast<size_t>(j));
            if (overlap > 0) touching(static_cast<int>(i), j, overlap, thread);
          }
        }
  }
}

const char* phase_name(std::uint8_t phase) { return phase == kPhaseCap ? "CAP" : "MP"; }

// The largest overlap in the current state: which pair, where.
struct WorstOverlap {
  double fraction = 0;  // overlap / smaller radius
  std::string pair;     // "MP-MP", "CAP-piston", "MP-horizontal pipe", ...
  Vec3 where;           // the contact point
};

WorstOverlap worst_overlap(const Simulation& sim) {
  const Particles& p = sim.particles();
  WorstOverlap worst;
  for_each_contact(sim, [&](int i, int j, double overlap, int) {
    const double f = overlap / std::min(p.radius[i], p.radius[j]);
    if (f <= worst.fraction) return;
    worst.fraction = f;
    const bool ci = p.phase[i] == kPhaseCap, cj = p.phase[j] == kPhaseCap;
    worst.pair = to_string(ci && cj ? PairType::CapCap : (ci || cj ? PairType::MpCap : PairType::MpMp));
    const Vec3 n = (p.position[j] - p.position[i]) * (1.0 / norm(p.position[j] - p.position[i]));
    worst.where = p.position[i] + n * (p.radius[i] - 0.5 * overlap);
  });
  for (size_t i = 0; i < p.size(); ++i)
    for (const Wall& w : sim.walls()) {
      const auto g = wall_contact_geometry(w, p.position[i], p.radius[i]);
      if (!g.candidate || g.overlap <= 0 || g.overlap / p.radius[i] <= worst.fraction) continue;
      worst.fraction = g.overlap / p.radius[i];
      worst.pair = fmt::format("{}-{}", phase_name(p.phase[i]), w.name);
      worst.where = g.contact_point;
    }
  return worst;
}

// Samples the state: piston pressure, plug position, contacts by type, wall-force shares.
class PumpObserver : public Observer {
 public:
  PumpObserver(const PumpCaseSpec& spec, const PipePath& path, std::int64_t interval)
      : spec_(spec), path_(path), interval_(interval) {}
  void on_step(const Simulation& sim) override {
    // Energies, every step (the powers of the step just made, times its length).
    const Wall& piston = sim.walls()[kWallPiston];
    const double dt = sim.time_step_s();
    energy_.piston_work_J += -dot(piston.force, piston.velocity) * dt;
    energy_.layer_dissipation_J += (spec_.energy_audit ? sim.layer_power_W() : sim.layer_record().power_W) * dt;
    energy_.contact_work_J += sim.contact_power_W() * dt;
    if (sim.step_count() % interval_ == 0) sample(sim);
  }
  // The particles at its samples only (the energies read the walls' records and the step's powers).
  bool reads_particles_after(std::int64_t step) const override { return step % interval_ == 0; }
  std::vector<PumpSample> samples;
  StageMeans stages;
  // Checkpoints (models/dem/output/checkpoint.hpp): the samples and the stage sums so far.
  void save(StateWriter& w) const {
    w.vec(samples);
    w.pod(stages);
    w.pod(energy_);
  }
  void load(StateReader& r) {
    r.vec(samples);
    r.into(stages);
    r.into(energy_);
  }

  void sample(const Simulation& sim) {
    const Particles& p = sim.particles();
    const double area = units::pi * 0.25 * path_.diameter_m * path_.diameter_m;
    const double speed = spec_.setup.piston_speed_m_s;
    PumpSample s;
    s.time_s = sim.time_s();
    s.piston_travel_m = path_.arc_length_of(sim.walls()[kWallPiston].origin);  // where the disc is
    s.max_overlap_fraction = sim.max_overlap_fraction();
    const Wall& piston = sim.walls()[kWallPiston];
    s.piston_pressure_Pa = -dot(piston.force, piston.axis) / area;
    s.piston_axial_force_N = -piston.force.x;
    s.pipe_axial_force_N = sim.walls()[kWallHorizontal].force.x;
    const LayerStepRecord layer = sim.layer_record();
    const std::vector<Vec3> layer_force = sim.layer_force_by_wall();
    if (!layer_force.empty()) s.layer_axial_force_N = -layer_force[kWallHorizontal].x;  // the wall's share
    s.layer_yield_force_N = layer.yield_force_N;
    s.layer_viscous_force_N = layer.viscous_force_N;
    s.layer_band_particles = static_cast<long>(layer.band_particles);
    s.layer_reach_through = static_cast<long>(layer.reach_through);
    s.layer_wetted_area_m2 = layer.wetted_area_m2;
    s.piston_work_J = energy_.piston_work_J;
    s.layer_dissipation_J = energy_.layer_dissipation_J;
    s.contact_work_J = energy_.contact_work_J;
    s.kinetic_energy_J = sim.kinetic_energy_J();
    {
      const Vec3 g = sim.config().gravity_m_s2;
      double pe = 0;
      for (size_t i = 0; i < p.size(); ++i) pe -= p.mass[i] * dot(g, p.position[i]);
      s.potential_energy_J = pe;
    }
    // The per-sphere measures on the run's threads, each sphere's into its own slot; the sums
    // below run in sphere order (the same bits for any thread count).
    const int threads = sim.config().threads;
    const auto n = static_cast<std::int64_t>(p.size());
    std::vector<double> arc(p.size());
    const double radius = 0.5 * path_.diameter_m;
    long outside = 0;
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : outside)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<size_t>(ii);
      arc[i] = path_.arc_length_of(p.position[i]);
      if (norm(p.position[i] - path_.point(arc[i])) > radius + 1e-3 && arc[i] > 0 && arc[i] < path_.total_length_m())
        ++outside;
    }
    s.particles_outside += outside;
    s.tail_m = quantile(arc, 0.005);
    s.front_m = quantile(arc, 0.995);
    const double bend_end = path_.horizontal_length_m + path_.bend_length_m();
    if (s.front_m < path_.horizontal_length_m) s.stage = sim.time_s() < spec_.startup_s ? -1 : 0;
    else if (s.tail_m < bend_end) s.stage = 1;
    else s.stage = 2;
    count_contacts(sim, s);
    samples.push_back(s);
    if (s.stage < 0) return;
    auto& st = stages;
    const int k = s.stage;
    st.pressure_Pa[k] += s.piston_pressure_Pa;
    st.samples[k] += 1;
    for (int c = 0; c < 5; ++c) st.contacts[k][c] += static_cast<double>(s.contacts[c]);
    st.cap_wall_force_share[k] += s.cap_wall_force_share;
    st.layer_share_of_wall_axial_force[k] +=
        std::fabs(s.pipe_axial_force_N) > 0 ? s.layer_axial_force_N / s.pipe_axial_force_N : 0.0;
    st.layer_yield_force_N[k] += s.layer_yield_force_N;
    st.layer_viscous_force_N[k] += s.layer_viscous_force_N;
    st.layer_band_particles[k] += static_cast<double>(s.layer_band_particles);
    st.layer_reach_through[k] += static_cast<double>(s.layer_reach_through);
    st.layer_wetted_area_m2[k] += s.layer_wetted_area_m2;
    // Axial velocity across the pipe: particles in a straight part, by radial bin.
    std::vector<int> bin_of(p.size(), -1);
    std::vector<double> axial(p.size(), 0.0);
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<size_t>(ii);
      const double a = arc[i];
      const bool straight = a < path_.horizontal_length_m || a > bend_end;
      if (!straight) continue;
      const Vec3 t = path_.tangent(a);
      const double r = norm(p.position[i] - path_.point(a)) / radius;
      bin_of[i] = std::min(4, static_cast<int>(r * 5));
      axial[i] = dot(p.velocity[i], t) / speed;
    }
    std::array<double, 5> sum{}, count{};
    for (size_t i = 0; i < p.size(); ++i) {
      if (bin_of[i] < 0) continue;
      sum[static_cast<size_t>(bin_of[i])] += axial[i];
      count[static_cast<size_t>(bin_of[i])] += 1;
    }
    for (int b = 0; b < 5; ++b) {  // particle-weighted: a sample with the plug all in the bend adds nothing
      st.velocity_profile[k][b] += sum[b];
      st.velocity_profile_particles[k][b] += count[b];
    }
  }

 private:
  void count_contacts(const Simulation& sim, PumpSample& s) {
    const Particles& p = sim.particles();
    const int threads = sim.config().threads;
    // Pair contacts counted per thread (integers: any order gives the same counts), each thread's
    // counts on a cache line of their own (side by side, the two cores would pass the line to and
    // fro at every contact).
    struct alignas(64) Counts {
      std::array<long, 5> of{};
    };
    std::vector<Counts> by_thread(static_cast<size_t>(std::max(1, threads)));
    for_each_contact(
        sim,
        [&](int i, int j, double, int thread) {
          const bool ci = p.phase[i] == kPhaseCap, cj = p.phase[j] == kPhaseCap;
          ++by_thread[static_cast<size_t>(thread)].of[counted_pair_index(
              ci && cj ? PairType::CapCap : (ci || cj ? PairType::MpCap : PairType::MpMp))];
        },
        threads);
    for (const auto& counts : by_thread)
      for (size_t c = 0; c < counts.of.size(); ++c) s.contacts[c] += counts.of[c];
    // Pipe contacts and the normal force they carry (JKR at the overlap, the engine's functions),
    // each sphere's on the run's threads, summed in sphere and wall order.
    constexpr int kPipeWalls = kWallVertical - kWallHorizontal + 1;
    const auto n = static_cast<std::int64_t>(p.size());
    std::vector<double> wall_force(p.size() * kPipeWalls, -1.0);  // -1: no contact
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::int64_t ii = 0; ii < n; ++ii) {
      const auto i = static_cast<size_t>(ii);
      for (int w = kWallHorizontal; w <= kWallVertical; ++w) {
        const auto g = wall_contact_geometry(sim.walls()[w], p.position[i], p.radius[i]);
        if (!g.candidate || g.overlap <= 0) continue;
        const PairParameters& pp = sim.wall_pair_parameters(p.phase[i], sim.walls()[w].material);
        const double a = jkr_contact_radius(pp.effective_youngs_Pa, p.radius[i], pp.surface_energy_J_m2, g.overlap);
        wall_force[i * kPipeWalls + static_cast<size_t>(w - kWallHorizontal)] = std::fabs(
            jkr_force_from_contact_radius(pp.effective_youngs_Pa, p.radius[i], pp.surface_energy_J_m2, a));
      }
    }
    double cap_force = 0, all_force = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      const bool cap = p.phase[i] == kPhaseCap;
      for (int w = 0; w < kPipeWalls; ++w) {
        const double f = wall_force[i * kPipeWalls + static_cast<size_t>(w)];
        if (f < 0) continue;
        ++s.contacts[counted_pair_index(cap ? PairType::CapWall : PairType::MpWall)];
        all_force += f;
        if (cap) cap_force += f;
      }
    }
    s.cap_wall_force_share = all_force > 0 ? cap_force / all_force : 0.0;
  }

  struct Energies {
    double piston_work_J = 0, layer_dissipation_J = 0, contact_work_J = 0;
  };
  const PumpCaseSpec& spec_;
  const PipePath& path_;
  std::int64_t interval_;
  Energies energy_;
};

// What a failed run leaves and says: the last state and the samples so far (under names that
// do not look complete), where the largest overlap is, which flags to change.
std::string report_failure(const PumpCaseSpec& spec, const PipePath& path, const Simulation& sim,
                           const std::vector<PumpSample>& samples, const std::string& engine_message) {
  const WorstOverlap worst = worst_overlap(sim);
  const double arc = path.arc_length_of(worst.where);
  const double piston = path.arc_length_of(sim.walls()[kWallPiston].origin);
  const double r_over_R = norm(worst.where - path.point(arc)) / (0.5 * path.diameter_m);
  std::string where = fmt::format(
      "The largest overlap now: {:.1f} % of the smaller radius, a {} contact {:.0f} mm ahead of the piston face "
      "({:.3f} m along the pipe, r/R = {:.2f})",
      100 * worst.fraction, worst.pair, units::m_to_mm(arc - piston), arc, r_over_R);
  if (!samples.empty())
    where += fmt::format("; piston pressure {:.4f} MPa at the last sample (t = {:.4f} s)",
                         units::pa_to_mpa(samples.back().piston_pressure_Pa), samples.back().time_s);
  std::string written;
  if (!spec.out_dir.empty()) {
    ensure_directory(join_path(spec.out_dir, "vtk"));
    const std::string vtk_path = join_path(join_path(spec.out_dir, "vtk"), "plug_failed.vtk");
    write_vtk_snapshot(vtk_path, sim.particles(), sim.time_s());
    const std::string partial = join_path(spec.out_dir, "pressure.partial.csv");
    write_file_atomic(partial, pump_samples_csv(samples));
    std::error_code ignored;  // outputs of an earlier run into the same folder would look complete
    std::filesystem::remove(join_path(spec.out_dir, "pressure.csv"), ignored);
    std::filesystem::remove(join_path(spec.out_dir, "summary.json"), ignored);
    written = fmt::format("\nWritten: {} (the last state) and {} (the samples so far); no summary.json.", vtk_path,
                          partial);
  }
  return fmt::format(
      "{}\n{}.\nTo change: {} (now {:g}; stiffer spheres overlap less under the same load, e.g. "
      "x 3), {} (now {:g}; a smaller time step), {} (now {:g} s; a gentler start), "
      "{} (now {:g}; the guard itself).{}",
      engine_message, where, param("shear_modulus_scale"), spec.setup.reduction.shear_modulus_scale,
      param("rayleigh_safety"), spec.rayleigh_safety, param("piston_ramp_s"), spec.piston_ramp_s,
      param("max_overlap_fraction"), spec.max_overlap_fraction, written);
}

}  // namespace

std::string pump_samples_csv(const std::vector<PumpSample>& samples) {
  std::string csv =
      "time_s,piston_travel_m,piston_pressure_Pa,piston_axial_force_N,horizontal_pipe_axial_force_N,front_m,tail_m,stage,"
      "CAP_CAP,CAP_pipe,CAP_MP,MP_pipe,MP_MP,cap_wall_force_share,particles_outside,max_overlap_fraction,"
      "layer_axial_force_N,layer_yield_force_N,layer_viscous_force_N,layer_band_particles,layer_reach_through,"
      "layer_wetted_area_m2\n";
  for (const auto& s : samples)
    csv += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{},{},{},{:.4f},{},{:.4g},{:.6g},{:.6g},"
                       "{:.6g},{},{},{:.6g}\n",
                       s.time_s, s.piston_travel_m, s.piston_pressure_Pa, s.piston_axial_force_N, s.pipe_axial_force_N,
                       s.front_m, s.tail_m, s.stage, s.contacts[0], s.contacts[1], s.contacts[2], s.contacts[3],
                       s.contacts[4], s.cap_wall_force_share, s.particles_outside, s.max_overlap_fraction,
                       s.layer_axial_force_N, s.layer_yield_force_N, s.layer_viscous_force_N, s.layer_band_particles,
                       s.layer_reach_through, s.layer_wetted_area_m2);
  return csv;
}

PumpResult run_pump_case(const PumpCaseSpec& spec) {
  RunControl no_checkpoints;
  return run_pump_case(spec, no_checkpoints);
}

PumpResult run_pump_case(const PumpCaseSpec& spec, RunControl& control) {
  if (spec.piston_ramp_s < 0 || spec.piston_ramp_s > spec.startup_s)
    throw UsageError(fmt::format("the piston's speed ramp ({:g} s, {}) must lie within the start-up "
                                 "({:g} s, {}) that the stage means leave out",
                                 spec.piston_ramp_s, param("piston_ramp_s"), spec.startup_s, param("startup_s")));
  if (!(spec.rayleigh_safety > 0 && spec.rayleigh_safety <= kMaxTimeStepRayleighFraction))
    throw UsageError(fmt::format("{} must lie in (0, {:g}] (EDEM's guidance, models/dem/engine/limits.hpp), got {:g}",
                                 param("rayleigh_safety"), kMaxTimeStepRayleighFraction, spec.rayleigh_safety));
  if (control.enabled())  // a CLI run: the packing can take minutes (--mp-diameter-mm 1), say so
    announce_setup(fmt::format("dem pump {}: setting up the case: packing a {:g} m plug of CAP and {:g} mm MP spheres "
                               "(long with small MPs; SIGINT/SIGTERM stop it)",
                               spec.setup.mix_id, spec.setup.plug_length_m, spec.setup.reduction.mp_diameter_m * 1e3));
  const PumpSetup setup = make_pump_setup(spec.setup);
  const PipePath path = setup.path;
  const double g_scale = spec.setup.reduction.shear_modulus_scale;
  MaterialSet materials;
  const DemTables& tables = *spec.setup.tables;
  const ElasticMaterial steel = paper_steel(tables);
  materials.phases = {scaled_material(paper_glass(tables), g_scale, setup.ept.cap_density_kg_m3),
                      scaled_material(paper_fine_glass(tables), g_scale, setup.ept.mp_density_kg_m3)};
  materials.walls = {scaled_material(steel, g_scale, steel.density_kg_m3)};
  // With the layer the pipe walls are a material of their own (1), so the piston (0) keeps its
  // Coulomb friction; without it every wall is material 0, as the paper has it.
  const PipeLayerSpec& layer = spec.setup.layer;
  const int pipe_material = layer.enabled ? 1 : 0;
  if (layer.enabled) materials.walls.push_back(materials.walls[0]);
  const auto& c = setup.contacts;
  materials.set_pair(kPhaseCap, kPhaseCap, c[PairType::CapCap]);
  materials.set_pair(kPhaseCap, kPhaseMp, c[PairType::MpCap]);
  materials.set_pair(kPhaseMp, kPhaseMp, c[PairType::MpMp]);
  for (int m = 0; m <= pipe_material; ++m) {
    materials.set_wall_pair(kPhaseCap, m, c[PairType::CapWall]);
    materials.set_wall_pair(kPhaseMp, m, c[PairType::MpWall]);
  }
  if (layer.enabled) {
    materials.set_wall_layer(kPhaseCap, 0, LubricatingLayerLaw{});
    materials.set_wall_layer(kPhaseMp, 0, LubricatingLayerLaw{});
    materials.set_wall_layer(kPhaseCap, pipe_material, pipe_layer_law(layer, setup.rheology, true));
    materials.set_wall_layer(kPhaseMp, pipe_material, pipe_layer_law(layer, setup.rheology, false));
    materials.layer_patch_m = layer.patch_m;
    materials.layer_at_centre = layer.at_centre;
  }
  ContactModel model;
  model.normal = NormalLaw::Jkr;  // Hertz-Mindlin with JKR cohesion (section 3.1)
  model.rolling = RollingLaw::Cdt;
  SimulationConfig config;
  config.threads = spec.setup.reduction.threads;
  config.rayleigh_safety = spec.rayleigh_safety;
  config.skin_fraction = kPumpSkinFraction;
  config.time_step_s = spec.setup.reduction.time_step_s;  // 0: rayleigh_safety x the Rayleigh step
  config.max_overlap_fraction = spec.max_overlap_fraction;
  Simulation sim(std::move(materials), model, config);
  const double radius = 0.5 * path.diameter_m;
  sim.add_wall(make_cylinder("horizontal pipe", pipe_material, {0, 0, 0}, {1, 0, 0}, radius, path.horizontal_length_m));
  sim.add_wall(make_torus("bend", pipe_material, path.bend_centre(), {0, -1, 0}, {0, 0, -1}, path.bend_radius_m,
                          radius, 0.5 * units::pi));
  sim.add_wall(make_cylinder("vertical pipe", pipe_material, path.vertical_start(), {0, 0, 1}, radius,
                             path.vertical_length_m));
  const double s0 = spec.setup.piston_start_m, v = spec.setup.piston_speed_m_s;
  Wall piston = make_disc("piston", 0, path.point(s0), path.tangent(s0), radius);
  const double ramp = spec.piston_ramp_s;
  place_piston(path, s0, ramped_piston_speed_m_s(0, v, ramp), piston);
  const WallMotion piston_motion = [path, s0, v, ramp](double t, Wall& w) {
    place_piston(path, s0 + ramped_piston_travel_m(t, v, ramp), ramped_piston_speed_m_s(t, v, ramp), w);
  };
  sim.add_wall(piston, piston_motion);
  for (const auto& p : setup.plug.particles)
    sim.add_particle(p.position, {}, p.radius_m, phase_of(p.kind));
  sim.set_energy_audit(spec.energy_audit);
  sim.initialize();
  check_time_step(sim);

  PumpResult r;
  r.particles = setup.plug.particles.size();
  // The geometry's times (setup.front_at_bend_s, ...) with the start-up ramp's lag (T/2).
  r.front_at_bend_s = time_to_travel_s(path.horizontal_length_m - s0 - spec.setup.plug_length_m, v, ramp);
  r.tail_leaves_bend_s = time_to_travel_s(path.horizontal_length_m + path.bend_length_m() - s0, v, ramp);
  r.reduction = spec.setup.reduction.describe();
  r.time_step_s = sim.time_step_s();
  const double end = spec.end_time_s.value_or(r.tail_leaves_bend_s + spec.vertical_run_m / v);
  r.steps = static_cast<std::int64_t>(std::ceil(end / r.time_step_s));
  const std::int64_t interval = std::max<std::int64_t>(1, std::llround(spec.sample_interval_s / r.time_step_s));

  PumpObserver observer(spec, path, interval);
  ProgressObserver progress(
      spec.progress_label.empty() ? fmt::format("dem pump {} {} m/s", spec.setup.mix_id, v) : spec.progress_label,
      r.steps);
  std::vector<Observer*> observers = {&observer, &progress};
  std::unique_ptr<VtkSnapshotObserver> vtk;
  if (!spec.out_dir.empty() && spec.vtk_snapshots > 0) {
    ensure_directory(join_path(spec.out_dir, "vtk"));
    vtk = std::make_unique<VtkSnapshotObserver>(join_path(spec.out_dir, "vtk"), "plug",
                                                std::max<std::int64_t>(1, r.steps / spec.vtk_snapshots));
    observers.push_back(vtk.get());
  }
  if (control.resuming()) {  // the saved state in place of the fresh one (same spec and seed)
    sim = control.load_simulation();
    sim.set_wall_motion(kWallPiston, piston_motion);  // callbacks are not saved
    StateReader saved = control.case_state();
    observer.load(saved);
    saved.expect_end();
    if (vtk) vtk->continue_from(sim);
    progress.count_from(sim.step_count());  // its percentage and time left: of the whole run
  } else {
    observer.sample(sim);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();
  try {
    run_steps(sim, r.steps, observers, control, [&](StateWriter& w) { observer.save(w); });
  } catch (const InstabilityError& e) {
    observer.sample(sim);  // the state the engine stopped at, as the partial samples' last row
    throw InstabilityError(report_failure(spec, path, sim, observer.samples, e.what()));
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() +
                  control.wall_seconds_before();  // and the sessions before a resume
  r.cpu_time_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  r.particle_steps_per_s = static_cast<double>(r.particles) * static_cast<double>(r.steps) / std::max(r.wall_time_s, 1e-9);
  r.particles_final = sim.particles().size();
  r.samples = std::move(observer.samples);
  for (const auto& sm : r.samples) {
    r.max_overlap_fraction = std::max(r.max_overlap_fraction, sm.max_overlap_fraction);
    if (sm.piston_pressure_Pa > r.peak_pressure_Pa) r.peak_pressure_Pa = sm.piston_pressure_Pa, r.peak_time_s = sm.time_s;
  }
  r.stages = observer.stages;
  auto& st = r.stages;
  for (int k = 0; k < 3; ++k) {
    for (int b = 0; b < 5; ++b) {
      const double n = st.velocity_profile_particles[k][b];
      st.velocity_profile[k][b] = n > 0 ? st.velocity_profile[k][b] / n : std::nan("");
    }
    if (st.samples[k] <= 0) continue;
    st.pressure_Pa[k] /= st.samples[k];
    for (int c2 = 0; c2 < 5; ++c2) st.contacts[k][c2] /= st.samples[k];
    st.cap_wall_force_share[k] /= st.samples[k];
    for (auto* a : {&st.layer_share_of_wall_axial_force, &st.layer_yield_force_N, &st.layer_viscous_force_N,
                    &st.layer_band_particles, &st.layer_reach_through, &st.layer_wetted_area_m2})
      (*a)[k] /= st.samples[k];
  }
  if (spec.energy_audit) {  // over the horizontal stage: its first to its last sample
    const PumpSample* first = nullptr;
    const PumpSample* last = nullptr;
    for (const auto& sm : r.samples)
      if (sm.stage == 0) {
        if (first == nullptr) first = &sm;
        last = &sm;
      }
    if (first != nullptr && last != first) {
      auto& a = r.energy_audit;
      a.piston_work_J = last->piston_work_J - first->piston_work_J;
      a.layer_dissipation_J = last->layer_dissipation_J - first->layer_dissipation_J;
      a.contact_dissipation_J = -(last->contact_work_J - first->contact_work_J);
      a.kinetic_change_J = last->kinetic_energy_J - first->kinetic_energy_J;
      a.potential_change_J = last->potential_energy_J - first->potential_energy_J;
      a.closure = (a.layer_dissipation_J + a.contact_dissipation_J + a.kinetic_change_J + a.potential_change_J) /
                      a.piston_work_J -
                  1.0;
    }
  }
  r.horizontal_loss_Pa_per_m = st.pressure_Pa[0] / spec.setup.plug_length_m;
  for (int c2 = 0; c2 < 5; ++c2)
    r.bend_rise_percent[c2] = st.samples[1] > 0 && st.contacts[0][c2] > 0
                                  ? 100.0 * (st.contacts[1][c2] / st.contacts[0][c2] - 1.0)
                                  : std::numeric_limits<double>::quiet_NaN();  // no bend stage (or none in it)

  if (!spec.out_dir.empty()) write_pump_outputs(spec, r);
  return r;
}

void write_pump_outputs(const PumpCaseSpec& spec, const PumpResult& r) {
  const double v = spec.setup.piston_speed_m_s;
  ensure_directory(spec.out_dir);
  write_file_atomic(join_path(spec.out_dir, "pressure.csv"), pump_samples_csv(r.samples));
  // Left by an earlier failed run into the same folder: no longer true.
  std::error_code ignored;
  std::filesystem::remove(join_path(spec.out_dir, "pressure.partial.csv"), ignored);
  std::filesystem::remove(join_path(join_path(spec.out_dir, "vtk"), "plug_failed.vtk"), ignored);
  PlotSpec plot;
  plot.title = fmt::format("Pumping pressure, mix {}, piston {} m/s (reduced DEM; cf. Figure 18)", spec.setup.mix_id, v);
  plot.x_label = "time (s)";
  plot.y_label = "pressure on the piston (MPa)";
  plot.key_position = "top left";
  const char* names[] = {"horizontal", "bend", "vertical"};
  PlotSeries startup{"start-up", {}, {}, "lines", 7};
  std::array<PlotSeries, 3> by_stage;
  for (int k = 0; k < 3; ++k) by_stage[k] = {names[k], {}, {}, "points", 7};
  for (const auto& s : r.samples) {
    PlotSeries* target = s.stage < 0 ? &startup : &by_stage[s.stage];
    target->x.push_back(s.time_s);
    target->y.push_back(units::pa_to_mpa(s.piston_pressure_Pa));
  }
  plot.series.push_back(startup);
  for (auto& s : by_stage)
    if (!s.x.empty()) plot.series.push_back(s);
  render_plot(plot, join_path(spec.out_dir, "pressure"));
  PlotSpec cp;
  cp.title = fmt::format("Contact numbers by pair type, mix {} (cf. Figures 20-22)", spec.setup.mix_id);
  cp.x_label = "time (s)";
  cp.y_label = "contacts";
  for (int c2 = 0; c2 < 5; ++c2) {
    PlotSeries s{counted_pair_name(c2), {}, {}, "lines", 7};
    for (const auto& sm : r.samples) {
      s.x.push_back(sm.time_s);
      s.y.push_back(static_cast<double>(sm.contacts[c2]));
    }
    cp.series.push_back(s);
  }
  cp.log_y = true;
  bool any_contact = false;  // none by type (an imported LIGGGHTS run): no plot
  for (const auto& sm : r.samples)
    for (long n : sm.contacts) any_contact = any_contact || n > 0;
  if (any_contact) render_plot(cp, join_path(spec.out_dir, "contacts"));
  write_file_atomic(join_path(spec.out_dir, "summary.json"), pump_summary_json(spec, r));
}

std::string pump_summary_json(const PumpCaseSpec& spec, const PumpResult& r) {
  using nlohmann::json;
  const char* names[] = {"horizontal", "bend", "vertical"};
  json stage_p, contacts, profile, share, samples;
  for (int k = 0; k < 3; ++k) {
    stage_p[names[k]] = r.stages.samples[k] > 0 ? json(units::pa_to_mpa(r.stages.pressure_Pa[k])) : json(nullptr);
    json c;
    for (int p = 0; p < 5; ++p) c[counted_pair_name(p)] = r.stages.contacts[k][p];
    contacts[names[k]] = c;
    json bins = json::array();
    for (double u : r.stages.velocity_profile[k]) bins.push_back(std::isfinite(u) ? json(u) : json(nullptr));
    profile[names[k]] = bins;
    share[names[k]] = r.stages.cap_wall_force_share[k];
    samples[names[k]] = r.stages.samples[k];
  }
  json layer_stage;
  for (int k = 0; k < 3; ++k) {
    if (r.stages.samples[k] <= 0) {
      layer_stage[names[k]] = nullptr;
      continue;
    }
    layer_stage[names[k]] = {{"share_of_pipe_axial_force", r.stages.layer_share_of_wall_axial_force[k]},
                             {"yield_force_N", r.stages.layer_yield_force_N[k]},
                             {"viscous_force_N", r.stages.layer_viscous_force_N[k]},
                             {"band_particles", r.stages.layer_band_particles[k]},
                             {"reach_through_particles", r.stages.layer_reach_through[k]},
                             {"wetted_area_m2", r.stages.layer_wetted_area_m2[k]}};
  }
  const PipeLayerSpec& ls = spec.setup.layer;
  json wall_law = {{"law", ls.enabled ? "lubricating layer" : "Coulomb friction"}};
  if (ls.enabled)
    wall_law.update({{"thickness_m", ls.thickness_m},
                     {"patch_m", ls.patch_m},
                     {"regularisation_speed_m_s", ls.regularisation_speed_m_s},
                     {"cap_reach_through", ls.cap_reach_through},
                     {"reach_through_gap_fraction", ls.reach_through_gap_fraction},
                     {"bulk_yield_factor", ls.bulk_yield_factor},
                     {"at_centre", ls.at_centre},
                     {"by_stage", layer_stage}});
  const auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  const auto& ea = r.energy_audit;
  json audit = spec.energy_audit ? json{{"stage", "horizontal"},
                                        {"piston_work_J", num(ea.piston_work_J)},
                                        {"layer_dissipation_J", num(ea.layer_dissipation_J)},
                                        {"contact_dissipation_J", num(ea.contact_dissipation_J)},
                                        {"kinetic_energy_change_J", num(ea.kinetic_change_J)},
                                        {"potential_energy_change_J", num(ea.potential_change_J)},
                                        {"closure", num(ea.closure)}}
                                 : json(nullptr);
  json rise;
  for (int p = 0; p < 5; ++p)
    rise[counted_pair_name(p)] = std::isfinite(r.bend_rise_percent[p]) ? json(r.bend_rise_percent[p]) : json(nullptr);
  json j = {
      {"mix", spec.setup.mix_id},
      {"piston_speed_m_s", spec.setup.piston_speed_m_s},
      {"reduction", r.reduction},
      {"plug_length_m", spec.setup.plug_length_m},
      {"piston_start_m", spec.setup.piston_start_m},
      {"wall_surface_energy_scale", spec.setup.wall_surface_energy_scale},
      {"horizontal_loss_MPa_per_m", units::pa_to_mpa(r.horizontal_loss_Pa_per_m)},
      {"stage_mean_pressure_MPa", stage_p},
      {"stage_samples", samples},
      {"contacts", contacts},
      {"contact_rise_in_bend_percent", rise},
      {"velocity_profile_axial_over_piston_speed",
       {{"radial_bins_r_over_R", {0.1, 0.3, 0.5, 0.7, 0.9}}, {"by_stage", profile}}},
      {"wall_normal_force_share_CAP", share},
      {"wall_law", wall_law},
      {"peak_pressure", {{"pressure_MPa", units::pa_to_mpa(r.peak_pressure_Pa)}, {"time_s", r.peak_time_s}}},
      {"energy_audit", audit},
      {"particles", r.particles},
      {"particles_final", r.particles_final},
      {"steps", r.steps},
      {"time_step_s", r.time_step_s},
      {"wall_time_s", r.wall_time_s},
      {"cpu_time_s", r.cpu_time_s},
      {"piston_ramp_s", spec.piston_ramp_s},
      {"rayleigh_safety", spec.rayleigh_safety},
      {"max_overlap_fraction", r.max_overlap_fraction},
      {"particle_steps_per_s", r.particle_steps_per_s},
      {"front_at_bend_s", r.front_at_bend_s},
      {"tail_leaves_bend_s", r.tail_leaves_bend_s},
  };
  return j.dump(2) + "\n";
}

}  // namespace pumpsim::dem
