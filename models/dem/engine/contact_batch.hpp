// Sphere-sphere contacts in batches (structure of arrays), so that the contact laws run
// vectorised over contacts: the force kernel gathers the pairs in reach into a batch (scalar),
// contact_batch_forces runs compose_contact over the batch in one vectorised loop (GCC ivdep: `omp
// simd` would turn the by-reference locals into per-lane arrays, which do not vectorise), and the kernel
// scatters the forces, torques and springs back (scalar, in the batch's order, so the sums are
// deterministic for a thread count). Used for every law that the law table marks batched (all but
// EPSD rolling friction, whose spring history stays in the scalar loop); sphere-wall contacts have
// their own batch (WallBatch, below).
#pragma once
#include <cstdint>
#include <vector>

#include "models/dem/contact/contact_kernel.hpp"
#include "models/dem/contact/registry.hpp"

namespace pumpsim::dem {

inline constexpr int kContactBatchSize = 128;  // 128 pairs x 160 bytes: the batch stays in L1
// The input arrays' length: room for a gather that writes eight rows at a time from a row below the
// batch's size (engine/pair_gather.hpp; 16, so that every array stays a multiple of 64 bytes).
inline constexpr int kContactBatchRows = kContactBatchSize + 16;

// The arrays start on cache lines (alignas(64): every array is a multiple of 64 bytes long, so
// the first of each kind aligns the rest): the laws' 64-byte vector loads and the gather's stores
// then never split a line. Unaligned, the threads' batches sat at different offsets in their lines
// and two threads ran 7 % slower (same results: only where the arrays lie moved; docs/benchmarks.md).
struct ContactBatch {
  int size = 0;
  // In: which pair (list slot k, spheres i and j, index of the pair parameters), x_i - x_j and the
  // radii (found by the gather, which keeps the pairs in reach); the rest is read by index (ContactSources).
  alignas(64) std::int32_t slot[kContactBatchRows];
  std::int32_t i[kContactBatchRows], j[kContactBatchRows], params[kContactBatchRows];
  alignas(64) double dx[kContactBatchRows];
  double dy[kContactBatchRows], dz[kContactBatchRows], dist2[kContactBatchRows];
  double ri[kContactBatchRows], rj[kContactBatchRows];  // the radii (the gather reads them with the positions)
  // In and out: the tangential spring (copied in by the gather, a row read where a gather by slot
  // would be three).
  double sx[kContactBatchRows], sy[kContactBatchRows], sz[kContactBatchRows];
  // In: v_i - v_j, omega_i and omega_j (the kinematic gather, engine/pair_gather.hpp: each Vec3
  // read whole and transposed in registers, where the laws' loop would read it component by
  // component).
  double dvx[kContactBatchRows], dvy[kContactBatchRows], dvz[kContactBatchRows];
  double wix[kContactBatchRows], wiy[kContactBatchRows], wiz[kContactBatchRows];
  double wjx[kContactBatchRows], wjy[kContactBatchRows], wjz[kContactBatchRows];
  // Out: force on i (j gets minus it), torques on i and on j, overlap and smaller radius, whether in
  // contact (the rest of the row is to be ignored when not).
  double fx[kContactBatchSize], fy[kContactBatchSize], fz[kContactBatchSize];
  double tix[kContactBatchSize], tiy[kContactBatchSize], tiz[kContactBatchSize];
  double tjx[kContactBatchSize], tjy[kContactBatchSize], tjz[kContactBatchSize];
  double overlap[kContactBatchSize], min_radius[kContactBatchSize];
  double touching[kContactBatchSize];  // 1 or 0 (a double: one vector type in the loop)
};

// Every field of PairParameters (contact/mixing.hpp), once: X(column, field). A field added there
// is added here, and the columns, their comparison and the row follow.
#define PUMPSIM_PAIR_PARAMETER_FIELDS(X)               \
  X(e_star, effective_youngs_Pa)                       \
  X(g_star, effective_shear_Pa)                        \
  X(beta, damping_beta)                                \
  X(friction, friction)                                \
  X(rolling_friction, rolling_friction)                \
  X(gamma, surface_energy_J_m2)                        \
  X(cohesion, cohesion_energy_density_J_m3)            \
  X(tangential_ratio, tangential_damping_ratio)        \
  X(jkr_c, jkr.c)                                      \
  X(jkr_cbrt_c, jkr.cbrt_c)                            \
  X(jkr_adhesion, jkr.adhesion)                        \
  X(jkr_critical, jkr.critical_overlap_per_cbrt_r)

// The pair parameters as columns, one array per field, indexed like the engine's table (phase_i x
// phases + phase_j): a lane's parameters are then plain gathers of doubles.
struct PairParameterColumns {
#define PUMPSIM_COLUMN(column, field) std::vector<double> column;
  PUMPSIM_PAIR_PARAMETER_FIELDS(PUMPSIM_COLUMN)
#undef PUMPSIM_COLUMN
  bool uniform = false;  // one row, or all rows alike: the parameters are loop invariants
  PairParameterColumns() = default;
  explicit PairParameterColumns(const std::vector<PairParameters>& table) {
    for (const PairParameters& p : table) {
#define PUMPSIM_COLUMN(column, field) column.push_back(p.field);
      PUMPSIM_PAIR_PARAMETER_FIELDS(PUMPSIM_COLUMN)
#undef PUMPSIM_COLUMN
    }
    uniform = !table.empty();
    for (std::size_t k = 1; k < table.size() && uniform; ++k) uniform = same_row(0, k);
  }
  bool same_row(std::size_t a, std::size_t b) const {
#define PUMPSIM_COLUMN(column, field) \
  if ((column)[a] != (column)[b]) return false;
    PUMPSIM_PAIR_PARAMETER_FIELDS(PUMPSIM_COLUMN)
#undef PUMPSIM_COLUMN
    return true;
  }
  PairParameters row(std::int32_t k) const {
    PairParameters p;
#define PUMPSIM_COLUMN(column, field) p.field = (column)[k];
    PUMPSIM_PAIR_PARAMETER_FIELDS(PUMPSIM_COLUMN)
#undef PUMPSIM_COLUMN
    return p;
  }
};

// What the batch reads by its indices: the spheres' masses, and the list's R*^(1/3) (JKR) by slot
// (the positions, radii, velocities and spins come in the batch's rows, from the two gathers).
struct ContactSources {
  const double* mass;
  const double* cbrt_r_star;
};

// The laws that run batched: every law of the combination batched (law_table.hpp; all but EPSD).
constexpr bool laws_batched(NormalLaw n, DampingLaw d, TangentialLaw t, RollingLaw r, CohesionLaw c) {
  return law_batched(n) && law_batched(d) && law_batched(t) && law_batched(r) && law_batched(c);
}
inline bool batched_laws(const ContactModel& m) {
  return laws_batched(m.normal, m.damping, m.tangential, m.rolling, m.cohesion);
}

// Contact forces of every pair of the batch (compose_contact with the given laws), the pair
// parameters of pair e given by parameters_of(b.params[e]).
template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C, typename ParametersOf>
[[gnu::always_inline]] inline void contact_batch_loop(ContactBatch& b, const ContactSources& src, const ParametersOf& parameters_of,
                                                   double dt) {
#pragma GCC ivdep
  for (int e = 0; e < b.size; ++e) {
    const std::int32_t i = b.i[e], j = b.j[e], k = b.slot[e];
    const double ri = b.ri[e], rj = b.rj[e];
    double arm_i, arm_j;
    ContactGeometry g = sphere_contact_geometry(Vec3{b.dx[e], b.dy[e], b.dz[e]}, b.dist2[e], ri, rj, src.mass[i],
                                              src.mass[j], Vec3{b.dvx[e], b.dvy[e], b.dvz[e]},
                                              Vec3{b.wix[e], b.wiy[e], b.wiz[e]}, Vec3{b.wjx[e], b.wjy[e], b.wjz[e]},
                                              arm_i, arm_j);
    if constexpr (N == NormalLaw::Jkr) g.cbrt_r_star = src.cbrt_r_star[k];
    Vec3 shear, rolling_spring;
    if constexpr (law_keeps_spring(T)) shear = {b.sx[e], b.sy[e], b.sz[e]};
    ContactResult res{};
    const bool touching =
        compose_contact<N, D, T, R, C, true>(parameters_of(b.params[e]), g, dt, shear, rolling_spring, res);
    const Vec3 n_x_ft = cross(g.normal, res.force - g.normal * res.normal_force);
    const Vec3 ti = res.rolling_torque - n_x_ft * arm_i, tj = -(res.rolling_torque + n_x_ft * arm_j);
    b.fx[e] = res.force.x;
    b.fy[e] = res.force.y;
    b.fz[e] = res.force.z;
    b.tix[e] = ti.x;
    b.tiy[e] = ti.y;
    b.tiz[e] = ti.z;
    b.tjx[e] = tj.x;
    b.tjy[e] = tj.y;
    b.tjz[e] = tj.z;
    if constexpr (law_keeps_spring(T)) b.sx[e] = shear.x, b.sy[e] = shear.y, b.sz[e] = shear.z;
    b.overlap[e] = g.overlap;
    b.min_radius[e] = ri < rj ? ri : rj;
    b.touching[e] = touching ? 1.0 : 0.0;
  }
}

// Runs loop(parameters_of), parameters_of(k) giving row k of the parameters: read by index, or,
// when all rows are alike, one row held in registers (loop invariants).
template <typename Loop>
[[gnu::always_inline]] inline void with_pair_parameters(const PairParameterColumns& params, const Loop& loop) {
  if (params.uniform) {
    const PairParameters shared = params.row(0);
    loop([&](std::int32_t) -> const PairParameters& { return shared; });
  } else {
    loop([&](std::int32_t k) { return params.row(k); });
  }
}

template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C>
[[gnu::always_inline]] inline void contact_batch_forces(ContactBatch& b, const ContactSources& src,
                                                     const PairParameterColumns& params, double dt) {
  with_pair_parameters(params, [&](const auto& parameters_of) __attribute__((always_inline)) {
    contact_batch_loop<N, D, T, R, C>(b, src, parameters_of, dt);
  });
}

// Sphere-wall contacts in batches, the same way: the wall gather (engine/wall_gather.hpp) writes each
// candidate's geometry into the batch, the laws run over it vectorised, the kernel adds the results
// to the sphere and the wall.
struct WallBatch {  // aligned as ContactBatch
  int size = 0;
  // In: the wall history's index, the sphere, the index of the pair parameters, and the geometry
  // (written by the wall gather, engine/wall_gather.hpp: room for eight rows from a row below the size).
  alignas(64) std::int32_t slot[kContactBatchRows];
  std::int32_t i[kContactBatchRows], params[kContactBatchRows];
  alignas(64) double overlap[kContactBatchRows];
  double nx[kContactBatchRows], ny[kContactBatchRows], nz[kContactBatchRows];
  double vx[kContactBatchRows], vy[kContactBatchRows], vz[kContactBatchRows];  // relative velocity, contact point
  double wx[kContactBatchRows], wy[kContactBatchRows], wz[kContactBatchRows];  // relative angular velocity
  double radius[kContactBatchRows], mass[kContactBatchRows], sjkr_area[kContactBatchRows], cbrt_radius[kContactBatchRows];
  double px[kContactBatchRows], py[kContactBatchRows], pz[kContactBatchRows];  // contact point (the kernel's, for the wall torque)
  // Out: the spring, the force and torque on the sphere, the rolling torque, whether in contact.
  double sx[kContactBatchSize], sy[kContactBatchSize], sz[kContactBatchSize];
  double fx[kContactBatchSize], fy[kContactBatchSize], fz[kContactBatchSize];
  double tx[kContactBatchSize], ty[kContactBatchSize], tz[kContactBatchSize];
  double rx[kContactBatchSize], ry[kContactBatchSize], rz[kContactBatchSize];
  double touching[kContactBatchSize];
};

template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C, typename ParametersOf>
[[gnu::always_inline]] inline void wall_batch_loop(WallBatch& b, const Vec3* springs, const ParametersOf& parameters_of,
                                                   double dt) {
#pragma GCC ivdep
  for (int e = 0; e < b.size; ++e) {
    ContactGeometry g;
    g.overlap = b.overlap[e];
    g.normal = {b.nx[e], b.ny[e], b.nz[e]};
    g.relative_velocity = {b.vx[e], b.vy[e], b.vz[e]};
    g.relative_angular_velocity = {b.wx[e], b.wy[e], b.wz[e]};
    g.r_star = b.radius[e];
    g.m_star = b.mass[e];
    g.rolling_radius = b.radius[e];
    g.sjkr_area = b.sjkr_area[e];
    g.cbrt_r_star = b.cbrt_radius[e];
    Vec3 shear, rolling_spring;
    if constexpr (law_keeps_spring(T)) shear = springs[b.slot[e]];
    ContactResult res{};
    const bool touching =
        compose_contact<N, D, T, R, C, true>(parameters_of(b.params[e]), g, dt, shear, rolling_spring, res);
    const double arm = b.radius[e] - g.overlap;
    const Vec3 n_x_ft = cross(g.normal, res.force - g.normal * res.normal_force);
    const Vec3 torque = res.rolling_torque - n_x_ft * arm;
    if constexpr (law_keeps_spring(T)) b.sx[e] = shear.x, b.sy[e] = shear.y, b.sz[e] = shear.z;
    b.fx[e] = res.force.x;
    b.fy[e] = res.force.y;
    b.fz[e] = res.force.z;
    b.tx[e] = torque.x;
    b.ty[e] = torque.y;
    b.tz[e] = torque.z;
    b.rx[e] = res.rolling_torque.x;
    b.ry[e] = res.rolling_torque.y;
    b.rz[e] = res.rolling_torque.z;
    b.touching[e] = touching ? 1.0 : 0.0;
  }
}

template <NormalLaw N, DampingLaw D, TangentialLaw T, RollingLaw R, CohesionLaw C>
[[gnu::always_inline]] inline void wall_batch_forces(WallBatch& b, const Vec3* springs,
                                                     const PairParameterColumns& params, double dt) {
  with_pair_parameters(params, [&](const auto& parameters_of) __attribute__((always_inline)) {
    wall_batch_loop<N, D, T, R, C>(b, springs, parameters_of, dt);
  });
}

// The batch function for the model's laws, compiled for AVX-512, AVX2 + FMA and the baseline and
// picked at load time for this CPU (GCC's target_clones); nullptr when the laws are not batched.
using ContactBatchFunction = void (*)(ContactBatch&, const ContactSources&, const PairParameterColumns&, double);
ContactBatchFunction contact_batch_function(const ContactModel& m);
using WallBatchFunction = void (*)(WallBatch&, const Vec3* springs, const PairParameterColumns&, double);
WallBatchFunction wall_batch_function(const ContactModel& m);

}  // namespace pumpsim::dem
