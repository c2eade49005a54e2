#include "models/dem/engine/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "models/dem/contact/pair_kernel.hpp"
#include "models/dem/engine/pair_batch.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

// ---------------------------------------------------------------------------------------------
// Materials

static std::size_t checked_index(int a, int b, std::size_t nb, std::size_t na, const char* what) {
  if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= na || static_cast<std::size_t>(b) >= nb)
    throw std::invalid_argument(fmt::format("{} ({}, {}) is not defined: {} x {} known", what, a, b, na, nb));
  return static_cast<std::size_t>(a) * nb + static_cast<std::size_t>(b);
}

void MaterialSet::set_pair(int a, int b, const InteractionCoefficients& c) {
  pair_table.resize(phases.size() * phases.size());
  pair_table[checked_index(a, b, phases.size(), phases.size(), "phase pair")] = c;
  pair_table[checked_index(b, a, phases.size(), phases.size(), "phase pair")] = c;
}
void MaterialSet::set_wall_pair(int phase, int wall_material, const InteractionCoefficients& c) {
  wall_pair_table.resize(phases.size() * walls.size());
  wall_pair_table[checked_index(phase, wall_material, walls.size(), phases.size(), "phase-wall pair")] = c;
}
const InteractionCoefficients& MaterialSet::pair(int a, int b) const {
  const auto k = checked_index(a, b, phases.size(), phases.size(), "phase pair");
  if (k >= pair_table.size()) throw std::invalid_argument("phase pair coefficients were never set");
  return pair_table[k];
}
const InteractionCoefficients& MaterialSet::wall_pair(int phase, int wall_material) const {
  const auto k = checked_index(phase, wall_material, walls.size(), phases.size(), "phase-wall pair");
  if (k >= wall_pair_table.size()) throw std::invalid_argument("phase-wall coefficients were never set");
  return wall_pair_table[k];
}

// ---------------------------------------------------------------------------------------------
// Private state

struct Clump {
  std::vector<std::size_t> members;
  std::vector<Vec3> offsets;  // member centre minus centre of mass, world frame
  double mass = 0;
  Vec3 centre, velocity, angular_momentum, angular_velocity, force, torque;
};

struct Simulation::Impl {
  std::vector<PairParameters> pair_params;  // phases x phases
  std::vector<PairParameters> wall_params;  // phases x wall materials
  std::size_t n_phases = 0, n_wall_materials = 0;
  double max_radius = 0, skin = 0, range = 0;  // range: largest JKR reach beyond contact
  // Half neighbour list (j > i) in compressed rows, with the contact histories.
  std::vector<std::int32_t> row_start, neighbours;
  std::vector<Vec3> shear, rolling;
  // Under JKR, R*^(1/3) of each listed pair and R^(1/3) of each sphere (its R* on a wall), filled
  // with the list: the radii do not change, so the kernel needs no cube root.
  std::vector<double> pair_cbrt_r_star, cbrt_radius;
  std::vector<Vec3> position_at_build;
  bool list_valid = false;
  // Sphere-wall histories, index i * n_walls + w, and whether each may be non-zero (it was a
  // candidate last step), so that only those are zeroed when the sphere leaves the wall; emptied
  // where the histories are resized or reordered (then all are taken as possibly non-zero).
  std::vector<Vec3> wall_shear, wall_rolling;
  std::vector<std::uint8_t> wall_listed;
  // Per-thread accumulation, reduced in thread order (deterministic for a given thread count).
  // With threads: each thread's block of spheres [begin, end), and its halo [end, top), the
  // spheres past its block its pairs reach (j > i), whose sums it keeps apart (halo_*).
  std::vector<std::size_t> thread_end, thread_top;
  std::vector<std::vector<Vec3>> halo_force, halo_torque, thread_wall_force, thread_wall_torque;
  std::vector<std::vector<std::int32_t>> halo_count;
  double max_overlap_fraction = 0;
  std::int64_t contacts = 0;
  std::vector<Clump> clumps;
  double energy_scale = 0, wall_speed_seen = 0;
  bool initialized = false;
  bool kick_after_forces = false;  // the kernel's last loop does the second half-kick (step())
  bool moved_beyond_skin = false;  // set by the first half-kick: a sphere moved > skin / 2
  using Kernel = void (*)(Simulation&);
  Kernel kernel = nullptr;
  PairBatchFunction batch = nullptr;  // the pair laws over a batch, when batched_laws()
  WallBatchFunction wall_batch = nullptr;  // and the wall laws
  PairParameterColumns wall_columns;       // wall_params as columns
  std::vector<WallBatch> thread_wall_batch;
  PairParameterColumns pair_columns;  // pair_params as columns, for the batch
  bool batched_pairs = true;
  std::vector<PairBatch> thread_batch;

  template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C>
  static void force_kernel(Simulation& sim);
  // Sizes the JKR cube-root caches to the list (or empties them when `jkr` is false) ...
  void size_cube_roots(bool jkr, std::size_t n) {
    pair_cbrt_r_star.assign(jkr ? neighbours.size() : 0, 0.0);
    cbrt_radius.assign(jkr ? n : 0, 0.0);
  }
  // ... and fills those of spheres [begin, end) and of their rows.
  void fill_cube_roots(const Particles& p, std::size_t begin, std::size_t end) {
    if (cbrt_radius.empty()) return;
    for (std::size_t i = begin; i < end; ++i) {
      cbrt_radius[i] = std::cbrt(p.radius[i]);
      for (auto k = row_start[i]; k < row_start[i + 1]; ++k)
        pair_cbrt_r_star[k] = std::cbrt(effective_radius(p.radius[i], p.radius[neighbours[k]]));
    }
  }
  static Kernel select_kernel(const ContactModel& m);
};

Simulation::Simulation(MaterialSet materials, ContactModel model, SimulationConfig config)
    : materials_(std::move(materials)), model_(model), config_(config), impl_(std::make_unique<Impl>()) {
  check_contact_model(model_);
  if (config_.threads < 1) throw std::invalid_argument("threads must be at least 1");
}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

std::size_t Simulation::add_particle(const Vec3& x, const Vec3& v, double radius, int phase) {
  if (phase < 0 || static_cast<std::size_t>(phase) >= materials_.phases.size())
    throw std::invalid_argument(fmt::format("phase {} has no material ({} phases defined)", phase,
                                            materials_.phases.size()));
  if (!(radius > 0)) throw std::invalid_argument("particle radius must be > 0 m");
  auto& p = particles_;
  const double mass = materials_.phases[phase].density_kg_m3 * 4.0 / 3.0 * units::pi * radius * radius * radius;
  p.position.push_back(x);
  p.velocity.push_back(v);
  p.angular_velocity.push_back({});
  p.force.push_back({});
  p.torque.push_back({});
  p.radius.push_back(radius);
  p.mass.push_back(mass);
  p.inertia.push_back(0.4 * mass * radius * radius);  // solid sphere
  p.phase.push_back(static_cast<std::uint8_t>(phase));
  p.id.push_back(p.id.empty() ? 0 : p.id.back() + 1);
  p.clump.push_back(-1);
  p.contact_count.push_back(0);
  impl_->wall_shear.resize(p.size() * walls_.size());
  impl_->wall_rolling.resize(p.size() * walls_.size());
  impl_->wall_listed.clear();
  impl_->list_valid = false;
  return p.size() - 1;
}

std::size_t Simulation::add_wall(const Wall& wall, WallMotion motion) {
  if (wall.material < 0 || static_cast<std::size_t>(wall.material) >= materials_.walls.size())
    throw std::invalid_argument(fmt::format("wall '{}': material {} is not defined ({} wall materials)",
                                            wall.name, wall.material, materials_.walls.size()));
  const std::size_t old_w = walls_.size(), n = particles_.size();
  std::vector<Vec3> s(n * (old_w + 1)), r(n * (old_w + 1));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t w = 0; w < old_w; ++w) {
      s[i * (old_w + 1) + w] = impl_->wall_shear[i * old_w + w];
      r[i * (old_w + 1) + w] = impl_->wall_rolling[i * old_w + w];
    }
  impl_->wall_shear = std::move(s);
  impl_->wall_rolling = std::move(r);
  impl_->wall_listed.clear();
  walls_.push_back(wall);
  wall_motions_.push_back(std::move(motion));
  return walls_.size() - 1;
}

void Simulation::set_wall_motion(std::size_t i, WallMotion motion) { wall_motions_.at(i) = std::move(motion); }

// 3x3 symmetric solve by Cramer's rule (clump angular velocity from angular momentum).
static Vec3 solve3(const double a[3][3], const Vec3& b) {
  const double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
                     a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
                     a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  const double bx[3] = {b.x, b.y, b.z};
  double out[3];
  for (int c = 0; c < 3; ++c) {
    double m[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) m[r][k] = (k == c) ? bx[r] : a[r][k];
    out[c] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
              m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) / det;
  }
  return {out[0], out[1], out[2]};
}

static Vec3 clump_angular_velocity(const Clump& c, const Particles& p) {
  double inertia[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (std::size_t k = 0; k < c.members.size(); ++k) {
    const std::size_t i = c.members[k];
    const Vec3& r = c.offsets[k];
    const double rr[3] = {r.x, r.y, r.z};
    const double r2 = norm2(r);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) inertia[a][b] += p.mass[i] * ((a == b ? r2 : 0) - rr[a] * rr[b]) + (a == b ? p.inertia[i] : 0);
  }
  return solve3(inertia, c.angular_momentum);
}

int Simulation::add_clump(const std::vector<std::size_t>& members) {
  if (members.size() < 2) throw std::invalid_argument("a clump needs at least two particles");
  Clump c;
  c.members = members;
  Vec3 momentum;
  for (auto i : members) {
    if (i >= particles_.size() || particles_.clump[i] >= 0)
      throw std::invalid_argument(fmt::format("particle {} cannot join a clump (unknown or already in one)", i));
    c.mass += particles_.mass[i];
    c.centre += particles_.position[i] * particles_.mass[i];
    momentum += particles_.velocity[i] * particles_.mass[i];
  }
  c.centre *= 1.0 / c.mass;
  c.velocity = momentum * (1.0 / c.mass);
  for (auto i : members) {
    c.offsets.push_back(particles_.position[i] - c.centre);
    c.angular_momentum += cross(c.offsets.back(), (particles_.velocity[i] - c.velocity) * particles_.mass[i]) +
                          particles_.angular_velocity[i] * particles_.inertia[i];
  }
  c.angular_velocity = clump_angular_velocity(c, particles_);
  const int index = static_cast<int>(impl_->clumps.size());
  for (std::size_t k = 0; k < members.size(); ++k) {
    const std::size_t i = members[k];
    particles_.clump[i] = index;
    particles_.velocity[i] = c.velocity + cross(c.angular_velocity, c.offsets[k]);
    particles_.angular_velocity[i] = c.angular_velocity;
  }
  impl_->clumps.push_back(std::move(c));
  impl_->list_valid = false;
  return index;
}

void Simulation::remove_particles(const std::function<bool(std::size_t)>& keep) {
  auto& p = particles_;
  const std::size_t n = p.size(), nw = walls_.size();
  std::vector<std::int32_t> new_index(n, -1);
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool k = keep(i);
    if (!k && p.clump[i] >= 0) throw std::invalid_argument("particles of a clump cannot be removed");
    if (k) new_index[i] = static_cast<std::int32_t>(m++);
  }
  if (m == n) return;
  auto& im = *impl_;
  // Compact the neighbour list, keeping histories of surviving pairs.
  if (im.list_valid) {
    std::vector<std::int32_t> rows{0}, nb;
    std::vector<Vec3> sh, ro, xb;
    std::vector<double> cb;
    for (std::size_t i = 0; i < n; ++i) {
      if (new_index[i] < 0) continue;
      for (auto k = im.row_start[i]; k < im.row_start[i + 1]; ++k) {
        const auto j = new_index[im.neighbours[k]];
        if (j < 0) continue;
        nb.push_back(j);
        sh.push_back(im.shear[k]);
        ro.push_back(im.rolling[k]);
        if (!im.pair_cbrt_r_star.empty()) cb.push_back(im.pair_cbrt_r_star[k]);
      }
      rows.push_back(static_cast<std::int32_t>(nb.size()));
      xb.push_back(im.position_at_build[i]);
    }
    im.row_start = std::move(rows);
    im.neighbours = std::move(nb);
    im.shear = std::move(sh);
    im.rolling = std::move(ro);
    im.pair_cbrt_r_star = std::move(cb);
    im.position_at_build = std::move(xb);
  }
  const auto compact = [&](auto& v) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (new_index[i] >= 0) v[out++] = v[i];
    v.resize(m);
  };
  compact(p.position); compact(p.velocity); compact(p.angular_velocity); compact(p.force);
  compact(p.torque); compact(p.radius); compact(p.mass); compact(p.inertia); compact(p.phase);
  compact(p.id); compact(p.clump); compact(p.contact_count);
  if (!im.cbrt_radius.empty()) compact(im.cbrt_radius);
  std::vector<Vec3> ws(m * nw), wr(m * nw);
  for (std::size_t i = 0; i < n; ++i)
    if (new_index[i] >= 0)
      for (std::size_t w = 0; w < nw; ++w) {
        ws[new_index[i] * nw + w] = im.wall_shear[i * nw + w];
        wr[new_index[i] * nw + w] = im.wall_rolling[i * nw + w];
      }
  im.wall_shear = std::move(ws);
  im.wall_rolling = std::move(wr);
  im.wall_listed.clear();
  for (auto& c : im.clumps)
    for (auto& i : c.members) i = static_cast<std::size_t>(new_index[i]);
}

const PairParameters& Simulation::pair_parameters(int a, int b) const {
  return impl_->pair_params.at(static_cast<std::size_t>(a) * impl_->n_phases + static_cast<std::size_t>(b));
}
const PairParameters& Simulation::wall_pair_parameters(int phase, int wall_material) const {
  return impl_->wall_params.at(static_cast<std::size_t>(phase) * impl_->n_wall_materials +
                               static_cast<std::size_t>(wall_material));
}

void Simulation::initialize() {
  auto& im = *impl_;
  check_contact_model(model_);
  const auto& mats = materials_;
  im.n_phases = mats.phases.size();
  im.n_wall_materials = mats.walls.size();
  if (im.n_phases == 0) throw std::invalid_argument("no particle phase material defined");
  if (mats.pair_table.size() != im.n_phases * im.n_phases)
    throw std::invalid_argument("phase-pair coefficients missing: call MaterialSet::set_pair for every pair");
  if (im.n_wall_materials > 0 && mats.wall_pair_table.size() != im.n_phases * im.n_wall_materials)
    throw std::invalid_argument("phase-wall coefficients missing: call MaterialSet::set_wall_pair for every pair");
  im.pair_params.resize(im.n_phases * im.n_phases);
  im.wall_params.resize(im.n_phases * im.n_wall_materials);
  for (std::size_t a = 0; a < im.n_phases; ++a) {
    for (std::size_t b = 0; b < im.n_phases; ++b)
      im.pair_params[a * im.n_phases + b] = mix_pair(mats.phases[a], mats.phases[b], mats.pair_table[a * im.n_phases + b]);
    for (std::size_t w = 0; w < im.n_wall_materials; ++w)
      im.wall_params[a * im.n_wall_materials + w] =
          mix_pair(mats.phases[a], mats.walls[w], mats.wall_pair_table[a * im.n_wall_materials + w]);
  }
  const auto& p = particles_;
  im.max_radius = 0;
  rayleigh_dt_ = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    im.max_radius = std::max(im.max_radius, p.radius[i]);
    const double t = rayleigh_time_step(p.radius[i], mats.phases[p.phase[i]]);
    rayleigh_dt_ = (i == 0) ? t : std::min(rayleigh_dt_, t);
  }
  if (config_.time_step_s > 0) dt_ = config_.time_step_s;
  else if (rayleigh_dt_ > 0) dt_ = config_.rayleigh_safety * rayleigh_dt_;
  else throw std::invalid_argument("no particles: cannot pick a time step (set time_step_s)");
  // JKR acts beyond contact: the list must reach that far.
  im.range = 0;
  for (const auto& pp : im.pair_params) im.range = std::max(im.range, contact_range(model_.normal, pp, im.max_radius));
  for (const auto& pp : im.wall_params) im.range = std::max(im.range, contact_range(model_.normal, pp, im.max_radius));
  im.skin = config_.skin_fraction * im.max_radius;
  im.kernel = Impl::select_kernel(model_);
  im.batch = im.batched_pairs ? pair_batch_function(model_) : nullptr;
  im.wall_batch = im.batched_pairs ? wall_batch_function(model_) : nullptr;
  im.pair_columns = PairParameterColumns(im.pair_params);
  im.wall_columns = PairParameterColumns(im.wall_params);
  // Energy scale for the blow-up check.
  double mass = 0, zmin = 1e300, zmax = -1e300, vmax = 0;
  const Vec3 gdir = normalized(config_.gravity_m_s2);
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass += p.mass[i];
    const double z = dot(p.position[i], gdir);
    zmin = std::min(zmin, z);
    zmax = std::max(zmax, z);
    vmax = std::max(vmax, norm(p.velocity[i]));
  }
  for (const auto& w : walls_) im.wall_speed_seen = std::max(im.wall_speed_seen, norm(w.velocity));
  const double span = (zmax - zmin) + 10 * im.max_radius;
  im.energy_scale = kinetic_energy_J() + mass * norm(config_.gravity_m_s2) * span + 0.5 * mass * vmax * vmax +
                    0.5 * mass * config_.energy_reference_speed_m_s * config_.energy_reference_speed_m_s;
  im.list_valid = false;
  im.initialized = true;
  const int t = config_.threads;
  im.halo_force.assign(t, {});
  im.halo_torque.assign(t, {});
  im.halo_count.assign(t, {});
  im.thread_end.assign(t, 0);
  im.thread_top.assign(t, 0);
  im.thread_wall_force.assign(t, std::vector<Vec3>(walls_.size()));
  im.thread_wall_torque.assign(t, std::vector<Vec3>(walls_.size()));
  im.thread_batch.assign(im.batch ? t : 0, PairBatch{});
  im.thread_wall_batch.assign(im.wall_batch ? t : 0, WallBatch{});
}

void Simulation::set_batched_pairs(bool on) {
  impl_->batched_pairs = on;
  if (impl_->initialized) {
    impl_->batch = on ? pair_batch_function(model_) : nullptr;
    impl_->wall_batch = on ? wall_batch_function(model_) : nullptr;
    impl_->thread_batch.assign(impl_->batch ? config_.threads : 0, PairBatch{});
    impl_->thread_wall_batch.assign(impl_->wall_batch ? config_.threads : 0, WallBatch{});
  }
}

const char* Simulation::pair_kernel_variant() const {
  return impl_->batch ? pair_batch_instruction_set() : "scalar";
}

void Simulation::change_model(MaterialSet materials, ContactModel model, SimulationConfig config) {
  check_contact_model(model);
  if (config.threads < 1) throw std::invalid_argument("threads must be at least 1");
  auto& im = *impl_;
  const bool had_list = im.initialized && im.list_valid;
  const double skin = im.skin, range = im.range;
  const bool normal_changed = model.normal != model_.normal;
  if (model.rolling != RollingLaw::Epsd) {  // only EPSD keeps rolling springs (the kernel skips them)
    std::fill(im.rolling.begin(), im.rolling.end(), Vec3{});
    std::fill(im.wall_rolling.begin(), im.wall_rolling.end(), Vec3{});
  }
  materials_ = std::move(materials);
  model_ = model;
  config_ = config;
  initialize();  // clears list_valid, which would drop the histories at the next build
  if (had_list && (im.skin != skin || im.range != range || normal_changed)) {
    im.list_valid = true;  // the old list, so that the rebuild carries the histories over
    rebuild_neighbours();
  }
  im.list_valid = had_list;
}

// ---------------------------------------------------------------------------------------------
// Neighbour list: linked cells with a Verlet skin

void Simulation::rebuild_neighbours() {
  auto& im = *impl_;
  const auto& p = particles_;
  const std::size_t n = p.size();
  std::vector<std::int32_t> old_rows = std::move(im.row_start), old_nb = std::move(im.neighbours);
  std::vector<Vec3> old_shear = std::move(im.shear), old_roll = std::move(im.rolling);
  const bool had_list = im.list_valid;
  const std::size_t old_n = had_list ? old_rows.size() - 1 : 0;
  im.row_start.assign(n + 1, 0);
  im.neighbours.clear();
  im.shear.clear();
  im.rolling.clear();
  im.size_cube_roots(false, 0);
  im.position_at_build = p.position;
  ++builds_;
  if (n == 0) {
    im.list_valid = true;
    return;
  }
  double rmax = 0;
  Vec3 lo = p.position[0], hi = p.position[0];
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.radius[i]);
    const Vec3& x = p.position[i];
    lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
    hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
  }
  im.max_radius = std::max(im.max_radius, rmax);
  const double reach = im.skin + im.range;
  double cell = 2 * rmax + reach;
  auto count_cells = [&](double c, long& nx, long& ny, long& nz) {
    nx = std::max(1L, static_cast<long>((hi.x - lo.x) / c) + 1);
    ny = std::max(1L, static_cast<long>((hi.y - lo.y) / c) + 1);
    nz = std::max(1L, static_cast<long>((hi.z - lo.z) / c) + 1);
  };
  long nx, ny, nz;
  count_cells(cell, nx, ny, nz);
  while (static_cast<double>(nx) * ny * nz > 4.0 * n + 64) {  // far-flung particles: coarser cells
    cell *= 1.5;
    count_cells(cell, nx, ny, nz);
  }
  const double inv = 1.0 / cell;
  std::vector<std::int32_t> cell_of(n), cell_start(nx * ny * nz + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = p.position[i] - lo;
    const long cx = std::min(nx - 1, static_cast<long>(d.x * inv)), cy = std::min(ny - 1, static_cast<long>(d.y * inv)),
               cz = std::min(nz - 1, static_cast<long>(d.z * inv));
    cell_of[i] = static_cast<std::int32_t>((cz * ny + cy) * nx + cx);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c + 1 < cell_start.size(); ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<std::int32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::int32_t>(i);
  }
  // The rows in parallel, each thread a contiguous block of spheres: a row (the j > i within
  // reach, sorted) does not depend on any other, so the list is the serial one for any thread count.
  const int threads = std::max(1, config_.threads);
  std::vector<std::vector<std::int32_t>> block_neighbours(static_cast<std::size_t>(threads));
  std::vector<std::int32_t> row_length(n);
  auto block_of = [n](int t, int nt) {
    return std::pair<std::size_t, std::size_t>{n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt),
                                               n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt)};
  };
  int used_threads = 1;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
#pragma omp single
    used_threads = nt;
    const auto [begin, end] = block_of(t, nt);
    std::vector<std::int32_t>& out = block_neighbours[static_cast<std::size_t>(t)];
    std::vector<std::int32_t> row;
    for (std::size_t i = begin; i < end; ++i) {
      const long c = cell_of[i];
      const long cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
      row.clear();
      for (long z = std::max(0L, cz - 1); z <= std::min(nz - 1, cz + 1); ++z)
        for (long y = std::max(0L, cy - 1); y <= std::min(ny - 1, cy + 1); ++y)
          for (long x = std::max(0L, cx - 1); x <= std::min(nx - 1, cx + 1); ++x) {
            const long cc = (z * ny + y) * nx + x;
            for (auto k = cell_start[cc]; k < cell_start[cc + 1]; ++k) {
              const auto j = order[k];
              if (static_cast<std::size_t>(j) <= i) continue;
              if (p.clump[i] >= 0 && p.clump[i] == p.clump[j]) continue;  // rigid: no inner contact
              const double cut = p.radius[i] + p.radius[j] + reach;
              if (norm2(p.position[i] - p.position[j]) < cut * cut) row.push_back(j);
            }
          }
      std::sort(row.begin(), row.end());
      out.insert(out.end(), row.begin(), row.end());
      row_length[i] = static_cast<std::int32_t>(row.size());
    }
  }
  for (std::size_t i = 0; i < n; ++i) im.row_start[i + 1] = im.row_start[i] + row_length[i];
  const auto total = static_cast<std::size_t>(im.row_start[n]);
  im.neighbours.resize(total);
  im.shear.assign(total, Vec3{});
  im.rolling.assign(total, Vec3{});
  im.size_cube_roots(model_.normal == NormalLaw::Jkr, n);
  // Each block into place, carrying the histories over from the previous list (rows sorted by j).
#pragma omp parallel num_threads(used_threads)
  for (int t = omp_get_thread_num(); t < used_threads; t += omp_get_num_threads()) {
    const auto [begin, end] = block_of(t, used_threads);
    const auto& block = block_neighbours[static_cast<std::size_t>(t)];
    std::copy(block.begin(), block.end(), im.neighbours.begin() + im.row_start[begin]);
    im.fill_cube_roots(p, begin, end);
    for (std::size_t i = begin; i < end && had_list && i < old_n; ++i) {
      auto ko = static_cast<std::size_t>(old_rows[i]);
      const auto ko_end = static_cast<std::size_t>(old_rows[i + 1]);
      for (auto k = im.row_start[i]; k < im.row_start[i + 1]; ++k) {
        const std::int32_t j = im.neighbours[k];
        while (ko < ko_end && old_nb[ko] < j) ++ko;
        if (ko < ko_end && old_nb[ko] == j) {
          im.shear[k] = old_shear[ko];
          im.rolling[k] = old_roll[ko];
        }
      }
    }
  }
  im.list_valid = true;
}

// ---------------------------------------------------------------------------------------------
// Forces: the templated kernel, chosen once per run

namespace {
// Where a thread adds a pair's force on sphere j: its block's spheres [.., end) in the particle
// arrays, those past its block in its halo (index j - end). Held by value, so that the loops
// keep the pointers in registers.
struct BlockSums {
  Vec3* __restrict force;
  Vec3* __restrict torque;
  std::int32_t* __restrict count;
  Vec3* __restrict halo_force;
  Vec3* __restrict halo_torque;
  std::int32_t* __restrict halo_count;
  std::size_t end;
  void add_to_j(std::int32_t j, const Vec3& f, const Vec3& t) const {
    const bool halo = static_cast<std::size_t>(j) >= end;
    const std::size_t k = halo ? static_cast<std::size_t>(j) - end : static_cast<std::size_t>(j);
    (halo ? halo_force : force)[k] += f;
    (halo ? halo_torque : torque)[k] += t;
    ++(halo ? halo_count : count)[k];
  }
};
}  // namespace

template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C>
void Simulation::Impl::force_kernel(Simulation& sim) {
  auto& im = *sim.impl_;
  auto& p = sim.particles_;
  const std::size_t n = p.size(), nw = sim.walls_.size();
  const int threads = sim.config_.threads;
  const double dt = sim.dt_;
  const double range = im.range;
  const Vec3* __restrict x = p.position.data();
  const Vec3* __restrict v = p.velocity.data();
  const Vec3* __restrict w = p.angular_velocity.data();
  const double* __restrict rad = p.radius.data();
  const double* __restrict mass = p.mass.data();
  const std::uint8_t* __restrict phase = p.phase.data();
  const std::int32_t* __restrict rows = im.row_start.data();
  const std::int32_t* __restrict nb = im.neighbours.data();
  Vec3* __restrict shear = im.shear.data();
  Vec3* __restrict roll = im.rolling.data();
  const double* __restrict pair_cbrt = im.pair_cbrt_r_star.data();
  const double* __restrict cbrt_rad = im.cbrt_radius.data();
  const std::size_t np = im.n_phases, nwm = im.n_wall_materials;
  double max_overlap = 0;
  std::int64_t contacts = 0;
  constexpr bool kBatched = R != RollingLaw::Epsd;  // batched_laws()
  if (im.wall_listed.size() != im.wall_shear.size()) im.wall_listed.assign(im.wall_shear.size(), 1);
  std::uint8_t* __restrict wall_listed = im.wall_listed.data();
#pragma omp parallel num_threads(threads) reduction(max : max_overlap) reduction(+ : contacts)
  {
    const int t = omp_get_thread_num();
    // Each thread a contiguous block of spheres holding an equal share of the list (by list share:
    // balanced); it computes the block's pairs and wall contacts and writes the block's sums
    // straight into the particle arrays, those of the spheres past its block that its pairs reach
    // (its halo) apart, which the halo's owner adds after the barrier.
    const int nt = omp_get_num_threads();
    const auto share_start = [&](int k) {
      const std::int64_t target = static_cast<std::int64_t>(rows[n]) * k / nt;
      return static_cast<std::size_t>(std::lower_bound(rows, rows + n, target) - rows);
    };
    const std::size_t pair_begin = t == 0 ? 0 : share_start(t), pair_end = t == nt - 1 ? n : share_start(t + 1);
    std::size_t top = pair_end;
    for (std::size_t i = pair_begin; i < pair_end; ++i)
      if (rows[i + 1] > rows[i]) top = std::max(top, static_cast<std::size_t>(nb[rows[i + 1] - 1]) + 1);
    im.thread_end[t] = pair_end;
    im.thread_top[t] = top;
    im.halo_force[t].assign(top - pair_end, Vec3{});
    im.halo_torque[t].assign(top - pair_end, Vec3{});
    im.halo_count[t].assign(top - pair_end, 0);
    Vec3* __restrict f = p.force.data();
    Vec3* __restrict tq = p.torque.data();
    std::int32_t* __restrict cnt = p.contact_count.data();
    std::fill(f + pair_begin, f + pair_end, Vec3{});
    std::fill(tq + pair_begin, tq + pair_end, Vec3{});
    std::fill(cnt + pair_begin, cnt + pair_end, 0);
    const BlockSums sums{f,
                         tq,
                         cnt,
                         im.halo_force[t].data(),
                         im.halo_torque[t].data(),
                         im.halo_count[t].data(),
                         pair_end};
    Vec3* wf = im.thread_wall_force[t].data();
    Vec3* wt = im.thread_wall_torque[t].data();
    std::fill(wf, wf + nw, Vec3{});
    std::fill(wt, wt + nw, Vec3{});
    if (kBatched && im.batch != nullptr) {
      // Gather the pairs in reach into the thread's batch, run the laws over it vectorised
      // (pair_batch.hpp), scatter back in the batch's order (each pair's force and torques added
      // to i and to j in place, so the sums' order is fixed for a thread count).
      PairBatch& b = im.thread_batch[t];
      b.size = 0;
      const PairSources sources{v, w, rad, mass, pair_cbrt};
      const auto flush = [&] {
        im.batch(b, sources, im.pair_columns, dt);
        // Locals, not the captures: the loop keeps them in registers.
        const BlockSums out = sums;
        Vec3* __restrict springs_out = shear;
        std::int64_t batch_contacts = 0;
        double batch_max_overlap = max_overlap;
        for (int e = 0; e < b.size; ++e) {
          springs_out[b.slot[e]] = {b.sx[e], b.sy[e], b.sz[e]};
          if (!b.touching[e]) continue;
          const std::int32_t i = b.i[e], j = b.j[e];
          const Vec3 fe{b.fx[e], b.fy[e], b.fz[e]};
          out.force[i] += fe;
          out.torque[i] += Vec3{b.tix[e], b.tiy[e], b.tiz[e]};
          ++out.count[i];
          out.add_to_j(j, -fe, Vec3{b.tjx[e], b.tjy[e], b.tjz[e]});
          ++batch_contacts;
          if (b.overlap[e] > batch_max_overlap * b.min_radius[e])  // divides rarely
            batch_max_overlap = b.overlap[e] / b.min_radius[e];
        }
        contacts += batch_contacts;
        max_overlap = batch_max_overlap;
        b.size = 0;
      };
      // Without branches on the distance (which no predictor guesses): every pair is written at
      // the batch's end, which moves on only for the pairs in reach; every spring is moved into the
      // batch and zeroed in the list, and the flush writes back those of the pairs in reach.
      const Vec3* __restrict xs = x;
      const double* __restrict radii = rad;
      const std::uint8_t* __restrict phases = phase;
      const std::int32_t* __restrict row_start = rows;
      const std::int32_t* __restrict list = nb;
      Vec3* __restrict springs = shear;
      const double reach_beyond = range;
      int size = 0;  // b.size, in a register
      for (std::size_t i = pair_begin; i < pair_end; ++i) {
        const Vec3 xi = xs[i];
        const double ri = radii[i];
        const auto pair_row = static_cast<std::int32_t>(phases[i] * np);
        const std::int32_t k_end = row_start[i + 1];
        for (std::int32_t k = row_start[i]; k < k_end; ++k) {
          const std::int32_t j = list[k];
          const Vec3 d = xi - xs[j];
          const double dist2 = norm2(d);
          const double reach = ri + radii[j] + reach_beyond;
          const int e = size;
          b.slot[e] = k;
          b.i[e] = static_cast<std::int32_t>(i);
          b.j[e] = j;
          b.params[e] = pair_row + phases[j];
          b.dx[e] = d.x, b.dy[e] = d.y, b.dz[e] = d.z, b.dist2[e] = dist2;
          b.sx[e] = springs[k].x, b.sy[e] = springs[k].y, b.sz[e] = springs[k].z;
          springs[k] = {};
          size = e + (dist2 < reach * reach);
          if (size == kPairBatchSize) {
            b.size = size;
            flush();
            size = 0;
          }
        }
      }
      b.size = size;
      flush();
    } else {
      for (std::size_t i = pair_begin; i < pair_end; ++i) {
        const Vec3 xi = x[i], vi = v[i], wi = w[i];
        const double ri = rad[i], mi = mass[i];
        const PairParameters* pp_row = &im.pair_params[phase[i] * np];
        Vec3 fi, ti;
        std::int32_t count_i = 0;
        for (std::int32_t k = rows[i]; k < rows[i + 1]; ++k) {
          const std::int32_t j = nb[k];
          const Vec3 d = xi - x[j];
          const double dist2 = norm2(d);
          const double rj = rad[j], rsum = ri + rj;
          const double reach = rsum + range;
          if (dist2 >= reach * reach) {
            shear[k] = {};
            if constexpr (R == RollingLaw::Epsd) roll[k] = {};
            continue;
          }
          double arm_i, arm_j;
          ContactGeometry g = pair_contact_geometry(d, dist2, ri, rj, mi, mass[j], vi - v[j], wi, w[j], arm_i, arm_j);
          if constexpr (N == NormalLaw::Jkr) g.cbrt_r_star = pair_cbrt[k];
          ContactResult res;
          if (!compose_contact<N, D, T, R, C>(pp_row[phase[j]], g, dt, shear[k], roll[k], res)) continue;
          fi += res.force;
          const Vec3 n_x_ft = cross(g.normal, res.force - g.normal * res.normal_force);
          ti += res.rolling_torque - n_x_ft * arm_i;
          sums.add_to_j(j, -res.force, -(res.rolling_torque + n_x_ft * arm_j));
          ++count_i;
          ++contacts;
          const double r_min = std::min(ri, rj);
          if (g.overlap > max_overlap * r_min) max_overlap = g.overlap / r_min;  // divides rarely
        }
        f[i] += fi;
        tq[i] += ti;
        cnt[i] += count_i;
      }
    }
    if (nw > 0) {
      // The thread's spheres wall by wall (a sphere's wall forces added in wall order), in chunks:
      // the chunk's spheres that may touch are flagged and listed without a branch per sphere (the
      // others' histories zeroed), then their contacts computed.
      constexpr int kChunk = kPairBatchSize;  // a chunk's contacts fit one wall batch
      std::uint8_t may[kChunk];
      std::int32_t listed[kChunk];
      for (std::size_t iw = 0; iw < nw; ++iw) {
        const Wall& wall = sim.walls_[iw];
        for (std::size_t begin = pair_begin; begin < pair_end; begin += kChunk) {
          const int size = static_cast<int>(std::min<std::size_t>(kChunk, pair_end - begin));
          wall_may_touch_all(wall, x + begin, rad + begin, size, range, may);
          int count = 0;
          for (int e = 0; e < size; ++e) {
            const std::size_t slot = (begin + e) * nw + iw;
            if (wall_listed[slot] > may[e]) {  // left the wall: rare, so predicted
              im.wall_shear[slot] = {};
              if constexpr (R == RollingLaw::Epsd) im.wall_rolling[slot] = {};
            }
            wall_listed[slot] = may[e];
            listed[count] = static_cast<std::int32_t>(begin + e);
            count += may[e];
          }
          // The contacts: each candidate's geometry here (it depends on the shape); the laws in
          // the vectorised batch (one chunk's contacts at most, so one flush per chunk) or here.
          const auto add_contact = [&](std::size_t i, const Vec3& force, const Vec3& torque, const Vec3& rolling,
                                       const Vec3& contact_point, double overlap) {
            f[i] += force;
            tq[i] += torque;
            wf[iw] -= force;
            wt[iw] -= cross(contact_point - wall.origin, force) + rolling;
            if (overlap > max_overlap * rad[i]) max_overlap = overlap / rad[i];
          };
          WallBatch* batch = kBatched && im.wall_batch != nullptr ? &im.thread_wall_batch[t] : nullptr;
          int batched = 0;
          for (int q = 0; q < count; ++q) {
            const std::size_t i = static_cast<std::size_t>(listed[q]);
            const double ri = rad[i];
            Vec3& hs = im.wall_shear[i * nw + iw];
            Vec3& hr = im.wall_rolling[i * nw + iw];
            const WallContactGeometry wg = wall_contact_geometry(wall, x[i], ri);
            if (!wg.candidate || wg.overlap <= -range) {
              hs = {};
              if constexpr (R == RollingLaw::Epsd) hr = {};
              continue;
            }
            ContactGeometry g;
            g.overlap = wg.overlap;
            g.normal = wg.normal;
            const double arm = ri - wg.overlap;
            g.relative_velocity = v[i] - cross(w[i], g.normal) * arm - wall_point_velocity(wall, wg.contact_point);
            g.relative_angular_velocity = w[i] - wall.angular_velocity;
            g.r_star = ri;
            g.m_star = mass[i];
            g.rolling_radius = ri;
            if constexpr (C == CohesionLaw::Sjkr) g.sjkr_area = sjkr_wall_area(ri, ri - wg.overlap);
            else g.sjkr_area = 0;
            if constexpr (N == NormalLaw::Jkr) g.cbrt_r_star = cbrt_rad[i];
            else g.cbrt_r_star = 0;
            const auto params = static_cast<std::int32_t>(phase[i] * nwm + static_cast<std::size_t>(wall.material));
            if (batch != nullptr) {
              WallBatch& wb = *batch;
              const int e = batched++;
              wb.slot[e] = static_cast<std::int32_t>(i * nw + iw);
              wb.i[e] = static_cast<std::int32_t>(i);
              wb.params[e] = params;
              wb.overlap[e] = g.overlap;
              wb.nx[e] = g.normal.x, wb.ny[e] = g.normal.y, wb.nz[e] = g.normal.z;
              wb.vx[e] = g.relative_velocity.x, wb.vy[e] = g.relative_velocity.y, wb.vz[e] = g.relative_velocity.z;
              wb.wx[e] = g.relative_angular_velocity.x, wb.wy[e] = g.relative_angular_velocity.y,
              wb.wz[e] = g.relative_angular_velocity.z;
              wb.radius[e] = ri, wb.mass[e] = g.m_star, wb.sjkr_area[e] = g.sjkr_area, wb.cbrt_radius[e] = g.cbrt_r_star;
              wb.px[e] = wg.contact_point.x, wb.py[e] = wg.contact_point.y, wb.pz[e] = wg.contact_point.z;
              continue;
            }
            ContactResult res;
            if (!compose_contact<N, D, T, R, C>(im.wall_params[static_cast<std::size_t>(params)], g, dt, hs, hr, res))
              continue;
            const Vec3 n_x_ft = cross(g.normal, res.force - g.normal * res.normal_force);
            add_contact(i, res.force, res.rolling_torque - n_x_ft * arm, res.rolling_torque, wg.contact_point,
                        wg.overlap);
          }
          if (batched > 0) {
            WallBatch& wb = *batch;
            wb.size = batched;
            im.wall_batch(wb, im.wall_shear.data(), im.wall_columns, dt);
            for (int e = 0; e < batched; ++e) {
              im.wall_shear[static_cast<std::size_t>(wb.slot[e])] = {wb.sx[e], wb.sy[e], wb.sz[e]};
              if (!wb.touching[e]) continue;
              add_contact(static_cast<std::size_t>(wb.i[e]), {wb.fx[e], wb.fy[e], wb.fz[e]}, {wb.tx[e], wb.ty[e], wb.tz[e]},
                          {wb.rx[e], wb.ry[e], wb.rz[e]}, {wb.px[e], wb.py[e], wb.pz[e]}, wb.overlap[e]);
            }
          }
        }
      }
    }
#pragma omp barrier
    // Each thread its block: the halos of the blocks before it that reach a sphere added in
    // thread order, gravity added, and (during a step) the free spheres given the second half-kick
    // of velocity Verlet (clumps follow in integrate_clumps_second_half, after their sums).
    const Vec3 gravity = sim.config_.gravity_m_s2;
    const bool kick = im.kick_after_forces;
    const double h = 0.5 * dt;
    for (std::size_t i = pair_begin; i < pair_end; ++i) {
      for (int k = 0; k < t; ++k) {
        if (i >= im.thread_top[k]) continue;
        const std::size_t slot = i - im.thread_end[k];
        p.force[i] += im.halo_force[k][slot];
        p.torque[i] += im.halo_torque[k][slot];
        p.contact_count[i] += im.halo_count[k][slot];
      }
      p.force[i] += gravity * mass[i];
      if (kick && p.clump[i] < 0) {
        p.velocity[i] += p.force[i] * (h / mass[i]);
        p.angular_velocity[i] += p.torque[i] * (h / p.inertia[i]);
      }
    }
  }
  for (std::size_t iw = 0; iw < nw; ++iw) {
    Vec3 fs, ts;
    for (int k = 0; k < threads; ++k) {
      fs += im.thread_wall_force[k][iw];
      ts += im.thread_wall_torque[k][iw];
    }
    sim.walls_[iw].force = fs;
    sim.walls_[iw].torque = ts;
  }
  im.max_overlap_fraction = max_overlap;
  im.contacts = contacts;
}

Simulation::Impl::Kernel Simulation::Impl::select_kernel(const ContactModel& m) {
  // Nested switches, once per run: each combination of laws is its own compiled kernel.
  auto pick_c = [&](auto n, auto d, auto t, auto r) -> Kernel {
    constexpr NormalLaw kn = decltype(n)::value;
    constexpr DampingLaw kd = decltype(d)::value;
    constexpr TangentialLaw kt = decltype(t)::value;
    constexpr RollingLaw kr = decltype(r)::value;
    if (m.cohesion == CohesionLaw::Sjkr) return &force_kernel<kn, kd, kt, kr, CohesionLaw::Sjkr>;
    return &force_kernel<kn, kd, kt, kr, CohesionLaw::None>;
  };
  auto pick_r = [&](auto n, auto d, auto t) -> Kernel {
    switch (m.rolling) {
      case RollingLaw::Cdt: return pick_c(n, d, t, std::integral_constant<RollingLaw, RollingLaw::Cdt>{});
      case RollingLaw::Epsd: return pick_c(n, d, t, std::integral_constant<RollingLaw, RollingLaw::Epsd>{});
      default: return pick_c(n, d, t, std::integral_constant<RollingLaw, RollingLaw::None>{});
    }
  };
  auto pick_t = [&](auto n, auto d) -> Kernel {
    if (m.tangential == TangentialLaw::MindlinHistory)
      return pick_r(n, d, std::integral_constant<TangentialLaw, TangentialLaw::MindlinHistory>{});
    return pick_r(n, d, std::integral_constant<TangentialLaw, TangentialLaw::None>{});
  };
  auto pick_d = [&](auto n) -> Kernel {
    if (m.damping == DampingLaw::Viscous) return pick_t(n, std::integral_constant<DampingLaw, DampingLaw::Viscous>{});
    return pick_t(n, std::integral_constant<DampingLaw, DampingLaw::None>{});
  };
  if (m.normal == NormalLaw::Jkr) return pick_d(std::integral_constant<NormalLaw, NormalLaw::Jkr>{});
  return pick_d(std::integral_constant<NormalLaw, NormalLaw::Hertz>{});
}

void Simulation::compute_forces() {
  impl_->kernel(*this);
  // Rigid clumps: total force and torque about the centre of mass.
  for (auto& c : impl_->clumps) {
    c.force = {};
    c.torque = {};
    for (std::size_t k = 0; k < c.members.size(); ++k) {
      const std::size_t i = c.members[k];
      c.force += particles_.force[i];
      c.torque += cross(c.offsets[k], particles_.force[i]) + particles_.torque[i];
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Velocity Verlet

// The clump's angular velocity from its angular momentum, then each member's velocity from the
// rigid motion (v = V + omega x r) and angular velocity.
static void update_clump_velocities(Clump& c, Particles& p) {
  c.angular_velocity = clump_angular_velocity(c, p);
  for (std::size_t k = 0; k < c.members.size(); ++k) {
    p.velocity[c.members[k]] = c.velocity + cross(c.angular_velocity, c.offsets[k]);
    p.angular_velocity[c.members[k]] = c.angular_velocity;
  }
}

void Simulation::integrate_first_half() {
  auto& p = particles_;
  auto& im = *impl_;
  const double h = 0.5 * dt_;
  const std::size_t n = p.size();
  // The Verlet-skin check rides along: has a sphere moved more than half the skin since the build?
  const bool check = im.list_valid && im.position_at_build.size() == n;
  const double limit2 = 0.25 * im.skin * im.skin;
  const Vec3* x0 = im.position_at_build.data();
  int moved = 0;
#pragma omp parallel for num_threads(config_.threads) schedule(static) reduction(| : moved)
  for (std::size_t i = 0; i < n; ++i) {
    if (p.clump[i] >= 0) continue;
    p.velocity[i] += p.force[i] * (h / p.mass[i]);
    p.angular_velocity[i] += p.torque[i] * (h / p.inertia[i]);
    p.position[i] += p.velocity[i] * dt_;
    if (check && norm2(p.position[i] - x0[i]) > limit2) moved = 1;
  }
  for (auto& c : im.clumps) {
    c.velocity += c.force * (h / c.mass);
    c.angular_momentum += c.torque * h;
    c.centre += c.velocity * dt_;
    const Vec3 omega = clump_angular_velocity(c, p);
    const double wn = norm(omega);
    if (wn > 0)
      for (auto& r : c.offsets) r = rotate(r, omega * (1.0 / wn), wn * dt_);
    for (std::size_t k = 0; k < c.members.size(); ++k) {
      const std::size_t i = c.members[k];
      p.position[i] = c.centre + c.offsets[k];
      if (check && norm2(p.position[i] - x0[i]) > limit2) moved = 1;
    }
    update_clump_velocities(c, p);
  }
  im.moved_beyond_skin = !check || moved != 0;
}

// The free spheres had their second half-kick in the force kernel's last loop.
void Simulation::integrate_clumps_second_half() {
  auto& p = particles_;
  const double h = 0.5 * dt_;
  for (auto& c : impl_->clumps) {
    c.velocity += c.force * (h / c.mass);
    c.angular_momentum += c.torque * h;
    update_clump_velocities(c, p);
  }
}

void Simulation::step() {
  auto& im = *impl_;
  if (!im.initialized) initialize();
  if (step_count_ == 0 && !im.list_valid) {  // forces at t = 0 for the first half kick
    rebuild_neighbours();
    compute_forces();
  }
  integrate_first_half();
  time_ += dt_;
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
  // Rebuild when a particle has moved more than half the skin since the last build.
  if (im.moved_beyond_skin) rebuild_neighbours();
  im.kick_after_forces = true;
  compute_forces();
  im.kick_after_forces = false;
  integrate_clumps_second_half();
  ++step_count_;
  check_stability();
}

void Simulation::run(std::int64_t steps, const std::vector<Observer*>& observers) {
  for (std::int64_t s = 0; s < steps; ++s) {
    step();
    for (auto* o : observers) o->on_step(*this);
  }
  for (auto* o : observers) o->on_finish(*this);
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
std::int64_t Simulation::contact_count() const { return impl_->contacts; }
std::int64_t Simulation::neighbour_pairs() const {
  return impl_->list_valid ? static_cast<std::int64_t>(impl_->neighbours.size()) : 0;
}

// ---------------------------------------------------------------------------------------------
// Save / load

namespace {
// Version 2 adds the neighbour-search scales (largest radius seen, skin, reach) and the Rayleigh
// time step of the run, which initialize() would recompute from the particles left after a
// removal; version 1 files still load.
constexpr char kMagic[] = "PUMPSIM-DEM-STATE-2";
constexpr char kMagicVersion1[] = "PUMPSIM-DEM-STATE-1";

struct Writer {
  std::string out;
  template <class T> void pod(const T& v) { out.append(reinterpret_cast<const char*>(&v), sizeof(T)); }
  template <class T> void vec(const std::vector<T>& v) {
    pod<std::uint64_t>(v.size());
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    out += s;
  }
};

struct Reader {
  const std::string& in;
  std::string path;
  std::size_t at = 0;
  void need(std::size_t n) {
    if (at + n > in.size())
      throw InputError(path, 0, 0, fmt::format("truncated DEM state file: needed {} more bytes at offset {}", n, at));
  }
  template <class T> T pod() {
    static_assert(!std::is_same_v<T, bool> && !std::is_enum_v<T>, "flags and kinds are read with flag() / kind()");
    need(sizeof(T));
    T v;
    std::memcpy(&v, in.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  // A bool as saved (one byte), refused unless 0 or 1: another byte is no bool (undefined to load).
  bool flag() {
    need(1);
    const auto b = static_cast<unsigned char>(in[at++]);
    if (b > 1) throw InputError(path, 0, 0, fmt::format("corrupt DEM state file: byte {} at offset {} is not a flag", b, at - 1));
    return b == 1;
  }
  // An enum as saved (its underlying int), refused unless one of its `count` values.
  template <class E> E kind(int count) {
    need(sizeof(E));
    std::underlying_type_t<E> raw;
    std::memcpy(&raw, in.data() + at, sizeof raw);
    at += sizeof(E);
    if (raw < 0 || raw >= count)
      throw InputError(path, 0, 0, fmt::format("corrupt DEM state file: {} at offset {} is not a valid kind", raw, at - sizeof(E)));
    return static_cast<E>(raw);
  }
  template <class T> void vec(std::vector<T>& v) {
    const auto n = pod<std::uint64_t>();
    if (n > in.size()) throw InputError(path, 0, 0, "corrupt DEM state file: impossible array length");
    need(n * sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), in.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s = in.substr(at, n);
    at += n;
    return s;
  }
};

void write_material(Writer& w, const ElasticMaterial& m) {
  w.str(m.name);
  w.pod(m.density_kg_m3);
  w.pod(m.youngs_modulus_Pa);
  w.pod(m.poisson_ratio);
}
ElasticMaterial read_material(Reader& r) {
  ElasticMaterial m;
  m.name = r.str();
  m.density_kg_m3 = r.pod<double>();
  m.youngs_modulus_Pa = r.pod<double>();
  m.poisson_ratio = r.pod<double>();
  return m;
}
}  // namespace

void Simulation::save(const std::string& path) const {
  Writer w;
  w.str(kMagic);
  w.pod(config_);
  w.pod(model_.normal); w.pod(model_.damping); w.pod(model_.tangential); w.pod(model_.rolling); w.pod(model_.cohesion);
  w.pod<std::uint64_t>(materials_.phases.size());
  for (const auto& m : materials_.phases) write_material(w, m);
  w.pod<std::uint64_t>(materials_.walls.size());
  for (const auto& m : materials_.walls) write_material(w, m);
  w.vec(materials_.pair_table);
  w.vec(materials_.wall_pair_table);
  const auto& p = particles_;
  w.vec(p.position); w.vec(p.velocity); w.vec(p.angular_velocity); w.vec(p.force); w.vec(p.torque);
  w.vec(p.radius); w.vec(p.mass); w.vec(p.inertia); w.vec(p.phase); w.vec(p.id); w.vec(p.clump);
  w.vec(p.contact_count);
  w.pod<std::uint64_t>(walls_.size());
  for (const auto& wall : walls_) {
    w.str(wall.name);
    w.pod(wall.shape); w.pod(wall.material); w.pod(wall.origin); w.pod(wall.axis); w.pod(wall.reference);
    w.pod(wall.radius); w.pod(wall.tube_radius); w.pod(wall.top_radius); w.pod(wall.length);
    w.pod(wall.sweep_rad); w.pod(wall.inside); w.pod(wall.velocity); w.pod(wall.angular_velocity);
    w.pod(wall.force); w.pod(wall.torque);
  }
  w.pod(time_); w.pod(dt_); w.pod(rayleigh_dt_); w.pod(step_count_); w.pod(builds_);
  const auto& im = *impl_;
  w.pod(im.list_valid);
  w.vec(im.row_start); w.vec(im.neighbours); w.vec(im.shear); w.vec(im.rolling); w.vec(im.position_at_build);
  w.vec(im.wall_shear); w.vec(im.wall_rolling);
  w.pod(im.energy_scale); w.pod(im.wall_speed_seen); w.pod(im.initialized);
  w.pod<std::uint64_t>(im.clumps.size());
  for (const auto& c : im.clumps) {
    w.vec(c.members); w.vec(c.offsets);
    w.pod(c.mass); w.pod(c.centre); w.pod(c.velocity); w.pod(c.angular_momentum); w.pod(c.angular_velocity);
    w.pod(c.force); w.pod(c.torque);
  }
  w.pod(im.max_radius); w.pod(im.skin); w.pod(im.range);
  write_file_atomic(path, w.out);
}

Simulation Simulation::load(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, 0, 0, "cannot open DEM state file");
  std::stringstream buffer;
  buffer << file.rdbuf();
  const std::string data = buffer.str();
  Reader r{data, path};
  const std::string magic = r.str();
  if (magic != kMagic && magic != kMagicVersion1)
    throw InputError(path, 0, 0, fmt::format("not a DEM state file (expected header {})", kMagic));
  const auto config = r.pod<SimulationConfig>();
  ContactModel model;
  model.normal = r.kind<NormalLaw>(2); model.damping = r.kind<DampingLaw>(2);
  model.tangential = r.kind<TangentialLaw>(2); model.rolling = r.kind<RollingLaw>(3);
  model.cohesion = r.kind<CohesionLaw>(2);
  MaterialSet mats;
  const auto nph = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nph; ++k) mats.phases.push_back(read_material(r));
  const auto nwm = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nwm; ++k) mats.walls.push_back(read_material(r));
  r.vec(mats.pair_table);
  r.vec(mats.wall_pair_table);
  Simulation sim(std::move(mats), model, config);
  auto& p = sim.particles_;
  r.vec(p.position); r.vec(p.velocity); r.vec(p.angular_velocity); r.vec(p.force); r.vec(p.torque);
  r.vec(p.radius); r.vec(p.mass); r.vec(p.inertia); r.vec(p.phase); r.vec(p.id); r.vec(p.clump);
  r.vec(p.contact_count);
  const auto nw = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nw; ++k) {
    Wall wall;
    wall.name = r.str();
    wall.shape = r.kind<WallShape>(5); wall.material = r.pod<int>(); wall.origin = r.pod<Vec3>();
    wall.axis = r.pod<Vec3>(); wall.reference = r.pod<Vec3>(); wall.radius = r.pod<double>();
    wall.tube_radius = r.pod<double>(); wall.top_radius = r.pod<double>(); wall.length = r.pod<double>();
    wall.sweep_rad = r.pod<double>(); wall.inside = r.flag(); wall.velocity = r.pod<Vec3>();
    wall.angular_velocity = r.pod<Vec3>(); wall.force = r.pod<Vec3>(); wall.torque = r.pod<Vec3>();
    sim.walls_.push_back(wall);
    sim.wall_motions_.push_back(nullptr);
  }
  sim.time_ = r.pod<double>(); sim.dt_ = r.pod<double>(); sim.rayleigh_dt_ = r.pod<double>();
  sim.step_count_ = r.pod<std::int64_t>(); sim.builds_ = r.pod<std::int64_t>();
  auto& im = *sim.impl_;
  const bool list_valid = r.flag();
  r.vec(im.row_start); r.vec(im.neighbours); r.vec(im.shear); r.vec(im.rolling); r.vec(im.position_at_build);
  r.vec(im.wall_shear); r.vec(im.wall_rolling);
  const double energy_scale = r.pod<double>(), wall_speed = r.pod<double>();
  const bool initialized = r.flag();
  const auto nc = r.pod<std::uint64_t>();
  for (std::uint64_t k = 0; k < nc; ++k) {
    Clump c;
    r.vec(c.members); r.vec(c.offsets);
    c.mass = r.pod<double>(); c.centre = r.pod<Vec3>(); c.velocity = r.pod<Vec3>();
    c.angular_momentum = r.pod<Vec3>(); c.angular_velocity = r.pod<Vec3>(); c.force = r.pod<Vec3>();
    c.torque = r.pod<Vec3>();
    im.clumps.push_back(std::move(c));
  }
  const bool has_scales = magic == kMagic;
  const double max_radius = has_scales ? r.pod<double>() : 0, skin = has_scales ? r.pod<double>() : 0,
               range = has_scales ? r.pod<double>() : 0;
  if (r.at != data.size()) throw InputError(path, 0, 0, "DEM state file has trailing bytes (corrupt?)");
  // Every index the engine follows must point inside its array: a damaged file is refused here,
  // never followed out of bounds.
  {
    const auto bad = [&](const std::string& what) {
      throw InputError(path, 0, 0, "corrupt DEM state file: " + what);
    };
    const std::size_t n = p.position.size(), n_phases = sim.materials_.phases.size(),
                      n_wall_materials = sim.materials_.walls.size(), nwalls = sim.walls_.size();
    for (const std::size_t size : {p.velocity.size(), p.angular_velocity.size(), p.force.size(), p.torque.size(),
                                   p.radius.size(), p.mass.size(), p.inertia.size(), p.phase.size(), p.id.size(),
                                   p.clump.size(), p.contact_count.size()})
      if (size != n) bad(fmt::format("particle arrays of different lengths ({} and {})", n, size));
    if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) bad("too many particles");
    if (sim.materials_.pair_table.size() != n_phases * n_phases || sim.materials_.wall_pair_table.size() != n_phases * n_wall_materials)
      bad("material tables of the wrong size");
    // Assumption (not from the paper): a DEM case spans metres; a coordinate beyond 1e6 m, or a
    // radius outside (0, 1e3] m, is a damaged file (the cell grid would overflow its counts).
    constexpr double kMaxCoordinate_m = 1e6, kMaxRadius_m = 1e3;
    const auto finite = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& x = p.position[i];
      if (!finite(x) || std::fabs(x.x) > kMaxCoordinate_m || std::fabs(x.y) > kMaxCoordinate_m ||
          std::fabs(x.z) > kMaxCoordinate_m)
        bad(fmt::format("particle {} at a position beyond {:g} m or not finite", i, kMaxCoordinate_m));
      if (!(p.radius[i] > 0 && p.radius[i] <= kMaxRadius_m) || !(p.mass[i] > 0) || !std::isfinite(p.mass[i]) ||
          !(p.inertia[i] > 0) || !std::isfinite(p.inertia[i]))
        bad(fmt::format("particle {} with an impossible radius, mass or inertia", i));
      if (!finite(p.velocity[i]) || !finite(p.angular_velocity[i]) || !finite(p.force[i]) || !finite(p.torque[i]))
        bad(fmt::format("particle {} with a velocity, force or torque that is not finite", i));
    }
    if (!(sim.dt_ >= 0) || !std::isfinite(sim.dt_) || !std::isfinite(sim.time_)) bad("a time or time step that is not finite");
    for (std::size_t i = 0; i < n; ++i) {
      if (p.phase[i] >= n_phases) bad(fmt::format("particle {} has phase {} of {}", i, p.phase[i], n_phases));
      if (p.clump[i] < -1 || p.clump[i] >= static_cast<std::int64_t>(nc)) bad(fmt::format("particle {} in clump {}", i, p.clump[i]));
    }
    for (const auto& wall : sim.walls_)
      if (wall.material < 0 || static_cast<std::size_t>(wall.material) >= n_wall_materials) bad("a wall with an unknown material");
    for (const auto& c : im.clumps) {
      if (c.offsets.size() != c.members.size()) bad("a clump's offsets and members differ in number");
      for (const auto m : c.members)
        if (m >= n) bad(fmt::format("a clump member {} beyond the {} particles", m, n));
    }
    if (!im.wall_shear.empty() && im.wall_shear.size() != n * nwalls) bad("wall contact histories of the wrong size");
    if (!im.wall_rolling.empty() && im.wall_rolling.size() != n * nwalls) bad("wall rolling histories of the wrong size");
    if (list_valid) {
      if (im.row_start.size() != n + 1 || im.row_start.front() != 0 ||
          static_cast<std::size_t>(im.row_start.back()) != im.neighbours.size())
        bad("the neighbour list's rows do not match the particles");
      for (std::size_t i = 0; i < n; ++i)
        if (im.row_start[i + 1] < im.row_start[i]) bad(fmt::format("the neighbour list's row {} ends before it starts", i));
      for (const auto j : im.neighbours)
        if (j < 0 || static_cast<std::size_t>(j) >= n) bad(fmt::format("a neighbour {} beyond the {} particles", j, n));
      if (im.shear.size() != im.neighbours.size() || im.rolling.size() != im.neighbours.size())
        bad("contact histories and neighbour list of different lengths");
      if (im.position_at_build.size() != n) bad("the list's build positions do not match the particles");
    }
  }
  if (initialized) {
    // Mix and select the kernel again; keep the saved time step, list and energy scale.
    const double dt = sim.dt_, rayleigh_dt = sim.rayleigh_dt_;
    sim.initialize();
    sim.dt_ = dt;
    if (has_scales) {  // as the run had them, not from the particles left (bit-identical lists)
      sim.rayleigh_dt_ = rayleigh_dt;
      im.max_radius = max_radius;
      im.skin = skin;
      im.range = range;
    }
    im.list_valid = list_valid;
    if (list_valid) {
      im.size_cube_roots(sim.model_.normal == NormalLaw::Jkr, sim.particles_.size());
      im.fill_cube_roots(sim.particles_, 0, sim.particles_.size());
    }
    im.energy_scale = energy_scale;
  }
  im.wall_speed_seen = wall_speed;
  return sim;
}

}  // namespace pumpsim::dem
