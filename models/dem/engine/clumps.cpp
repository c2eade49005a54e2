#include "models/dem/engine/clumps.hpp"

#include <Eigen/Dense>
#include <fmt/format.h>
#include <stdexcept>

namespace pumpsim::dem {

Vec3 clump_angular_velocity(const Clump& c, const Particles& p) {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < c.members.size(); ++k) {
    const std::size_t i = c.members[k];
    const Eigen::Vector3d r(c.offsets[k].x, c.offsets[k].y, c.offsets[k].z);
    inertia += p.mass[i] * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()) +
               p.inertia[i] * Eigen::Matrix3d::Identity();
  }
  // Symmetric positive definite (every member a sphere of non-zero inertia): Cholesky.
  const Eigen::Vector3d omega =
      inertia.llt().solve(Eigen::Vector3d(c.angular_momentum.x, c.angular_momentum.y, c.angular_momentum.z));
  return {omega.x(), omega.y(), omega.z()};
}

Clump make_clump(const std::vector<std::size_t>& members, int index, Particles& p) {
  if (members.size() < 2) throw std::invalid_argument("a clump needs at least two particles");
  Clump c;
  c.members = members;
  Vec3 momentum;
  for (auto i : members) {
    if (i >= p.size() || p.clump[i] >= 0)
      throw std::invalid_argument(fmt::format("particle {} cannot join a clump (unknown or already in one)", i));
    c.mass += p.mass[i];
    c.centre += p.position[i] * p.mass[i];
    momentum += p.velocity[i] * p.mass[i];
  }
  c.centre *= 1.0 / c.mass;
  c.velocity = momentum * (1.0 / c.mass);
  for (auto i : members) {
    c.offsets.push_back(p.position[i] - c.centre);
    c.angular_momentum += cross(c.offsets.back(), (p.velocity[i] - c.velocity) * p.mass[i]) +
                          p.angular_velocity[i] * p.inertia[i];
  }
  c.angular_velocity = clump_angular_velocity(c, p);
  for (std::size_t k = 0; k < members.size(); ++k) {
    const std::size_t i = members[k];
    p.clump[i] = index;
    p.velocity[i] = c.velocity + cross(c.angular_velocity, c.offsets[k]);
    p.angular_velocity[i] = c.angular_velocity;
  }
  return c;
}

void update_clump_velocities(Clump& c, Particles& p) {
  c.angular_velocity = clump_angular_velocity(c, p);
  for (std::size_t k = 0; k < c.members.size(); ++k) {
    p.velocity[c.members[k]] = c.velocity + cross(c.angular_velocity, c.offsets[k]);
    p.angular_velocity[c.members[k]] = c.angular_velocity;
  }
}

void sum_clump_forces(Clump& c, const Particles& p) {
  c.force = {};
  c.torque = {};
  for (std::size_t k = 0; k < c.members.size(); ++k) {
    const std::size_t i = c.members[k];
    c.force += p.force[i];
    c.torque += cross(c.offsets[k], p.force[i]) + p.torque[i];
  }
}

bool clump_first_half(Clump& c, Particles& p, double dt, const Vec3* x0, double limit2) {
  const double h = 0.5 * dt;
  c.velocity += c.force * (h / c.mass);
  c.angular_momentum += c.torque * h;
  c.centre += c.velocity * dt;
  const Vec3 omega = clump_angular_velocity(c, p);
  const double wn = norm(omega);
  if (wn > 0)
    for (auto& r : c.offsets) r = rotate(r, omega * (1.0 / wn), wn * dt);
  bool moved = false;
  for (std::size_t k = 0; k < c.members.size(); ++k) {
    const std::size_t i = c.members[k];
    p.position[i] = c.centre + c.offsets[k];
    if (x0 != nullptr && norm2(p.position[i] - x0[i]) > limit2) moved = true;
  }
  update_clump_velocities(c, p);
  return moved;
}

void clump_second_half(Clump& c, Particles& p, double dt) {
  const double h = 0.5 * dt;
  c.velocity += c.force * (h / c.mass);
  c.angular_momentum += c.torque * h;
  update_clump_velocities(c, p);
}

}  // namespace pumpsim::dem
