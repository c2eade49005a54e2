// The speed benchmark shared with LIGGGHTS (bench/liggghts/in.settle, in.bench):
// glass spheres of 8 mm (2500 kg/m3, E = 5e7 Pa, nu = 0.25, e = 0.3, mu = 0.18, mu_r = 0.08 CDT,
// sjkr cohesion 5e4 J/m3) on a simple-cubic lattice of spacing 8.4 mm inside r < 45.5 mm, z from
// 6 mm (10,088 spheres fill 104 layers), jittered by +-0.15 mm, settled by gravity in a 100 mm
// cylinder on a floor (32,000 steps of 2.5e-5 s), then timed for a number of steps of 1e-5 s.
#pragma once
#include <cstdint>
#include <string>

namespace pumpsim::dem {

struct BenchInput {
  std::int64_t particles = 10088;
  std::int64_t steps = 20000;
  std::int64_t settle_steps = 32000;
  int threads = 1;
  bool cohesion_and_rolling = true;  // false: hertz + mindlin only (--no-cohesion)
  std::string state_path;            // settled bed: loaded if the file exists, else saved there
  // Or LIGGGHTS's own settled bed: a `write_dump ... custom id x y z vx vy vz omegax omegay omegaz
  // radius` text dump of its settled.restart (the sanity check: both codes on the same bed).
  std::string liggghts_dump_path;
  bool progress = false;
  bool batched_contacts = true;         // false: the scalar contact loop (--scalar-contacts)
};

struct BenchResult {
  std::int64_t particles = 0, steps = 0;
  int threads = 1;
  bool cohesion_and_rolling = true;
  double time_step_s = 0;
  double settle_seconds = 0;        // wall-clock time of the settling phase (0 when loaded)
  double wall_seconds = 0;          // wall-clock time of the timed phase
  double cpu_seconds = 0;           // process CPU time of the timed phase (all threads)
  double particle_steps_per_second = 0;
  double contacts_per_particle = 0; // 2 x particle-particle contacts / particles (LIGGGHTS contact/atom)
  double centre_of_mass_z_m = 0;    // LIGGGHTS's xcm(all,z)
  double bed_height_m = 0;          // 2 x centre of mass height (a uniform bed)
  double kinetic_energy_J = 0;
  std::int64_t neighbour_builds = 0;  // during the timed phase
  double neighbours_per_particle = 0;  // Verlet-list pairs / particles at the end (LIGGGHTS: "Ave neighs/atom")
  std::string kernel;            // Simulation::kernel_variant()
};

BenchResult run_bench(const BenchInput& input);

}  // namespace pumpsim::dem
