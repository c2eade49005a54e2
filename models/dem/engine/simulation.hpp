// The DEM engine: spheres, walls, materials mixed into pair parameters, a contact model chosen
// once, a linked-cell neighbour list with a Verlet skin, velocity Verlet for translation and
// rotation, gravity, OpenMP with results identical for the same input and thread count.
//
//   MaterialSet materials;  materials.phases = {glass};  materials.walls = {steel};
//   materials.set_pair(0, 0, {0.3, 0.18, 0.08});  materials.set_wall_pair(0, 0, {...});
//   Simulation sim(materials, ContactModel{}, SimulationConfig{});
//   sim.add_wall(make_plane("floor", 0, {0,0,0}, {0,0,1}));
//   sim.add_particle({0,0,0.01}, {}, 0.004, 0);   // phase 0: an index into materials.phases
//   sim.initialize();            // mixes parameters, picks the time step, checks combinations
//   sim.run(10000);              // or sim.step() in a loop, reading sim.particles() between
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/dem/contact/lubricating_layer.hpp"
#include "models/dem/contact/mixing.hpp"
#include "models/dem/contact/registry.hpp"
#include "models/dem/engine/particles.hpp"
#include "models/dem/engine/wall_layer.hpp"
#include "models/dem/engine/walls.hpp"

namespace pumpsim::dem {

// Materials per phase and per wall, and the coefficients per pair (MP-MP, MP-CAP, CAP-CAP,
// MP-wall, CAP-wall: the paper's five groups, section 2.3).
struct MaterialSet {
  std::vector<ElasticMaterial> phases;  // index = Particles::phase
  std::vector<ElasticMaterial> walls;   // index = Wall::material
  // Coefficients, symmetric for phase pairs; set them after filling phases/walls.
  void set_pair(int phase_a, int phase_b, const InteractionCoefficients& c);
  void set_wall_pair(int phase, int wall_material, const InteractionCoefficients& c);
  const InteractionCoefficients& pair(int phase_a, int phase_b) const;
  const InteractionCoefficients& wall_pair(int phase, int wall_material) const;

  std::vector<InteractionCoefficients> pair_table;       // phases x phases
  std::vector<InteractionCoefficients> wall_pair_table;  // phases x walls

  // The lubricating layer per (phase, wall material) (contact/lubricating_layer.hpp,
  // engine/wall_layer.hpp); empty or all off: Coulomb friction at every wall, as without it.
  // Where a layer is on and its class does not reach through, the wall pair's friction is off.
  void set_wall_layer(int phase, int wall_material, const LubricatingLayerLaw& law);
  std::vector<LubricatingLayerLaw> wall_layer_table;  // phases x walls
  double layer_patch_m = kDefaultLayerPatch_m;        // wall patch size of the layer
  // The layer's point of action: false, each particle's point nearest the wall with that point's
  // velocity (rotation included; the layer's force has a torque); true, the centre with the
  // centre's velocity and no torque (what LIGGGHTS's fix addforce can do: the exported deck).
  bool layer_at_centre = false;
};

struct SimulationConfig {
  Vec3 gravity_m_s2{0, 0, -9.81};
  // Time step: fixed when > 0, else safety * min Rayleigh time step over the particles.
  double time_step_s = 0;
  double rayleigh_safety = 0.2;
  // Neighbour search: Verlet skin as a fraction of the largest radius (rebuilt when a particle has
  // moved more than half the skin since the last build).
  double skin_fraction = 0.2;
  int threads = 1;  // OpenMP threads; results are identical for the same input and count
  // Stability: stop when an overlap exceeds this fraction of the smaller radius, ...
  double max_overlap_fraction = 0.2;
  // ... or when the kinetic energy exceeds this factor times the energy scale (initial kinetic +
  // potential energy of the bed height + kinetic energy at the fastest wall's speed + kinetic
  // energy at energy_reference_speed, so that a set-up at rest without gravity has a scale).
  double energy_blowup_factor = 1e3;
  double energy_reference_speed_m_s = 1.0;
  int stability_check_interval = 100;  // steps between NaN / energy checks
};

// Thrown when a run becomes unstable; the message says what happened and what to change.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation;
// Observers are driven step by step by run() (or by the caller after each step()).
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_step(const Simulation& sim) = 0;
  // Whether on_step after the step that brings the step count to `step` reads the particles'
  // positions, velocities, forces or torques (their number, the time, the step count, the walls'
  // forces and the contact count are always right). Where no observer does and another step
  // follows, Simulation::run gives that step's second half-kick and the next one's first in one
  // pass, so the particles are then half a step on. The default: it reads them.
  virtual bool reads_particles_after(std::int64_t step) const {
    (void)step;
    return true;
  }
  virtual void on_finish(const Simulation& sim) { (void)sim; }
};
// Whether no observer reads the particles after the step that brings the step count to `step`.
bool next_step_unread(const std::vector<Observer*>& observers, std::int64_t step);

class Simulation {
 public:
  Simulation(MaterialSet materials, ContactModel model, SimulationConfig config);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;

  // Set-up. add_particle computes mass and inertia (solid sphere) from the phase's density.
  std::size_t add_particle(const Vec3& position, const Vec3& velocity, double radius, int phase);
  std::size_t add_wall(const Wall& wall, WallMotion motion = nullptr);
  // Bonds the given particles into one rigid clump (the paper's bonded triplet, section 2.3.3).
  int add_clump(const std::vector<std::size_t>& members);
  // Removes particles for which keep(i) is false (e.g. those that left the pipe); not clumps.
  void remove_particles(const std::function<bool(std::size_t)>& keep);
  // Mixes pair parameters, checks the contact model, picks the time step; call once after set-up
  // (and again after adding particles of a new size, to refresh the time step when automatic).
  void initialize();

  // Swaps the materials, contact model and configuration of a set-up or running simulation (the
  // bench's timed phase after its settle), keeping particles, walls, time, the contact histories
  // and the neighbour list (rebuilt, histories carried, if the list's reach changes). The time
  // step follows the new configuration. The next step's first half-kick uses the last forces.
  void change_model(MaterialSet materials, ContactModel model, SimulationConfig config);

  // One velocity-Verlet step. Throws InstabilityError.
  void step();
  // The same, told whether another step follows before anything reads the particles (the
  // observers' reads_particles_after): then this step's second half-kick and the next one's first
  // may go in one pass, and until that step the particles stand half a step on (half_step_on()).
  // The same bits as step() one step at a time. (An InstabilityError after such a step leaves the
  // particles half a step on.)
  void step(bool next_unread);
  bool half_step_on() const;
  // n steps, calling each observer after every step, and on_finish at the end.
  void run(std::int64_t steps, const std::vector<Observer*>& observers = {});

  // State.
  const Particles& particles() const { return particles_; }
  Particles& particles() { return particles_; }
  const std::vector<Wall>& walls() const { return walls_; }
  Wall& wall(std::size_t i) { return walls_[i]; }
  void set_wall_motion(std::size_t i, WallMotion motion);
  double time_s() const { return time_; }
  std::int64_t step_count() const { return step_count_; }
  double time_step_s() const { return dt_; }
  double rayleigh_time_step_s() const { return rayleigh_dt_; }  // before the safety factor
  const SimulationConfig& config() const { return config_; }
  const ContactModel& contact_model() const { return model_; }
  const MaterialSet& materials() const { return materials_; }
  const PairParameters& pair_parameters(int phase_a, int phase_b) const;
  const PairParameters& wall_pair_parameters(int phase, int wall_material) const;
  void set_gravity(const Vec3& g) { config_.gravity_m_s2 = g; }
  // Without EPSD the sphere-sphere and sphere-wall laws run vectorised over batches
  // (engine/contact_batch.hpp); off: the scalar loops, for comparison (the same forces to round-off).
  // Not saved; on by default.
  void set_batched_contacts(bool on);
  // Rest bonds (contact/rest_bond.hpp): the sphere-sphere contacts found touching in the next
  // force evaluation are bonded, with surface_energy_scale (>= 1) x their surface energy until they
  // break; needs JKR. The contacts then run in the scalar loops. Saved with the state.
  void bond_touching_pairs(double surface_energy_scale);
  std::int64_t bonded_pairs() const;  // listed pairs bonded now
  // Which compiled variant the batched laws run here ("x86-64-v4", "x86-64-v3", "baseline"), or
  // "scalar" when the laws are not batched.
  const char* kernel_variant() const;

  // The lubricating layer's last step (all zero without a layer), and its force on the particles
  // by wall (empty without a layer).
  LayerStepRecord layer_record() const;
  std::vector<Vec3> layer_force_by_wall() const;
  // Energy audit: while on, the contact laws run in their scalar loops (the same forces to
  // round-off) and contact_power_W() is the power of every contact force and rolling torque on the
  // relative motion at its contact, summed over pairs and wall contacts (W, <= 0 when contacts
  // dissipate; it also holds the rate of change of the elastic energy they store).
  void set_energy_audit(bool on);
  double contact_power_W() const;
  // The layer's dissipation rate, time-centred as contact_power_W (audit only; >= 0 in practice).
  double layer_power_W() const;

  // Diagnostics.
  double kinetic_energy_J() const;      // translational + rotational
  double max_overlap_fraction() const;  // last step: max overlap / smaller radius
  std::int64_t contact_count() const;   // particle-particle contacts with force, last step
  std::int64_t neighbour_builds() const { return builds_; }
  std::int64_t neighbour_count() const;  // pairs (j > i) in the current Verlet list
  // The Verlet list's pairs (j > i), row i holding its j's: between steps every pair of spheres
  // within r_i + r_j (plus the laws' reach) of each other is among them. Empty before the first step.
  struct NeighbourPairs {
    const std::int32_t* row_start = nullptr;  // spheres + 1 entries: row i is [row_start[i], row_start[i + 1])
    const std::int32_t* neighbours = nullptr;
    std::size_t spheres = 0;
  };
  NeighbourPairs neighbour_pairs() const;

  // Full state to / from a binary file (particles, walls' poses and velocities, contact
  // histories, time, step): a run saved and loaded continues bit-identically. Wall motion
  // callbacks are not saved (set them again after load). save() writes atomically.
  void save(const std::string& path) const;
  static Simulation load(const std::string& path);

 private:
  // The private state and the step's parts, each in its own file of models/dem/engine:
  // simulation_impl.hpp (Impl), setup.cpp, simulation.cpp (the step), neighbour_list.cpp,
  // force_kernel.cpp (compute_forces), clumps.cpp, state_file.cpp (save / load).
  struct Impl;
  void compute_forces();
  void rebuild_neighbours();
  void move_walls();
  void check_stability();
  void integrate_first_half();  // and the Verlet-skin displacement check
  void integrate_clumps_second_half();
  void audit_time_centring();

  MaterialSet materials_;
  ContactModel model_;
  SimulationConfig config_;
  Particles particles_;
  std::vector<Wall> walls_;
  std::vector<WallMotion> wall_motions_;
  double time_ = 0, dt_ = 0, rayleigh_dt_ = 0;
  std::int64_t step_count_ = 0, builds_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pumpsim::dem
