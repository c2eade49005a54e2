#include "models/dem/engine/wall_layer.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "src/core/units.hpp"

namespace pumpsim::dem {

namespace {
// A unit vector perpendicular to a cylinder's axis: the azimuth's zero (as make_cone picks one).
Vec3 cylinder_zero_direction(const Wall& w) {
  const Vec3 trial = std::fabs(w.axis.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  return normalized(trial - w.axis * dot(trial, w.axis));
}
// An angle in [0, 2 pi) to an index in [0, count).
int angle_index(double angle, int count) {
  const double two_pi = 2 * units::pi;
  double a = std::fmod(angle, two_pi);
  if (a < 0) a += two_pi;
  return std::min(count - 1, static_cast<int>(a / two_pi * count));
}
}  // namespace

void WallLayer::build(const std::vector<Wall>& walls, const std::vector<LubricatingLayerLaw>& table,
                      std::size_t n_phases, std::size_t n_wall_materials, double patch_m, bool at_centre) {
  walls_.clear();
  at_centre_ = at_centre;
  patch_area_.clear();
  band_reach_.assign(walls.size(), 0.0);
  patch_ring_.clear();
  ring_area_.clear();
  occupied_.clear();
  band_.clear();
  particle_force_.clear();
  particle_torque_.clear();
  table_ = table;
  n_wall_materials_ = n_wall_materials;
  if (table.empty()) return;
  if (table.size() != n_phases * n_wall_materials)
    throw std::invalid_argument("lubricating-layer table: one entry per particle class and wall material expected");
  for (std::size_t iw = 0; iw < walls.size(); ++iw) {
    const Wall& w = walls[iw];
    LayeredWall lw;
    lw.wall = iw;
    lw.phase_on.assign(n_phases, 0);
    bool any = false;
    for (std::size_t ph = 0; ph < n_phases; ++ph) {
      const auto& law = table[ph * n_wall_materials + static_cast<std::size_t>(w.material)];
      if (!law.enabled) continue;
      if (!(law.thickness_m > 0) || !(law.yield_stress_Pa >= 0) || !(law.viscous_constant_Pa_s_m >= 0) ||
          !(law.regularisation_speed_m_s >= 0) || !(law.reach_through_gap_fraction >= 0))
        throw std::invalid_argument(fmt::format(
            "lubricating layer of class {} on wall '{}': thickness must be > 0 m, stresses, viscous constant, "
            "regularisation speed and reach-through fraction >= 0",
            ph, w.name));
      lw.phase_on[ph] = 1;
      band_reach_[iw] = std::max(band_reach_[iw], law.thickness_m);
      any = true;
    }
    if (!any) continue;
    if (!(patch_m > 0)) throw std::invalid_argument("lubricating layer: the wall patch size must be > 0 m");
    lw.first_patch = static_cast<int>(patch_area_.size());
    if (w.shape == WallShape::Cylinder && w.length > 0 && w.inside) {
      lw.rings = std::max(1, static_cast<int>(std::ceil(w.length / patch_m - 1e-9)));
      lw.ring_step = w.length / lw.rings;
      lw.around = std::max(1, static_cast<int>(std::lround(2 * units::pi * w.radius / patch_m)));
      const double area = w.radius * (2 * units::pi / lw.around) * lw.ring_step;
      patch_area_.insert(patch_area_.end(), static_cast<std::size_t>(lw.rings) * lw.around, area);
    } else if (w.shape == WallShape::Torus) {
      // Rings along the bend's angle (arc length at the tube's centre line ~ patch_m), patches
      // around the tube by the tube angle psi (0 at the extrados); dA = r (R_b + r cos psi) dpsi dphi.
      lw.rings = std::max(1, static_cast<int>(std::lround(w.radius * w.sweep_rad / patch_m)));
      lw.ring_step = w.sweep_rad / lw.rings;
      lw.around = std::max(1, static_cast<int>(std::lround(2 * units::pi * w.tube_radius / patch_m)));
      const double dpsi = 2 * units::pi / lw.around, r = w.tube_radius;
      for (int ring = 0; ring < lw.rings; ++ring)
        for (int k = 0; k < lw.around; ++k) {
          const double psi0 = -units::pi + k * dpsi, psi1 = psi0 + dpsi;
          patch_area_.push_back(r * lw.ring_step * (w.radius * dpsi + r * (std::sin(psi1) - std::sin(psi0))));
        }
    } else if (w.shape == WallShape::Plane && w.radius > 0) {
      // A plate: a square grid of side 2 x radius (the patched extent) centred on the origin, each
      // patch its own ring (an empty patch hands its area to none: the concrete is not there).
      const int per_side = std::max(1, static_cast<int>(std::ceil(2 * w.radius / patch_m - 1e-9)));
      lw.ring_step = 2 * w.radius / per_side;
      lw.rings = per_side * per_side;
      lw.around = 1;
      patch_area_.insert(patch_area_.end(), static_cast<std::size_t>(lw.rings), lw.ring_step * lw.ring_step);
    } else {
      throw std::invalid_argument(fmt::format(
          "lubricating layer on wall '{}': only a bounded cylinder touched from inside, a torus segment (a pipe) or "
          "a plane with a patched extent (radius > 0: a plate) can carry it",
          w.name));
    }
    // Each patch's ring (numbered over all walls) and each ring's area, summed in patch order.
    for (int ring = 0; ring < lw.rings; ++ring) {
      const int begin = lw.first_patch + ring * lw.around;
      double area = 0;
      for (int k = begin; k < begin + lw.around; ++k) {
        area += patch_area_[static_cast<std::size_t>(k)];
        patch_ring_.push_back(static_cast<std::int32_t>(ring_area_.size()));
      }
      ring_area_.push_back(area);
    }
    walls_.push_back(std::move(lw));
  }
  patch_weight_.assign(patch_area_.size(), 0.0);
  patch_slip_.assign(patch_area_.size(), Vec3{});
  patch_area_eff_.assign(patch_area_.size(), 0.0);
}

double WallLayer::band_reach(std::size_t wall) const { return wall < band_reach_.size() ? band_reach_[wall] : 0.0; }

int WallLayer::patch_index(const LayeredWall& lw, const Wall& w, const Vec3& x) const {
  const Vec3 rel = x - w.origin;
  if (w.shape == WallShape::Plane) {  // the plate's square grid; a point beyond it takes the edge patch
    const int per_side = static_cast<int>(std::lround(2 * w.radius / lw.ring_step));
    const Vec3 e1 = cylinder_zero_direction(w), e2 = cross(w.axis, e1);
    const auto cell = [&](double c) {
      return std::clamp(static_cast<int>(std::floor((c + w.radius) / lw.ring_step)), 0, per_side - 1);
    };
    return lw.first_patch + cell(dot(rel, e2)) * per_side + cell(dot(rel, e1));
  }
  if (w.shape == WallShape::Cylinder) {
    const double s = dot(rel, w.axis);
    const int ring = std::clamp(static_cast<int>(std::floor(s / lw.ring_step)), 0, lw.rings - 1);
    const Vec3 e1 = cylinder_zero_direction(w), e2 = cross(w.axis, e1);
    const int k = angle_index(std::atan2(dot(rel, e2), dot(rel, e1)) + units::pi, lw.around);
    return lw.first_patch + ring * lw.around + k;
  }
  // Torus.
  const double z = dot(rel, w.axis);
  const Vec3 in_plane = rel - w.axis * z;
  const double rho = norm(in_plane);
  const Vec3 side = cross(w.axis, w.reference);
  double phi = std::atan2(dot(in_plane, side), dot(in_plane, w.reference));
  if (phi < 0) phi += 2 * units::pi;
  const int ring = std::clamp(static_cast<int>(std::floor(phi / lw.ring_step)), 0, lw.rings - 1);
  const double psi = std::atan2(z, rho - w.radius);  // (-pi, pi], 0 at the extrados
  const int k = angle_index(psi + units::pi, lw.around);
  return lw.first_patch + ring * lw.around + k;
}

int WallLayer::patch_of(const std::vector<Wall>& walls, std::size_t wall, const Vec3& point) const {
  for (const auto& lw : walls_)
    if (lw.wall == wall) return patch_index(lw, walls[wall], point);
  return -1;
}
double WallLayer::patch_area_m2(std::size_t wall, int patch) const {
  (void)wall;
  return patch_area_.at(static_cast<std::size_t>(patch));
}
int WallLayer::patches_per_ring(std::size_t wall) const {
  for (const auto& lw : walls_)
    if (lw.wall == wall) return lw.around;
  return 0;
}

void WallLayer::apply(const Particles& p, std::vector<Wall>& walls, Vec3* force, Vec3* torque, double dt,
                      int threads, const std::vector<std::vector<std::int32_t>>* near_spheres) {
  const std::size_t n = p.size();
  // The spheres that may be in a band: those listed near a layered wall (ascending, each once), or
  // every sphere. Per candidate its patch, wall, weight, slip, normal; the last step's band spheres
  // and occupied patches zeroed, so that a step costs the band, not every sphere and patch.
  candidates_.clear();
  if (near_spheres != nullptr && near_spheres->size() == walls.size()) {
    for (const auto& lw : walls_) {  // merged into the scratch and swapped back: no allocation once sized
      const auto& listed = (*near_spheres)[lw.wall];
      merged_.resize(candidates_.size() + listed.size());
      merged_.erase(std::set_union(candidates_.begin(), candidates_.end(), listed.begin(), listed.end(), merged_.begin()),
                    merged_.end());
      candidates_.swap(merged_);
    }
  } else {
    candidates_.resize(n);
    for (std::size_t i = 0; i < n; ++i) candidates_[i] = static_cast<std::int32_t>(i);
  }
  const std::size_t nc = candidates_.size();
  patch_.assign(nc, -1);
  layered_wall_.resize(nc);
  weight_.resize(nc);
  slip_.resize(nc);
  normal_.resize(nc);
  reach_flag_.assign(nc, 0);
  for (const std::int32_t k : occupied_) {
    patch_weight_[static_cast<std::size_t>(k)] = 0;
    patch_slip_[static_cast<std::size_t>(k)] = {};
    patch_area_eff_[static_cast<std::size_t>(k)] = 0;
  }
  occupied_.clear();
  force_by_wall_.assign(walls.size(), Vec3{});
  if (particle_force_.size() != n) {
    particle_force_.assign(n, Vec3{});
    particle_torque_.assign(n, Vec3{});
  } else {
    for (const std::int32_t i : band_) {
      particle_force_[static_cast<std::size_t>(i)] = {};
      particle_torque_[static_cast<std::size_t>(i)] = {};
    }
  }
  band_.clear();
  last_ = LayerStepRecord{};
  const std::size_t nmat = n_wall_materials_;
  const auto n_candidates = static_cast<std::int64_t>(nc);
  // 1. Each particle's layered wall (the nearest whose band it is in), its patch, weight and slip.
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t c = 0; c < n_candidates; ++c) {
    const auto i = static_cast<std::size_t>(candidates_[static_cast<std::size_t>(c)]);
    const double r = p.radius[i];
    double best_gap = 0;
    int best = -1;
    WallContactGeometry best_g;
    for (std::size_t q = 0; q < walls_.size(); ++q) {
      const LayeredWall& lw = walls_[q];
      if (!lw.phase_on[p.phase[i]]) continue;
      const Wall& w = walls[lw.wall];
      const auto& law = table_[p.phase[i] * nmat + static_cast<std::size_t>(w.material)];
      if (!wall_may_touch(w, p.position[i], r, law.thickness_m)) continue;
      const WallContactGeometry g = wall_contact_geometry(w, p.position[i], r);
      if (!g.candidate) continue;
      const double gap = -g.overlap;
      if (gap > law.thickness_m) continue;
      if (best < 0 || gap < best_gap) best = static_cast<int>(q), best_gap = gap, best_g = g;
    }
    if (best < 0) continue;
    const LayeredWall& lw = walls_[static_cast<std::size_t>(best)];
    const Wall& w = walls[lw.wall];
    const auto& law = table_[p.phase[i] * nmat + static_cast<std::size_t>(w.material)];
    if (law.reach_through && best_gap < law.reach_through_gap_fraction * law.thickness_m) {
      reach_flag_[static_cast<std::size_t>(c)] = 1;  // Coulomb friction where it touches; no share of the layer
      continue;
    }
    const Vec3 nrm = best_g.normal;  // from the wall to the centre
    // The velocity of the sphere's point nearest the wall, x - r n, minus the wall's there (at_centre:
    // the centre's velocity).
    const Vec3 point = p.position[i] - nrm * r;
    const Vec3 spin_part = at_centre_ ? Vec3{} : cross(p.angular_velocity[i], nrm) * r;
    const Vec3 u = p.velocity[i] - spin_part - wall_point_velocity(w, best_g.contact_point);
    const auto cc = static_cast<std::size_t>(c);
    patch_[cc] = patch_index(lw, w, point);
    layered_wall_[cc] = best;
    weight_[cc] = units::pi * r * r;
    slip_[cc] = u - nrm * dot(u, nrm);
    normal_[cc] = nrm;
  }
  // 2. Patch sums, in particle order (deterministic for any thread count); the occupied patches.
  for (std::size_t c = 0; c < nc; ++c) {
    last_.reach_through += reach_flag_[c];
    const std::int32_t k = patch_[c];
    if (k < 0) continue;
    const auto kk = static_cast<std::size_t>(k);
    if (patch_weight_[kk] == 0) occupied_.push_back(k);
    patch_weight_[kk] += weight_[c];
    patch_slip_[kk] += slip_[c] * weight_[c];
    band_.push_back(candidates_[c]);
    ++last_.band_particles;
  }
  // 3. Each ring's area to its occupied patches (in proportion to theirs), ring by ring, each
  // ring's patches in order.
  std::sort(occupied_.begin(), occupied_.end());
  for (std::size_t first = 0; first < occupied_.size();) {
    const std::int32_t ring = patch_ring_[static_cast<std::size_t>(occupied_[first])];
    std::size_t last = first;
    double occupied_area = 0;
    for (; last < occupied_.size() && patch_ring_[static_cast<std::size_t>(occupied_[last])] == ring; ++last)
      occupied_area += patch_area_[static_cast<std::size_t>(occupied_[last])];
    const double ring_area = ring_area_[static_cast<std::size_t>(ring)];
    ++last_.occupied_rings;
    last_.occupied_patches += static_cast<std::int64_t>(last - first);
    last_.wetted_area_m2 += ring_area;
    const double scale = ring_area / occupied_area;
    for (; first < last; ++first) {
      const auto k = static_cast<std::size_t>(occupied_[first]);
      patch_area_eff_[k] = patch_area_[k] * scale;
    }
  }
  // 4. The forces: particle i's share of its patch's A tau_w(|u|) along -u, projected on its own
  // tangent plane, at its point nearest the wall. tau_w(s) / s is finite at s = 0 (regularised).
  // Each particle's on the threads (its own slots), then the sums over particles in their order
  // (the same bits for any thread count).
  yield_part_.assign(nc, 0.0);
  viscous_part_.assign(nc, 0.0);
  capped_.assign(nc, 0);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::int64_t c = 0; c < n_candidates; ++c) {
    const auto cc = static_cast<std::size_t>(c);
    const std::int32_t k = patch_[cc];
    if (k < 0) continue;
    const auto i = static_cast<std::size_t>(candidates_[cc]);
    const auto kk = static_cast<std::size_t>(k);
    const Vec3 u_patch = patch_slip_[kk] * (1.0 / patch_weight_[kk]);
    const double s = norm(u_patch);
    const LayeredWall& lw = walls_[static_cast<std::size_t>(layered_wall_[cc])];
    const Wall& w = walls[lw.wall];
    const auto& law = table_[p.phase[i] * nmat + static_cast<std::size_t>(w.material)];
    const double ue = law.regularisation_speed_m_s;
    const double yield_per_speed = ue > 0 ? law.yield_stress_Pa / std::sqrt(s * s + ue * ue)
                                          : (s > 0 ? law.yield_stress_Pa / s : 0.0);
    const double share = patch_area_eff_[kk] * weight_[cc] / patch_weight_[kk];  // m^2
    const Vec3& nrm = normal_[cc];
    const Vec3 along = u_patch - nrm * dot(u_patch, nrm);
    const double base = share * (yield_per_speed + law.viscous_constant_Pa_s_m);  // N s/m
    const double cap = 0.5 * p.mass[i] / dt;                                       // c dt / m <= 1/2
    double drag = base;
    if (drag > cap) drag = cap, capped_[cc] = 1;
    const double scale = base > 0 ? drag / base : 1.0;
    const Vec3 f = along * (-drag);
    const Vec3 lever = nrm * (-p.radius[i]);
    const Vec3 tq = at_centre_ ? Vec3{} : cross(lever, f);  // at_centre: the force acts at the centre
    force[i] += f;
    torque[i] += tq;
    particle_force_[i] = f;
    particle_torque_[i] = tq;
    yield_part_[cc] = scale * share * yield_per_speed * s;
    viscous_part_[cc] = scale * share * law.viscous_constant_Pa_s_m * s;
  }
  double yield_sum = 0, viscous_sum = 0, power = 0;
  for (std::size_t c = 0; c < nc; ++c) {
    if (patch_[c] < 0) continue;
    const auto i = static_cast<std::size_t>(candidates_[c]);
    Wall& w = walls[walls_[static_cast<std::size_t>(layered_wall_[c])].wall];
    const Vec3& f = particle_force_[i];
    const Vec3 contact = at_centre_ ? p.position[i] : p.position[i] + normal_[c] * (-p.radius[i]);
    w.force -= f;
    w.torque -= cross(contact - w.origin, f);
    force_by_wall_[walls_[static_cast<std::size_t>(layered_wall_[c])].wall] += f;
    last_.capped_particles += capped_[c];
    yield_sum += yield_part_[c];
    viscous_sum += viscous_part_[c];
    power -= dot(f, slip_[c]);
  }
  last_.yield_force_N = yield_sum;
  last_.viscous_force_N = viscous_sum;
  last_.power_W = power;
}

}  // namespace pumpsim::dem
