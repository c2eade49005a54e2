// The step (LAMMPS's Verlet::run): velocity Verlet for translation and rotation, the walls moved,
// the neighbour list rebuilt when a sphere has moved beyond half the skin, the forces (with the
// second half-kick), the stability checks; and the diagnostics read between steps.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "models/dem/engine/simulation_impl.hpp"

namespace pumpsim::dem {

// One step:
//   first half-kick and drift (free spheres, then clumps; the Verlet-skin check rides along)
//   walls moved (their motion callbacks, or their velocities)
//   neighbour list rebuilt when a sphere has moved more than half the skin
//   forces: contacts, the lubricating layer, gravity; the free spheres' second half-kick
//   clumps' second half-kick
//   stability checks
void Simulation::step() {
  auto& im = *impl_;
  if (!im.initialized) initialize();
  if (step_count_ == 0 && !im.list.valid) {  // forces at t = 0 for the first half kick
    rebuild_neighbours();
    compute_forces();
  }
  integrate_first_half();
  time_ += dt_;
  move_walls();
  if (im.moved_beyond_skin) rebuild_neighbours();
  // run() may ask for the next step's first half-kick now (kick_ahead), unless this step ends with
  // the stability check, which reads the velocities at the full step.
  const bool ahead = im.kick_ahead;
  const int every = config_.stability_check_interval;
  im.kick_ahead = ahead && !(every > 0 && (step_count_ + 1) % every == 0);
  im.kick_after_forces = true;
  compute_forces();
  im.kick_after_forces = false;
  im.kick_ahead = ahead;
  integrate_clumps_second_half();
  ++step_count_;
  check_stability();
}

void Simulation::step(bool next_unread) {
  impl_->kick_ahead = next_unread;
  try {
    step();
  } catch (...) {
    impl_->kick_ahead = false;
    throw;
  }
  impl_->kick_ahead = false;
}

bool Simulation::half_step_on() const { return impl_->first_kick_done; }

bool next_step_unread(const std::vector<Observer*>& observers, std::int64_t step) {
  for (const auto* o : observers)
    if (o->reads_particles_after(step)) return false;
  return true;
}

void Simulation::run(std::int64_t steps, const std::vector<Observer*>& observers) {
  // When no observer reads the particles after a step that another follows, that step's second
  // half-kick and the next one's first go in one pass (the same bits: Observer::reads_particles_after).
  for (std::int64_t s = 0; s < steps; ++s) {
    step(s + 1 < steps && next_step_unread(observers, step_count_ + 1));
    for (auto* o : observers) o->on_step(*this);
  }
  for (auto* o : observers) o->on_finish(*this);
}

// Each wall by its motion callback, or by its velocities.
void Simulation::move_walls() {
  auto& im = *impl_;
  for (std::size_t iw = 0; iw < walls_.size(); ++iw) {
    Wall& w = walls_[iw];
    if (wall_motions_[iw]) {
      wall_motions_[iw](time_, w);
    } else {
      w.origin += w.velocity * dt_;
      const double wn = norm(w.angular_velocity);
      if (wn > 0) {
        const Vec3 k = w.angular_velocity * (1.0 / wn);
        w.axis = rotate(w.axis, k, wn * dt_);
        w.reference = rotate(w.reference, k, wn * dt_);
      }
    }
    im.wall_speed_seen = std::max(im.wall_speed_seen, norm(w.velocity));
  }
}

// Rebuilt when a particle has moved more than half the skin since the last build.
void Simulation::rebuild_neighbours() {
  auto& im = *impl_;
  ++builds_;
  im.list.build(particles_, im.skin + im.range, config_.threads, model_.normal == NormalLaw::Jkr, im.max_radius);
  im.wall_lists_valid = false;  // listed again from the new build positions (force_kernel.cpp)
}

void Simulation::integrate_first_half() {
  auto& p = particles_;
  auto& im = *impl_;
  const std::size_t n = p.size();
  if (im.first_kick_done) {  // by the last force evaluation (kick_ahead; free spheres only, no clumps)
    im.first_kick_done = false;
    return;  // moved_beyond_skin and sphere_rows_fresh set there
  }
  // The Verlet-skin check rides along: has a sphere moved more than half the skin since the build?
  const bool check = im.list.valid && im.list.position_at_build.size() == n;
  const double limit2 = im.skin_limit2();
  const Vec3* x0 = im.list.position_at_build.data();
  int moved = 0;
  // With the batched laws, the pair gather's rows of position and radius are written here too.
  const bool rows = im.batch != nullptr;
  if (rows) im.sphere_rows.resize(n);
  const HalfKickArrays arrays = half_kick_arrays(p, check ? x0 : nullptr, rows ? im.sphere_rows.data() : nullptr);
  const FirstHalfKick kick = im.first_half_kick;
  // Each thread the block of spheres the force kernel gave it in the last step: their forces and
  // velocities were written there, and stay in that core's cache.
#pragma omp parallel num_threads(config_.threads) reduction(| : moved)
  {
    const auto [begin, end] = im.kernel_block(static_cast<std::size_t>(omp_get_thread_num()),
                                              static_cast<std::size_t>(omp_get_num_threads()), n);
    if (kick(arrays, begin, end, dt_, limit2)) moved = 1;  // engine/half_kick.hpp
  }
  for (auto& c : im.clumps) {
    if (clump_first_half(c, p, dt_, check ? x0 : nullptr, limit2)) moved = 1;
    if (rows)
      for (const std::size_t i : c.members) im.sphere_rows[i] = {p.position[i].x, p.position[i].y, p.position[i].z, p.radius[i]};
  }
  im.sphere_rows_fresh = rows;
  im.moved_beyond_skin = !check || moved != 0;
}

// The free spheres had their second half-kick in the force kernel's last loop.
void Simulation::integrate_clumps_second_half() {
  for (auto& c : impl_->clumps) clump_second_half(c, particles_, dt_);
}

void Simulation::check_stability() {
  auto& im = *impl_;
  if (im.max_overlap_fraction > config_.max_overlap_fraction)
    throw InstabilityError(fmt::format(
        "unstable at t = {:.6g} s (step {}): an overlap reached {:.1f} % of a radius (limit {:.1f} %). "
        "The time step {:.3g} s is too large for the contact stiffness and speeds, or the particles "
        "are too soft for the load: lower the time step (Rayleigh safety factor {:.2f}), slow the walls, "
        "or raise Young's modulus.",
        time_, step_count_, 100 * im.max_overlap_fraction, 100 * config_.max_overlap_fraction, dt_,
        config_.rayleigh_safety));
  if (config_.stability_check_interval <= 0 || step_count_ % config_.stability_check_interval != 0) return;
  const auto& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const Vec3& v = p.velocity[i];
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z))
      throw InstabilityError(fmt::format(
          "unstable at t = {:.6g} s (step {}): particle {} has a non-finite position or velocity. "
          "Lower the time step (now {:.3g} s, Rayleigh {:.3g} s) or check the inputs (zero radius, mass).",
          time_, step_count_, p.id[i], dt_, rayleigh_dt_));
  }
  double mass = 0;
  for (double m : p.mass) mass += m;
  const double scale = im.energy_scale + 0.5 * mass * im.wall_speed_seen * im.wall_speed_seen;
  const double ke = kinetic_energy_J();
  if (scale > 0 && ke > config_.energy_blowup_factor * scale)
    throw InstabilityError(fmt::format(
        "unstable at t = {:.6g} s (step {}): kinetic energy {:.3g} J is {:.0f} times the energy the "
        "set-up can supply ({:.3g} J). Lower the time step (now {:.3g} s) or check wall motions.",
        time_, step_count_, ke, ke / scale, scale, dt_));
}

double Simulation::kinetic_energy_J() const {
  const auto& p = particles_;
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * norm2(p.velocity[i]) + 0.5 * p.inertia[i] * norm2(p.angular_velocity[i]);
  return e;
}
double Simulation::max_overlap_fraction() const { return impl_->max_overlap_fraction; }
LayerStepRecord Simulation::layer_record() const { return impl_->layer.last(); }
std::vector<Vec3> Simulation::layer_force_by_wall() const { return impl_->layer.force_on_particles_by_wall(); }
void Simulation::set_energy_audit(bool on) {
  impl_->audit = on;
  set_batched_contacts(impl_->batched_contacts);
}
double Simulation::contact_power_W() const { return impl_->contact_power; }
double Simulation::layer_power_W() const { return impl_->layer_power; }
std::int64_t Simulation::contact_count() const { return impl_->contacts; }
Simulation::NeighbourPairs Simulation::neighbour_pairs() const {
  const auto& list = impl_->list;
  const std::size_t n = particles_.size();
  if (!list.valid || list.row_start.size() != n + 1) return {};
  return {list.row_start.data(), list.neighbours.data(), n};
}
std::int64_t Simulation::neighbour_count() const {
  return static_cast<std::int64_t>(impl_->list.pairs());
}

}  // namespace pumpsim::dem
