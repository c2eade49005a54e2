// Set-up of the engine: particles, walls and clumps added or removed, materials mixed into pair
// parameters, the time step and the energy scale picked, the kernel chosen (initialize), and a
// change of model between two phases of a run.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "models/dem/contact/contact_kernel.hpp"
#include "models/dem/contact/rest_bond.hpp"
#include "models/dem/engine/simulation_impl.hpp"
#include "models/dem/engine/x86_variants.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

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
  impl_->list.valid = false;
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

int Simulation::add_clump(const std::vector<std::size_t>& members) {
  const int index = static_cast<int>(impl_->clumps.size());
  impl_->clumps.push_back(make_clump(members, index, particles_));
  impl_->list.valid = false;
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
  im.list.compact(new_index);
  im.blocks_summed = false;
  const auto compact = [&](auto& v) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (new_index[i] >= 0) v[out++] = v[i];
    v.resize(m);
  };
  compact(p.position); compact(p.velocity); compact(p.angular_velocity); compact(p.force);
  compact(p.torque); compact(p.radius); compact(p.mass); compact(p.inertia); compact(p.phase);
  compact(p.id); compact(p.clump); compact(p.contact_count);
  if (!im.list.cbrt_radius.empty()) compact(im.list.cbrt_radius);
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
  im.mix_rest_bonds();
  if (!mats.wall_layer_table.empty()) {
    if (mats.wall_layer_table.size() != im.n_phases * im.n_wall_materials)
      throw std::invalid_argument("lubricating-layer table: call MaterialSet::set_wall_layer after filling phases and walls");
    // Where the layer is intact it replaces Coulomb friction at the wall (engine/wall_layer.hpp).
    for (std::size_t k = 0; k < mats.wall_layer_table.size(); ++k)
      if (mats.wall_layer_table[k].enabled && !mats.wall_layer_table[k].reach_through) im.wall_params[k].friction = 0;
  }
  im.layer.build(walls_, mats.wall_layer_table, im.n_phases, im.n_wall_materials, mats.layer_patch_m, mats.layer_at_centre);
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
  im.list.valid = false;
  im.wall_lists_valid = false;  // the walls, the range or the layer's bands may have changed
  im.initialized = true;
  const int t = config_.threads;
  im.thread_end.assign(t, 0);
  im.thread_top = std::vector<Simulation::Impl::ThreadTop>(static_cast<std::size_t>(t));
  im.blocks_summed = false;
  im.thread_scratch.clear();
  im.thread_scratch.resize(static_cast<std::size_t>(t));
  for (auto& s : im.thread_scratch) {
    s.wall_force.assign(walls_.size(), Vec3{});
    s.wall_torque.assign(walls_.size(), Vec3{});
  }
  im.select_batch(model_);
}

void Simulation::Impl::mix_rest_bonds() {
  bonded_pair_params.clear();
  if (rest_bond_scale > 0)
    for (const auto& pp : pair_params) bonded_pair_params.push_back(rest_bond_parameters(pp, rest_bond_scale));
}

// The batched laws have no rest bonds: with bonds the contacts run in the scalar loops.
void Simulation::Impl::select_batch(const ContactModel& m) {
  const bool on = batched_contacts && !audit && rest_bond_scale <= 0;
  batch = on ? contact_batch_function(m) : nullptr;
  gather = pair_gather_function();
  wall_batch = on ? wall_batch_function(m) : nullptr;
}

void Simulation::bond_touching_pairs(double surface_energy_scale) {
  auto& im = *impl_;
  if (!im.initialized) initialize();
  if (model_.normal != NormalLaw::Jkr)
    throw std::invalid_argument("rest bonds need the JKR normal law (they scale its surface energy)");
  if (!std::isfinite(surface_energy_scale) || surface_energy_scale < 1)
    throw std::invalid_argument(fmt::format("rest bonds: a surface-energy scale of at least 1 expected, got {}", surface_energy_scale));
  if (im.rest_bond_scale > 0 && im.rest_bond_scale != surface_energy_scale)
    throw std::invalid_argument("rest bonds: this run's bonds were made with another scale");
  im.rest_bond_scale = surface_energy_scale;
  im.mix_rest_bonds();
  im.list.bonds = true;
  if (im.list.valid && im.list.bonded.size() != im.list.neighbours.size()) im.list.bonded.assign(im.list.neighbours.size(), 0);
  im.bond_now = true;
  im.select_batch(model_);
}

std::int64_t Simulation::bonded_pairs() const {
  std::int64_t n = 0;
  for (const auto b : impl_->list.bonded) n += b;
  return n;
}

void Simulation::set_batched_contacts(bool on) {
  impl_->batched_contacts = on;
  if (impl_->initialized) impl_->select_batch(model_);
}

const char* Simulation::kernel_variant() const {
  return impl_->batch ? x86_level() : "scalar";  // the laws' compiled variant (x86_variants.hpp)
}

void Simulation::change_model(MaterialSet materials, ContactModel model, SimulationConfig config) {
  check_contact_model(model);
  if (config.threads < 1) throw std::invalid_argument("threads must be at least 1");
  auto& im = *impl_;
  const bool had_list = im.initialized && im.list.valid;
  const double skin = im.skin, range = im.range;
  const bool normal_changed = model.normal != model_.normal;
  // Springs only where the new laws keep them (law_table.hpp): the kernel neither reads nor
  // clears them under the others.
  if (!law_keeps_spring(model.rolling)) {
    std::fill(im.list.rolling.begin(), im.list.rolling.end(), Vec3{});
    std::fill(im.wall_rolling.begin(), im.wall_rolling.end(), Vec3{});
  }
  if (!law_keeps_spring(model.tangential)) {
    std::fill(im.list.shear.begin(), im.list.shear.end(), Vec3{});
    std::fill(im.wall_shear.begin(), im.wall_shear.end(), Vec3{});
  }
  materials_ = std::move(materials);
  model_ = model;
  config_ = config;
  initialize();  // clears list_valid, which would drop the histories at the next build
  if (had_list && (im.skin != skin || im.range != range || normal_changed)) {
    im.list.valid = true;  // the old list, so that the rebuild carries the histories over
    rebuild_neighbours();
  }
  im.list.valid = had_list;
}


}  // namespace pumpsim::dem
