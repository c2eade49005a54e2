#include "models/dem/export/liggghts.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "models/dem/cases/calibration.hpp"
#include "models/dem/contact/mixing.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

namespace {

struct Triangle {
  Vec3 a, b, c;
};

void add_quad(std::vector<Triangle>& t, const Vec3& p00, const Vec3& p10, const Vec3& p11, const Vec3& p01) {
  t.push_back({p00, p10, p11});
  t.push_back({p00, p11, p01});
}

// Rings of the pipe wall along the centreline, joined by quads.
std::vector<Triangle> pipe_mesh(const PipePath& path, int around) {
  std::vector<double> stations;
  const int n_h = std::max(1, static_cast<int>(std::ceil(path.horizontal_length_m / 0.05)));
  const int n_b = 24;
  const int n_v = std::max(1, static_cast<int>(std::ceil(path.vertical_length_m / 0.05)));
  for (int i = 0; i <= n_h; ++i) stations.push_back(path.horizontal_length_m * i / n_h);
  for (int i = 1; i <= n_b; ++i) stations.push_back(path.horizontal_length_m + path.bend_length_m() * i / n_b);
  for (int i = 1; i <= n_v; ++i)
    stations.push_back(path.horizontal_length_m + path.bend_length_m() + path.vertical_length_m * i / n_v);
  const double r = 0.5 * path.diameter_m;
  const auto ring = [&](double s, int k) {
    const Vec3 t = path.tangent(s);
    const Vec3 side{0, 1, 0};             // the bend lies in the x-z plane: y is always normal
    const Vec3 up = cross(t, side);       // in-plane normal to the centreline
    const double phi = 2 * units::pi * k / around;
    return path.point(s) + side * (r * std::cos(phi)) + up * (r * std::sin(phi));
  };
  std::vector<Triangle> tris;
  for (size_t i = 0; i + 1 < stations.size(); ++i)
    for (int k = 0; k < around; ++k)
      add_quad(tris, ring(stations[i], k), ring(stations[i + 1], k), ring(stations[i + 1], k + 1),
               ring(stations[i], k + 1));
  return tris;
}

// A disc facing +x at x = x0 (the piston), as a fan.
std::vector<Triangle> piston_mesh(double x0, double radius, int around) {
  std::vector<Triangle> tris;
  const Vec3 c{x0, 0, 0};
  for (int k = 0; k < around; ++k) {
    const double a0 = 2 * units::pi * k / around, a1 = 2 * units::pi * (k + 1) / around;
    tris.push_back({c, c + Vec3{0, radius * std::cos(a0), radius * std::sin(a0)},
                    c + Vec3{0, radius * std::cos(a1), radius * std::sin(a1)}});
  }
  return tris;
}

std::string stl(const std::string& name, const std::vector<Triangle>& tris) {
  std::string out = "solid " + name + "\n";
  for (const auto& t : tris) {
    const Vec3 n = normalized(cross(t.b - t.a, t.c - t.a));
    out += fmt::format("facet normal {:.9g} {:.9g} {:.9g}\n outer loop\n", n.x, n.y, n.z);
    for (const Vec3* v : {&t.a, &t.b, &t.c})
      out += fmt::format("  vertex {:.9g} {:.9g} {:.9g}\n", v->x, v->y, v->z);
    out += " endloop\nendfacet\n";
  }
  return out + "endsolid " + name + "\n";
}

}  // namespace

double sjkr_energy_density_matching_jkr(double gamma, double r_star, double e_star) {
  if (gamma <= 0 || r_star <= 0) return 0.0;
  const double a0 = std::cbrt(9 * units::pi * gamma * r_star * r_star / e_star);
  return 1.5 * gamma * r_star / (a0 * a0);
}

LiggghtsExportSpec default_liggghts_export() {
  LiggghtsExportSpec s;
  s.setup.reduction.mp_diameter_m = 0.004;     // the paper's MP (section 2.3)
  s.setup.reduction.shear_modulus_scale = 1.0; // the glass's real modulus
  return s;
}

LiggghtsExportResult export_liggghts(const LiggghtsExportSpec& spec) {
  const PumpSetup setup = make_pump_setup(spec.setup);
  const PipePath& path = setup.path;
  const double g_scale = spec.setup.reduction.shear_modulus_scale;
  // Materials: the fine glass for MP, the coarse glass for CAP (section 2.1.2), the steel.
  const ElasticMaterial cap = scaled_material(paper_glass(), g_scale, setup.ept.cap_density_kg_m3);
  const ElasticMaterial mp = scaled_material(paper_fine_glass(), g_scale, setup.ept.mp_density_kg_m3);
  const ElasticMaterial steel = scaled_material(paper_steel(), g_scale, paper_steel().density_kg_m3);

  double r_cap_mean = 0, r_min = 1e300;
  std::size_t n_cap = 0;
  for (const auto& p : setup.plug.particles) {
    r_min = std::min(r_min, p.radius_m);
    if (p.kind == ParticleKind::CAP) {
      r_cap_mean += p.radius_m;
      ++n_cap;
    }
  }
  r_cap_mean = n_cap ? r_cap_mean / static_cast<double>(n_cap) : 0.5 * setup.classes.front().diameter_m;
  const double r_mp = 0.5 * spec.setup.reduction.mp_diameter_m;
  const double dt = spec.rayleigh_fraction * std::min(rayleigh_time_step(r_min, cap), rayleigh_time_step(r_min, mp));

  LiggghtsExportResult result;
  result.particles = setup.plug.particles.size();
  result.time_step_s = dt;
  const double full_travel =
      path.total_length_m() - spec.setup.plug_length_m - spec.setup.piston_start_m;  // front at the top
  result.end_time_s = spec.end_time_s > 0 ? spec.end_time_s : full_travel / spec.setup.piston_speed_m_s;
  result.total_steps = static_cast<std::int64_t>(std::ceil(result.end_time_s / dt));
  const std::int64_t thermo = spec.thermo_interval_steps > 0
                                  ? spec.thermo_interval_steps
                                  : std::max<std::int64_t>(1, static_cast<std::int64_t>(1e-3 / dt));
  const std::int64_t dump = spec.dump_interval_steps > 0
                                ? spec.dump_interval_steps
                                : std::max<std::int64_t>(1, static_cast<std::int64_t>(0.05 / dt));

  // Stages of the piston: horizontal, bend, vertical, in steps (the last may be cut by end time).
  const double v = spec.setup.piston_speed_m_s;
  const double t_h = (path.horizontal_length_m - spec.setup.piston_start_m) / v;
  const double t_b = path.bend_length_m() / v;
  std::vector<std::pair<std::string, std::int64_t>> stages;
  std::int64_t remaining = result.total_steps;
  const auto take = [&](double seconds) {
    const std::int64_t n = std::min<std::int64_t>(remaining, static_cast<std::int64_t>(std::llround(seconds / dt)));
    remaining -= n;
    return n;
  };
  const std::int64_t n_h = take(t_h), n_b = take(t_b), n_v = remaining;

  // Pair coefficients: types 1 CAP, 2 MP, 3 wall.
  const auto& c = setup.contacts;
  const auto coef = [&](int i, int j) -> const InteractionCoefficients& {
    if (i > j) std::swap(i, j);
    if (i == 1 && j == 1) return c[PairType::CapCap];
    if (i == 1 && j == 2) return c[PairType::MpCap];
    if (i == 2 && j == 2) return c[PairType::MpMp];
    if (i == 1 && j == 3) return c[PairType::CapWall];
    if (i == 2 && j == 3) return c[PairType::MpWall];
    return c[PairType::CapWall];  // wall-wall: never used
  };
  const ElasticMaterial* mat[4] = {nullptr, &cap, &mp, &steel};
  const double radius_of[4] = {0, r_cap_mean, r_mp, 0};
  const auto matrix = [&](auto value) {
    std::string s;
    for (int i = 1; i <= 3; ++i) {
      s += " &\n   ";
      for (int j = 1; j <= 3; ++j) s += fmt::format(" {:.6g}", value(i, j));
    }
    return s;
  };
  const auto ced = [&](int i, int j) {
    const double rs = effective_radius(radius_of[i] > 0 ? radius_of[i] : radius_of[j],
                                       radius_of[i] > 0 && radius_of[j] > 0 ? radius_of[j] : 0.0);
    return sjkr_energy_density_matching_jkr(coef(i, j).surface_energy_J_m2, rs,
                                            effective_youngs_modulus(*mat[i], *mat[j]));
  };

  std::ostringstream deck;
  deck << fmt::format(
      "# pumpsim export liggghts: Hao et al. (2021) DEM pumping case, section 3.4.2, for LIGGGHTS 3.8\n"
      "# mix {mix}, piston {v} m/s, MP {mp:.1f} mm, modulus x {gs:g}, plug {L:.3f} m from a piston at {s0:.3f} m, seed {seed}\n"
      "# {n} particles; dt {dt:.3e} s (= {rf} x Rayleigh); {steps} steps to t = {te:.3f} s\n"
      "# run: mpirun -np 16 liggghts -in in.pump   (see README.txt)\n"
      "atom_style   granular\n"
      "atom_modify  map array\n"
      "boundary     f f f\n"
      "newton       off\n"
      "communicate  single vel yes\n"
      "units        si\n"
      "read_data    plug.data\n"
      "neighbor     {skin:.6g} bin\n"
      "neigh_modify delay 0\n\n"
      "# materials: 1 CAP (coarse glass + paste layer), 2 MP (fine glass), 3 steel (section 2.1.2, 2.3)\n"
      "hard_particles yes\n"
      "fix m1 all property/global youngsModulus peratomtype {E1:.6g} {E2:.6g} {E3:.6g}\n"
      "fix m2 all property/global poissonsRatio peratomtype {nu1} {nu2} {nu3}\n",
      fmt::arg("mix", spec.setup.mix_id), fmt::arg("v", v), fmt::arg("mp", units::m_to_mm(2 * r_mp)),
      fmt::arg("gs", g_scale), fmt::arg("L", spec.setup.plug_length_m), fmt::arg("s0", spec.setup.piston_start_m),
      fmt::arg("seed", spec.setup.reduction.seed), fmt::arg("n", result.particles), fmt::arg("dt", dt),
      fmt::arg("rf", spec.rayleigh_fraction), fmt::arg("steps", result.total_steps), fmt::arg("te", result.end_time_s),
      fmt::arg("skin", 0.4 * r_mp), fmt::arg("E1", cap.youngs_modulus_Pa), fmt::arg("E2", mp.youngs_modulus_Pa),
      fmt::arg("E3", steel.youngs_modulus_Pa), fmt::arg("nu1", cap.poisson_ratio), fmt::arg("nu2", mp.poisson_ratio),
      fmt::arg("nu3", steel.poisson_ratio));
  deck << "# data/contact_parameters.csv, mix " << spec.setup.mix_id << " (1-1 CAP-CAP, 1-2 MP-CAP, 2-2 MP-MP, i-3 wall)\n";
  deck << "fix m3 all property/global coefficientRestitution peratomtypepair 3"
       << matrix([&](int i, int j) { return coef(i, j).restitution; }) << "\n";
  deck << "fix m4 all property/global coefficientFriction peratomtypepair 3"
       << matrix([&](int i, int j) { return coef(i, j).static_friction; }) << "\n";
  deck << "fix m5 all property/global coefficientRollingFriction peratomtypepair 3"
       << matrix([&](int i, int j) { return coef(i, j).rolling_friction; }) << "\n";
  deck << "# sjkr energy density (J/m3) matching EDEM's JKR pull-off 1.5 pi gamma R* at the zero-load contact radius\n";
  deck << "fix m6 all property/global cohesionEnergyDensity peratomtypepair 3" << matrix(ced) << "\n\n";
  deck << "pair_style gran model hertz tangential history cohesion sjkr rolling_friction cdt\n"
          "pair_coeff * *\n"
          "timestep " << fmt::format("{:.6e}", dt) << "\n\n"
          "# the pipe (horizontal, 90 deg bend of radius " << path.bend_radius_m << " m, vertical) and the piston\n"
          "fix pipe   all mesh/surface/stress file pipe.stl type 3\n"
          "fix piston all mesh/surface/stress file piston.stl type 3\n"
          "fix walls  all wall/gran model hertz tangential history cohesion sjkr rolling_friction cdt mesh n_meshes 2 meshes pipe piston\n"
          "fix gravi  all gravity 9.81 vector 0.0 0.0 -1.0\n"
          "fix integr all nve/sphere\n\n";
  const double piston_area = units::pi * 0.25 * path.diameter_m * path.diameter_m;
  deck << fmt::format(
      "# pumping pressure: the force of the particles on the piston over its area (pi D^2 / 4)\n"
      "variable piston_force_N equal sqrt(f_piston[1]^2+f_piston[2]^2+f_piston[3]^2)\n"
      "variable piston_pressure_Pa equal v_piston_force_N/{area:.9g}\n"
      "compute cn all contact/atom\n"
      "compute cnsum all reduce sum c_cn\n"
      "thermo_style custom step time atoms ke c_cnsum f_piston[1] f_piston[2] f_piston[3] v_piston_pressure_Pa f_pipe[1] f_pipe[2] f_pipe[3]\n"
      "thermo       {thermo}\n"
      "thermo_modify lost ignore norm no\n"
      "shell mkdir post\n"
      "dump d1 all custom {dump} post/dump*.txt id type x y z vx vy vz radius\n\n",
      fmt::arg("area", piston_area), fmt::arg("thermo", thermo), fmt::arg("dump", dump));
  const double period = 2 * units::pi * path.bend_radius_m / v;  // one turn at v along the bend
  if (n_h > 0)
    deck << fmt::format("# stage 1: piston along the horizontal pipe\n"
                        "fix mv1 all move/mesh mesh piston linear {v} 0. 0.\nrun {n}\nunfix mv1\n",
                        fmt::arg("v", v), fmt::arg("n", n_h));
  if (n_b > 0)
    deck << fmt::format(
        "# stage 2: piston turning about the bend centre ({x} 0 {z}), omega = v / R_b\n"
        "fix mv2 all move/mesh mesh piston rotate origin {x} 0. {z} axis 0. -1. 0. period {T:.9g}\nrun {n}\nunfix mv2\n",
        fmt::arg("x", path.bend_centre().x), fmt::arg("z", path.bend_centre().z), fmt::arg("T", period),
        fmt::arg("n", n_b));
  if (n_v > 0)
    deck << fmt::format("# stage 3: piston up the vertical pipe\n"
                        "fix mv3 all move/mesh mesh piston linear 0. 0. {v}\nrun {n}\nunfix mv3\n",
                        fmt::arg("v", v), fmt::arg("n", n_v));

  // plug.data: box around the whole pipe.
  const double r = 0.5 * path.diameter_m, margin = 0.01;
  std::string data = fmt::format(
      "LIGGGHTS data file: pumpsim plug, mix {}, seed {}\n\n{} atoms\n3 atom types\n\n"
      "{:.6g} {:.6g} xlo xhi\n{:.6g} {:.6g} ylo yhi\n{:.6g} {:.6g} zlo zhi\n\nAtoms\n\n",
      spec.setup.mix_id, spec.setup.reduction.seed, result.particles, -r - margin,
      path.horizontal_length_m + path.bend_radius_m + r + margin, -r - margin, r + margin, -r - margin,
      path.bend_radius_m + path.vertical_length_m + margin);
  long id = 1;
  for (const auto& p : setup.plug.particles) {
    const bool is_cap = p.kind == ParticleKind::CAP;
    data += fmt::format("{} {} {:.9g} {:.6g} {:.9g} {:.9g} {:.9g}\n", id++, is_cap ? 1 : 2, 2 * p.radius_m,
                        setup.classes[p.class_index].density_kg_m3, p.position.x, p.position.y, p.position.z);
  }

  const std::string readme = fmt::format(
      "pumpsim export liggghts: the DEM pumping case of Hao et al. (2021), section 3.4.2.\n\n"
      "Run (LIGGGHTS 3.8, e.g. Debian's liggghts package, or a cluster build):\n"
      "  mpirun -np 16 liggghts -in in.pump        (or: liggghts -in in.pump)\n\n"
      "Size: {n} particles, time step {dt:.3e} s, {steps} steps to {te:.3f} s of pumping.\n"
      "Cost: {ps:.3e} particle-steps. At about 1e6 particle-steps per second per core (a rough\n"
      "figure for LIGGGHTS with cohesion), that is {hours:.1f} core-hours.\n\n"
      "Output: thermo columns v_piston_pressure_Pa (the pumping pressure), f_piston[1..3] and\n"
      "f_pipe[1..3] (forces, N); post/dump*.txt (positions, velocities, radii).\n\n"
      "Assumptions (see pumpsim's docs/dem-pump.md): sjkr cohesion in place of JKR,\n"
      "its energy density matched to EDEM's JKR pull-off at the zero-load contact radius;\n"
      "contact coefficients of data/contact_parameters.csv (restitution assumed: Figure 12 is not\n"
      "in the paper's text); plug packed at solid fraction {sf:.2f} by pumpsim's generator.\n",
      fmt::arg("n", result.particles), fmt::arg("dt", dt), fmt::arg("steps", result.total_steps),
      fmt::arg("te", result.end_time_s),
      fmt::arg("ps", static_cast<double>(result.particles) * static_cast<double>(result.total_steps)),
      fmt::arg("hours", static_cast<double>(result.particles) * static_cast<double>(result.total_steps) / 1e6 / 3600),
      fmt::arg("sf", setup.plug.solid_fraction));

  ensure_directory(spec.out_dir);
  write_file_atomic(join_path(spec.out_dir, "plug.data"), data);
  write_file_atomic(join_path(spec.out_dir, "pipe.stl"), stl("pipe", pipe_mesh(path, 48)));
  write_file_atomic(join_path(spec.out_dir, "piston.stl"),
                    stl("piston", piston_mesh(spec.setup.piston_start_m, 0.999 * r, 48)));
  write_file_atomic(join_path(spec.out_dir, "README.txt"), readme);
  result.deck_path = join_path(spec.out_dir, "in.pump");
  write_file_atomic(result.deck_path, deck.str());
  return result;
}

}  // namespace pumpsim::dem
