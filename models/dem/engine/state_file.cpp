// The engine's state file (Simulation::save / load): particles, walls' poses and velocities,
// materials and model, the neighbour list with its contact histories, the wall histories, clumps,
// time and step, in the byte codec of output/checkpoint.hpp (StateWriter / StateReader), so that a run
// saved and loaded continues bit-identically.
#include <limits>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "models/dem/engine/simulation_impl.hpp"
#include "models/dem/output/checkpoint.hpp"
#include "src/core/errors.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

namespace {
// Version 5 adds the rest bonds (at the end: the scale and a flag per listed pair). Version 4 adds the layer's point of action (at the end: a flag, WallLayer::build). Version 3
// adds the lubricating-layer table and patch size (at the end). Version 2 adds the
// neighbour-search scales (largest radius seen, skin, reach) and the Rayleigh time step of the
// run, which initialize() would recompute from the particles left after a removal; version 1
// files still load.
constexpr char kMagic[] = "PUMPSIM-DEM-STATE-5";
constexpr char kMagicVersion4[] = "PUMPSIM-DEM-STATE-4";
constexpr char kMagicVersion3[] = "PUMPSIM-DEM-STATE-3";
constexpr char kMagicVersion2[] = "PUMPSIM-DEM-STATE-2";
constexpr char kMagicVersion1[] = "PUMPSIM-DEM-STATE-1";

void write_material(StateWriter& w, const ElasticMaterial& m) {
  w.str(m.name);
  w.pod(m.density_kg_m3);
  w.pod(m.youngs_modulus_Pa);
  w.pod(m.poisson_ratio);
}
ElasticMaterial read_material(StateReader& r) {
  ElasticMaterial m;
  m.name = r.str();
  m.density_kg_m3 = r.pod<double>();
  m.youngs_modulus_Pa = r.pod<double>();
  m.poisson_ratio = r.pod<double>();
  return m;
}
}  // namespace

void Simulation::save(const std::string& path) const {
  StateWriter w;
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
  w.pod(im.list.valid);
  w.vec(im.list.row_start); w.vec(im.list.neighbours); w.vec(im.list.shear); w.vec(im.list.rolling);
  w.vec(im.list.position_at_build);
  w.vec(im.wall_shear); w.vec(im.wall_rolling);
  w.pod(im.energy_scale); w.pod(im.wall_speed_seen); w.pod(im.initialized);
  w.pod<std::uint64_t>(im.clumps.size());
  for (const auto& c : im.clumps) {
    w.vec(c.members); w.vec(c.offsets);
    w.pod(c.mass); w.pod(c.centre); w.pod(c.velocity); w.pod(c.angular_momentum); w.pod(c.angular_velocity);
    w.pod(c.force); w.pod(c.torque);
  }
  w.pod(im.max_radius); w.pod(im.skin); w.pod(im.range);
  w.vec(materials_.wall_layer_table);
  w.pod(materials_.layer_patch_m);
  w.pod(materials_.layer_at_centre);
  w.pod(im.rest_bond_scale); w.pod(im.list.bonds); w.vec(im.list.bonded);
  write_file_atomic(path, w.bytes());
}

Simulation Simulation::load(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path, 0, 0, "cannot open DEM state file");
  std::stringstream buffer;
  buffer << file.rdbuf();
  StateReader r(buffer.str(), path, "DEM state file");
  const std::string magic = r.str();
  if (magic != kMagic && magic != kMagicVersion4 && magic != kMagicVersion3 && magic != kMagicVersion2 && magic != kMagicVersion1)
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
  r.vec(im.list.row_start); r.vec(im.list.neighbours); r.vec(im.list.shear); r.vec(im.list.rolling);
  r.vec(im.list.position_at_build);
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
  const bool has_scales = magic != kMagicVersion1;
  const double max_radius = has_scales ? r.pod<double>() : 0, skin = has_scales ? r.pod<double>() : 0,
               range = has_scales ? r.pod<double>() : 0;
  if (magic == kMagic || magic == kMagicVersion4 || magic == kMagicVersion3) {
    r.vec(sim.materials_.wall_layer_table);
    sim.materials_.layer_patch_m = r.pod<double>();
  }
  if (magic == kMagic || magic == kMagicVersion4) sim.materials_.layer_at_centre = r.flag();
  double rest_bond_scale = 0;
  bool bonds = false;
  std::vector<std::uint8_t> bonded;
  if (magic == kMagic) {
    rest_bond_scale = r.pod<double>();
    bonds = r.flag();
    r.vec(bonded);
  }
  r.expect_end();
  // Every index the engine follows must point inside its array: a damaged file is refused here,
  // never followed out of bounds.
  {
    const auto bad = [&](const std::string& what) { throw InputError(path, 0, 0, "corrupt DEM state file: " + what); };
    const std::size_t n = p.position.size(), n_phases = sim.materials_.phases.size(),
                      n_wall_materials = sim.materials_.walls.size(), nwalls = sim.walls_.size();
    for (const std::size_t size : {p.velocity.size(), p.angular_velocity.size(), p.force.size(), p.torque.size(),
                                   p.radius.size(), p.mass.size(), p.inertia.size(), p.phase.size(), p.id.size(),
                                   p.clump.size(), p.contact_count.size()})
      if (size != n) bad(fmt::format("particle arrays of different lengths ({} and {})", n, size));
    if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) bad("too many particles");
    if (sim.materials_.pair_table.size() != n_phases * n_phases ||
        sim.materials_.wall_pair_table.size() != n_phases * n_wall_materials)
      bad("material tables of the wrong size");
    // The layer table: empty or one entry per (phase, wall material); its flags bytes of 0 or 1,
    // its numbers finite and not negative.
    const auto& layers = sim.materials_.wall_layer_table;
    if (!layers.empty() && layers.size() != n_phases * n_wall_materials) bad("a lubricating-layer table of the wrong size");
    for (const auto& law : layers) {
      for (const bool* b : {&law.enabled, &law.reach_through})
        if (*reinterpret_cast<const unsigned char*>(b) > 1) bad("a lubricating-layer flag that is not a flag");
      for (const double v : {law.yield_stress_Pa, law.viscous_constant_Pa_s_m, law.thickness_m,
                             law.regularisation_speed_m_s, law.reach_through_gap_fraction})
        if (!std::isfinite(v) || v < 0) bad("a lubricating-layer constant that is negative or not finite");
    }
    if (!std::isfinite(sim.materials_.layer_patch_m) || !(sim.materials_.layer_patch_m > 0))
      bad("a lubricating-layer patch size that is not a positive number");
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
      const auto& L = im.list;
      if (L.row_start.size() != n + 1 || L.row_start.front() != 0 ||
          static_cast<std::size_t>(L.row_start.back()) != L.neighbours.size())
        bad("the neighbour list's rows do not match the particles");
      for (std::size_t i = 0; i < n; ++i)
        if (L.row_start[i + 1] < L.row_start[i]) bad(fmt::format("the neighbour list's row {} ends before it starts", i));
      for (const auto j : L.neighbours)
        if (j < 0 || static_cast<std::size_t>(j) >= n) bad(fmt::format("a neighbour {} beyond the {} particles", j, n));
      if (L.shear.size() != L.neighbours.size() || L.rolling.size() != L.neighbours.size())
        bad("contact histories and neighbour list of different lengths");
      if (L.position_at_build.size() != n) bad("the list's build positions do not match the particles");
    }
    if (!std::isfinite(rest_bond_scale) || (rest_bond_scale != 0 && rest_bond_scale < 1)) bad("a rest-bond scale below 1");
    if (rest_bond_scale > 0 && model.normal != NormalLaw::Jkr) bad("rest bonds without the JKR normal law");
    if ((bonds || !bonded.empty()) && rest_bond_scale == 0) bad("rest bonds without their scale");
    if (!bonded.empty() && (!list_valid || bonded.size() != im.list.neighbours.size()))
      bad("rest bonds and neighbour list of different lengths");
    for (const auto b : bonded)
      if (b > 1) bad("a rest-bond flag that is not a flag");
  }
  im.rest_bond_scale = rest_bond_scale;
  im.list.bonds = bonds;
  im.list.bonded = std::move(bonded);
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
    im.list.valid = list_valid;
    if (list_valid) {
      im.list.size_cube_roots(sim.model_.normal == NormalLaw::Jkr, sim.particles_.size());
      im.list.fill_cube_roots(sim.particles_, 0, sim.particles_.size());
    }
    im.energy_scale = energy_scale;
  }
  im.wall_speed_seen = wall_speed;
  return sim;
}

}  // namespace pumpsim::dem
