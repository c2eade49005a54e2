#include "models/dem/cases/bench.hpp"

#include <chrono>
#include <ctime>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <stdexcept>

#include "models/dem/engine/simulation.hpp"
#include "models/dem/output/progress.hpp"
#include "src/core/errors.hpp"

namespace pumpsim::dem {

namespace {

MaterialSet bench_materials(bool cohesion_and_rolling) {
  MaterialSet mats;
  const ElasticMaterial glass{"bench glass", 2500, 5e7, 0.25};
  mats.phases = {glass};
  mats.walls = {glass};  // LIGGGHTS primitive walls use the particles' type 1
  InteractionCoefficients c;
  c.restitution = 0.3;
  c.static_friction = 0.18;
  c.rolling_friction = cohesion_and_rolling ? 0.08 : 0.0;
  c.cohesion_energy_density_J_m3 = cohesion_and_rolling ? 5e4 : 0.0;
  mats.set_pair(0, 0, c);
  mats.set_wall_pair(0, 0, c);
  return mats;
}

ContactModel bench_model(bool cohesion_and_rolling) {
  ContactModel m;
  m.rolling = cohesion_and_rolling ? RollingLaw::Cdt : RollingLaw::None;
  m.cohesion = cohesion_and_rolling ? CohesionLaw::Sjkr : CohesionLaw::None;
  return m;
}

Simulation settle_bed(const BenchInput& in, double& seconds) {
  SimulationConfig cfg;
  cfg.time_step_s = 2.5e-5;
  cfg.threads = in.threads;
  cfg.skin_fraction = 0.0008 / 0.004;  // LIGGGHTS: neighbor 0.0008 bin
  Simulation sim(bench_materials(true), bench_model(true), cfg);
  sim.add_wall(make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}));
  sim.add_wall(make_cylinder("tube", 0, {0, 0, 0}, {0, 0, 1}, 0.05, 0.0));
  std::mt19937_64 rng(15485863);
  std::uniform_real_distribution<double> jitter(-0.00015, 0.00015);
  const double a = 0.0084;
  std::int64_t placed = 0;
  for (int k = 1; placed < in.particles; ++k) {
    const double z = k * a;
    if (z > 10.0) throw std::invalid_argument("bench: too many particles for the 100 mm tube");
    for (int i = -5; i <= 5 && placed < in.particles; ++i)
      for (int j = -5; j <= 5 && placed < in.particles; ++j) {
        const double x = i * a, y = j * a;
        if (x * x + y * y >= 0.0455 * 0.0455) continue;
        sim.add_particle({x + jitter(rng), y + jitter(rng), z + jitter(rng)}, {}, 0.004, 0);
        ++placed;
      }
  }
  sim.initialize();
  ProgressObserver progress("settling", in.settle_steps);
  const auto start = std::chrono::steady_clock::now();
  std::vector<Observer*> obs;
  if (in.progress) obs.push_back(&progress);
  sim.run(in.settle_steps, obs);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sim;
}

// The bed of a LIGGGHTS dump (ITEM: ATOMS id x y z vx vy vz omegax omegay omegaz radius), in
// the settle's set-up (walls, skin); contact histories start at zero (a dump does not hold them).
Simulation bed_from_liggghts_dump(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(path, 0, 0, "cannot open the LIGGGHTS dump");
  SimulationConfig cfg;
  cfg.time_step_s = 2.5e-5;
  cfg.skin_fraction = 0.0008 / 0.004;
  Simulation sim(bench_materials(true), bench_model(true), cfg);
  sim.add_wall(make_plane("floor", 0, {0, 0, 0}, {0, 0, 1}));
  sim.add_wall(make_cylinder("tube", 0, {0, 0, 0}, {0, 0, 1}, 0.05, 0.0));
  const std::string columns = "ITEM: ATOMS id x y z vx vy vz omegax omegay omegaz radius";
  std::string line;
  int number = 0;
  bool atoms = false;
  while (std::getline(file, line)) {
    ++number;
    if (!atoms) {
      atoms = line.rfind(columns, 0) == 0;
      if (line.rfind("ITEM: ATOMS", 0) == 0 && !atoms)
        throw InputError(path, number, 1, "expected the columns '" + columns + "'");
      continue;
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream row(line);
    long long id = 0;
    double v[10];
    row >> id;
    for (double& value : v) row >> value;
    if (!row || !(v[9] > 0))
      throw InputError(path, number, 1, "expected 11 numbers: id x y z vx vy vz omegax omegay omegaz radius (> 0)");
    const std::size_t i = sim.add_particle({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[9], 0);
    sim.particles().angular_velocity[i] = {v[6], v[7], v[8]};
  }
  if (!atoms) throw InputError(path, 0, 0, "no '" + columns + "' section");
  sim.initialize();
  return sim;
}

}  // namespace

BenchResult run_bench(const BenchInput& in) {
  if (in.particles < 1 || in.steps < 1 || in.threads < 1)
    throw std::invalid_argument("bench: particles, steps and threads must be >= 1");
  BenchResult res;
  res.particles = in.particles;
  res.steps = in.steps;
  res.threads = in.threads;
  res.cohesion_and_rolling = in.cohesion_and_rolling;
  bool loaded = false;
  Simulation settled = [&] {
    if (!in.liggghts_dump_path.empty()) {
      loaded = true;
      return bed_from_liggghts_dump(in.liggghts_dump_path);
    }
    if (!in.state_path.empty() && std::ifstream(in.state_path).good()) {
      loaded = true;
      return Simulation::load(in.state_path);
    }
    return settle_bed(in, res.settle_seconds);
  }();
  if (loaded && static_cast<std::int64_t>(settled.particles().size()) != in.particles)
    throw std::invalid_argument("bench: the bed in " + (in.liggghts_dump_path.empty() ? in.state_path : in.liggghts_dump_path) +
                                " has " + std::to_string(settled.particles().size()) + " particles, not " + param("particles") + " " +
                                std::to_string(in.particles));
  if (!loaded && !in.state_path.empty()) settled.save(in.state_path);
  // The timed phase: the same bed with the chosen model, dt = 1e-5 s, keeping the contact
  // histories (tangential springs) of the settle, as LIGGGHTS's restart file does.
  SimulationConfig cfg = settled.config();
  cfg.time_step_s = 1e-5;
  cfg.threads = in.threads;
  Simulation sim = std::move(settled);
  sim.change_model(bench_materials(in.cohesion_and_rolling), bench_model(in.cohesion_and_rolling), cfg);
  sim.set_batched_contacts(in.batched_contacts);
  res.kernel = sim.kernel_variant();
  sim.step();  // the first step (a list build if none was saved) outside the timed loop
  ProgressObserver progress("bench", in.steps);
  std::vector<Observer*> obs;
  if (in.progress) obs.push_back(&progress);
  const auto builds_before = sim.neighbour_builds();
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  sim.run(in.steps, obs);
  res.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  res.time_step_s = sim.time_step_s();
  res.particle_steps_per_second = static_cast<double>(in.particles) * static_cast<double>(in.steps) / res.wall_seconds;
  res.contacts_per_particle = 2.0 * static_cast<double>(sim.contact_count()) / static_cast<double>(in.particles);
  double zm = 0, m = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    zm += sim.particles().position[i].z * sim.particles().mass[i];
    m += sim.particles().mass[i];
  }
  res.centre_of_mass_z_m = zm / m;
  res.bed_height_m = 2 * res.centre_of_mass_z_m;
  res.kinetic_energy_J = sim.kinetic_energy_J();
  res.neighbour_builds = sim.neighbour_builds() - builds_before;
  res.neighbours_per_particle = static_cast<double>(sim.neighbour_count()) / static_cast<double>(in.particles);
  return res;
}

}  // namespace pumpsim::dem
