#include "models/dem/export/liggghts.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/dem/contact/mixing.hpp"
#include "models/dem/export/deck_parts.hpp"
#include "models/dem/pump/pump_case.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

namespace {

// The full-scale deck's speed in Debian's LIGGGHTS 3.8, one rank (docs/liggghts.md gives the
// command and the machine): for README.txt's projection of the cost.
constexpr double kMeasuredPumpDeckParticleStepsPerCoreSecond = 9.4e4;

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
  s.setup.layer.enabled = default_pump_case().setup.layer.enabled;  // the pipe wall's law of `dem pump`
  s.piston_ramp_s = default_pump_case().piston_ramp_s;
  return s;
}

LiggghtsExportResult export_liggghts(const LiggghtsExportSpec& spec) {
  const PumpSetup setup = make_pump_setup(spec.setup);
  const PipePath& path = setup.path;
  const double g_scale = spec.setup.reduction.shear_modulus_scale;
  // Materials: the fine glass for MP, the coarse glass for CAP (section 2.1.2), the steel.
  const DeckMaterials materials = deck_materials(*spec.setup.tables, setup.ept, g_scale);
  const ElasticMaterial& cap = materials.cap;
  const ElasticMaterial& mp = materials.mp;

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
  result.end_time_s = spec.end_time_s > 0 ? spec.end_time_s
                                          : time_to_travel_s(full_travel, spec.setup.piston_speed_m_s,
                                                             std::max(0.0, spec.piston_ramp_s));
  result.total_steps = static_cast<std::int64_t>(std::ceil(result.end_time_s / dt));
  const std::int64_t thermo = spec.thermo_interval_steps > 0
                                  ? spec.thermo_interval_steps
                                  : std::max<std::int64_t>(1, static_cast<std::int64_t>(1e-3 / dt));
  const std::int64_t dump = spec.dump_interval_steps > 0
                                ? spec.dump_interval_steps
                                : std::max<std::int64_t>(1, static_cast<std::int64_t>(0.05 / dt));

  // Stages of the piston: horizontal (with the start-up ramp), bend, vertical, in steps (the last
  // may be cut by the end time).
  const double v = spec.setup.piston_speed_m_s;
  const double ramp = std::max(0.0, spec.piston_ramp_s);
  const double t_h = time_to_travel_s(path.horizontal_length_m - spec.setup.piston_start_m, v, ramp);
  const double t_b = path.bend_length_m() / v;
  std::int64_t remaining = result.total_steps;
  const auto take = [&](double seconds) {
    const std::int64_t n = std::min<std::int64_t>(remaining, static_cast<std::int64_t>(std::llround(seconds / dt)));
    remaining -= n;
    return n;
  };
  const std::int64_t n_h = take(t_h), n_b = take(t_b), n_v = remaining;

  // Pair coefficients: types 1 CAP, 2 MP, 3 the piston's steel, 4 the pipe's steel (its own type so
  // that the layer can take its sliding friction away; with Coulomb walls the same as 3).
  const bool layer = spec.setup.layer.enabled;
  const auto friction = [&](int i, int j, double mu) {
    const bool pipe_pair = (i == 4) != (j == 4);
    return layer && pipe_pair ? 0.0 : mu;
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
      "# ranks split the pipe's cross-section (y): the box spans the whole pipe, the plug a short part of\n"
      "# it, so a split along x would leave the plug on one rank (LIGGGHTS 3.8 has no load balancing)\n"
      "processors   1 * 1\n"
      "newton       off\n"
      "communicate  single vel yes\n"
      "units        si\n"
      "read_data    plug.data\n"
      "neighbor     {skin:.6g} bin\n"
      "neigh_modify delay 0\n\n"
      "# materials: 1 CAP (coarse glass + paste layer), 2 MP (fine glass), 3 the piston's steel, 4 the pipe's (section 2.1.2, 2.3)\n"
      "hard_particles yes\n",
      fmt::arg("mix", spec.setup.mix_id), fmt::arg("v", v), fmt::arg("mp", units::m_to_mm(2 * r_mp)),
      fmt::arg("gs", g_scale), fmt::arg("L", spec.setup.plug_length_m), fmt::arg("s0", spec.setup.piston_start_m),
      fmt::arg("seed", spec.setup.reduction.seed), fmt::arg("n", result.particles), fmt::arg("dt", dt),
      fmt::arg("rf", spec.rayleigh_fraction), fmt::arg("steps", result.total_steps), fmt::arg("te", result.end_time_s),
      fmt::arg("skin", 0.4 * r_mp));
  deck << pair_coefficient_fixes(
      4, setup.contacts, materials, r_cap_mean, r_mp,
      "# data/contact_parameters.csv, mix " + spec.setup.mix_id +
          " (1-1 CAP-CAP, 1-2 MP-CAP, 2-2 MP-MP, i-3 piston, i-4 pipe)\n" +
          (layer ? "# the pipe (type 4) has no sliding friction: the lubricating layer (below) replaces it\n" : ""),
      friction);
  const double piston_area = units::pi * 0.25 * path.diameter_m * path.diameter_m;
  const double R = 0.5 * path.diameter_m, Lh = path.horizontal_length_m, Rb = path.bend_radius_m;
  const double Lb = path.bend_length_m();
  const Vec3 bc = path.bend_centre();
  deck << "pair_style gran model hertz tangential history cohesion sjkr rolling_friction cdt\n"
          "pair_coeff * *\n"
          "timestep " << fmt::format("{:.6e}", dt) << "\n\n"
          "# the pipe (horizontal, 90 deg bend of radius " << path.bend_radius_m << " m, vertical) and the piston\n"
          "fix pipe   all mesh/surface/stress file pipe.stl type 4\n"
          "fix piston all mesh/surface/stress file piston.stl type 3\n"
          "fix walls  all wall/gran model hertz tangential history cohesion sjkr rolling_friction cdt mesh n_meshes 2 meshes pipe piston\n"
          "fix gravi  all gravity 9.81 vector 0.0 0.0 -1.0\n"
          "fix integr all nve/sphere\n\n";
  const std::string layer_cols = layer ? " c_band[1] v_wetted_m2 c_layer[1] c_layer[2] c_layer[3] c_layer[4] c_layer[5] c_layer[6]" : "";
  deck << fmt::format(
      "# pumping pressure: the force of the particles on the piston over its area (pi D^2 / 4)\n"
      "variable piston_force_N equal sqrt(f_piston[1]^2+f_piston[2]^2+f_piston[3]^2)\n"
      "variable piston_pressure_Pa equal v_piston_force_N/{area:.9g}\n"
      "variable progress_pct equal 100*step/{steps}\n"
      "variable t equal time\n"
      "compute cn all contact/atom\n"
      "compute cnsum all reduce sum c_cn\n"
      "thermo_style custom step time v_progress_pct atoms ke c_cnsum f_piston[1] f_piston[2] f_piston[3] v_piston_pressure_Pa f_pipe[1] f_pipe[2] f_pipe[3]\n"
      "thermo       {thermo}\n"
      "thermo_modify lost ignore norm no flush yes\n"
      "shell mkdir post\n"
      "# set up once (the contacts, the first thermo line): fix store/state below needs it\n"
      "run 0 post no\n\n",
      fmt::arg("area", piston_area), fmt::arg("thermo", thermo), fmt::arg("steps", result.total_steps));
  // (Defined after a `run 0`: LIGGGHTS 3.8's fix store/state crashes, in Modify::addstep_compute,
  // when it is created before the first run has initialised the computes' lists.)
  // Where each particle is along the pipe: its segment (h horizontal, b bend, v vertical), the
  // vector from the centreline's nearest point to its centre (pn*), its arc length s.
  deck << fmt::format(
      "# where each particle is: segment (h: x <= L_h, v: z >= z_bend_centre, b: the bend between), the vector\n"
      "# from the nearest centreline point to its centre (pnx pny pnz), its arc length s along the centreline\n"
      "compute prad all property/atom radius\n"
      "variable seg_h atom x<={Lh:.9g}\n"
      "variable seg_v atom z>={zc:.9g}\n"
      "variable seg_b atom (1-v_seg_h)*(1-v_seg_v)\n"
      "variable dxz atom sqrt((x-{xc:.9g})^2+(z-{zc:.9g})^2)+1e-12\n"
      "variable pnx atom v_seg_b*(x-{xc:.9g})*(1-{Rb:.9g}/v_dxz)+v_seg_v*(x-{xv:.9g})\n"
      "variable pnz atom v_seg_h*z+v_seg_b*(z-{zc:.9g})*(1-{Rb:.9g}/v_dxz)\n"
      "variable arc atom v_seg_h*x+v_seg_b*({Lh:.9g}+{Rb:.9g}*atan2(x-{xc:.9g},{zc:.9g}-z))+v_seg_v*({Lhb:.9g}+z-{zc:.9g})\n"
      "fix geo all store/state 1 v_pnx v_pnz v_arc\n"
      "variable rho atom sqrt(f_geo[1]^2+y^2+f_geo[2]^2)+1e-12\n"
      "variable arc_hi atom f_geo[3]\n"
      "variable arc_lo atom -f_geo[3]\n"
      "compute plug all reduce max v_arc_hi v_arc_lo\n\n",
      fmt::arg("Lh", Lh), fmt::arg("xc", bc.x), fmt::arg("zc", bc.z), fmt::arg("Rb", Rb), fmt::arg("xv", bc.x + Rb),
      fmt::arg("Lhb", Lh + Lb));
  if (layer) {
    const LubricatingLayerLaw cap_law = pipe_layer_law(spec.setup.layer, setup.rheology, true);
    const LubricatingLayerLaw mp_law = pipe_layer_law(spec.setup.layer, setup.rheology, false);
    if (cap_law.reach_through)
      throw UsageError("the LIGGGHTS export does not carry " + param("cap_reach_through") + " (the layer's band cannot tell a "
                       "contact from a gap there); export without it");
    const double e = mp_law.thickness_m, ue = mp_law.regularisation_speed_m_s;
    const double patch = spec.setup.layer.patch_m;
    deck << fmt::format(
        "# The pipe wall's law: the lubricating layer (Kaplan: tau_w = tau0_LL u / sqrt(u^2 + u_eps^2) + (mu_LL / e) u),\n"
        "# tau0_LL {t1:g} / {t2:g} Pa (CAP / MP), eta = mu_LL / e {eta1:.6g} / {eta2:.6g} Pa.s/m, e {e:g} m, u_eps {ue:g} m/s.\n"
        "# A particle is in the band when its gap to the pipe wall is at most e: R - rho - r <= e. Its share of\n"
        "# the wall is A_i = f pi r_i^2, f = 2 pi R (s_max - s_min + patch {patch:g} m) / sum_band pi r_j^2 (the wetted\n"
        "# area over the band's projected area); its force F_i = -A_i (tau0_LL / sqrt(|u|^2 + u_eps^2) + eta) u,\n"
        "# u its velocity in the wall's tangent plane, the drag coefficient capped at m / (2 dt) (explicit\n"
        "# stability, as pumpsim's). Values of the end of the previous step (fix store/state): one step's lag.\n"
        "variable band atom (v_rho>={R:.9g}-{e:.9g}-c_prad)\n"
        "variable band_area atom v_band*PI*c_prad^2\n"
        "variable band_hi atom v_band*f_geo[3]-(1-v_band)*1e9\n"
        "variable band_lo atom -v_band*f_geo[3]-(1-v_band)*1e9\n"
        "compute band all reduce sum v_band v_band_area\n"
        "compute bandx all reduce max v_band_hi v_band_lo\n"
        "variable wetted_m2 equal (c_band[1]>0)*2*PI*{R:.9g}*(c_bandx[1]+c_bandx[2]+{patch:.9g})\n"
        "variable share equal v_wetted_m2/(c_band[2]+1e-30)\n"
        "variable vn atom (vx*f_geo[1]+vy*y+vz*f_geo[2])/v_rho^2\n"
        "variable slx atom vx-v_vn*f_geo[1]\n"
        "variable sly atom vy-v_vn*y\n"
        "variable slz atom vz-v_vn*f_geo[2]\n"
        "fix slip all store/state 1 v_band v_slx v_sly v_slz\n"
        "variable u2 atom f_slip[2]^2+f_slip[3]^2+f_slip[4]^2\n"
        "variable tau0 atom (type==1)*{t1:.9g}+(type==2)*{t2:.9g}\n"
        "variable eta atom (type==1)*{eta1:.9g}+(type==2)*{eta2:.9g}\n"
        "variable drag0 atom f_slip[1]*v_share*PI*c_prad^2*(v_tau0/sqrt(v_u2+{ue2:.9g})+v_eta)\n"
        "variable dragcap atom mass/{two_dt:.9g}\n"
        "fix drag all store/state 1 v_drag0 v_dragcap\n"
        "variable capped atom f_drag[1]>f_drag[2]\n"
        "variable c atom f_drag[1]-v_capped*(f_drag[1]-f_drag[2])\n"
        "variable lfx atom -v_c*f_slip[2]\n"
        "variable lfy atom -v_c*f_slip[3]\n"
        "variable lfz atom -v_c*f_slip[4]\n"
        "variable lyield atom f_slip[1]*v_share*PI*c_prad^2*v_tau0*sqrt(v_u2)/sqrt(v_u2+{ue2:.9g})\n"
        "variable lvisc atom f_slip[1]*v_share*PI*c_prad^2*v_eta*sqrt(v_u2)\n"
        "fix layer all addforce v_lfx v_lfy v_lfz\n"
        "compute layer all reduce sum v_lfx v_lfy v_lfz v_lyield v_lvisc v_capped\n\n",
        fmt::arg("t1", cap_law.yield_stress_Pa), fmt::arg("t2", mp_law.yield_stress_Pa),
        fmt::arg("eta1", cap_law.viscous_constant_Pa_s_m), fmt::arg("eta2", mp_law.viscous_constant_Pa_s_m),
        fmt::arg("e", e), fmt::arg("ue", ue), fmt::arg("ue2", ue * ue), fmt::arg("patch", patch), fmt::arg("R", R),
        fmt::arg("two_dt", 2 * dt));
  }
  deck << fmt::format(
      "# the run's record for `pumpsim import liggghts` (columns: pumpsim_case.json), written as it goes\n"
      "fix record all ave/time {thermo} 1 {thermo} v_t f_piston[1] f_piston[2] f_piston[3] c_plug[1] c_plug[2] c_cnsum f_pipe[1] f_pipe[2] f_pipe[3]{lc} file post/pump.txt\n"
      "dump d1 all custom {dump} post/dump*.txt id type x y z vx vy vz radius\n\n",
      fmt::arg("thermo", thermo), fmt::arg("dump", dump), fmt::arg("lc", layer_cols));
  const double period = 2 * units::pi * path.bend_radius_m / v;  // one turn at v along the bend
  if (n_h > 0)
    deck << fmt::format("# stage 1: piston along the horizontal pipe, its speed ramped from 0 over {ramp:g} s\n"
                        "print \"pumpsim: stage 1 (horizontal), {n} steps\"\n"
                        "variable vpx equal {v}*((time<{ramp})*time/{ramp_d}+(time>={ramp}))\n"
                        "variable vp0 equal 0\n"
                        "fix mv1 all move/mesh mesh piston linear/variable v_vpx v_vp0 v_vp0\nrun {n}\nunfix mv1\n",
                        fmt::arg("v", v), fmt::arg("n", n_h), fmt::arg("ramp", ramp),
                        fmt::arg("ramp_d", std::max(ramp, 1e-30)));
  if (n_b > 0)
    deck << fmt::format(
        "# stage 2: piston turning about the bend centre ({x} 0 {z}), omega = v / R_b\n"
        "print \"pumpsim: stage 2 (bend), {n} steps\"\n"
        "fix mv2 all move/mesh mesh piston rotate origin {x} 0. {z} axis 0. -1. 0. period {T:.9g}\nrun {n}\nunfix mv2\n",
        fmt::arg("x", path.bend_centre().x), fmt::arg("z", path.bend_centre().z), fmt::arg("T", period),
        fmt::arg("n", n_b));
  if (n_v > 0)
    deck << fmt::format("# stage 3: piston up the vertical pipe\n"
                        "print \"pumpsim: stage 3 (vertical), {n} steps\"\n"
                        "fix mv3 all move/mesh mesh piston linear 0. 0. {v}\nrun {n}\nunfix mv3\n",
                        fmt::arg("v", v), fmt::arg("n", n_v));
  deck << "print \"pumpsim: done\"\n";

  // plug.data: box around the whole pipe.
  const double r = 0.5 * path.diameter_m, margin = 0.01;
  std::string data = fmt::format(
      "LIGGGHTS data file: pumpsim plug, mix {}, seed {}\n\n{} atoms\n4 atom types\n\n"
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
      "Cost: {ps:.3e} particle-steps; at the rate measured for the full-scale deck (docs/liggghts.md:\n"
      "{rate:.2g} particle-steps per second on one core of a 2-core machine), {hours:.0f} core-hours.\n\n"
      "Output, flushed as it runs: the log's thermo table (with a progress column, per cent of the\n"
      "steps; v_piston_pressure_Pa the pumping pressure), a line at each stage, post/pump.txt (the\n"
      "record: columns in pumpsim_case.json), post/dump*.txt (positions, velocities, radii).\n"
      "Back into pumpsim's report: pumpsim import liggghts THIS_FOLDER\n\n"
      "Wall law: {law}.\n\n"
      "Assumptions (see pumpsim's docs/dem-pump.md): sjkr cohesion in place of JKR,\n"
      "its energy density matched to EDEM's JKR pull-off at the zero-load contact radius;\n"
      "contact coefficients of data/contact_parameters.csv (restitution assumed: Figure 12 is not\n"
      "in the paper's text); plug packed at solid fraction {sf:.2f} by pumpsim's generator.\n",
      fmt::arg("n", result.particles), fmt::arg("dt", dt), fmt::arg("steps", result.total_steps),
      fmt::arg("te", result.end_time_s),
      fmt::arg("ps", static_cast<double>(result.particles) * static_cast<double>(result.total_steps)),
      fmt::arg("rate", kMeasuredPumpDeckParticleStepsPerCoreSecond),
      fmt::arg("hours", static_cast<double>(result.particles) * static_cast<double>(result.total_steps) /
                            kMeasuredPumpDeckParticleStepsPerCoreSecond / 3600),
      fmt::arg("law", layer ? "the lubricating layer by fix addforce on the band at the pipe wall (a stated "
                              "approximation of pumpsim's; docs/liggghts.md), the pipe without sliding friction"
                            : "Coulomb friction (the paper's)"),
      fmt::arg("sf", setup.plug.solid_fraction));

  ensure_directory(spec.out_dir);
  write_file_atomic(join_path(spec.out_dir, "plug.data"), data);
  write_file_atomic(join_path(spec.out_dir, "pipe.stl"), stl("pipe", pipe_mesh(path, 48)));
  write_file_atomic(join_path(spec.out_dir, "piston.stl"),
                    stl("piston", piston_mesh(spec.setup.piston_start_m, 0.999 * r, 48)));
  write_file_atomic(join_path(spec.out_dir, "README.txt"), readme);
  {
    nlohmann::json cols = {"time_s", "piston_fx_N", "piston_fy_N", "piston_fz_N", "front_arc_m", "minus_tail_arc_m",
                           "contacts_per_atom_sum", "pipe_fx_N", "pipe_fy_N", "pipe_fz_N"};
    if (layer)
      for (const char* cn : {"band_particles", "wetted_area_m2", "layer_fx_N", "layer_fy_N", "layer_fz_N",
                             "layer_yield_force_N", "layer_viscous_force_N", "capped_particles"})
        cols.push_back(cn);
    const PipeLayerSpec& ls = spec.setup.layer;
    const nlohmann::json j = {
        {"format", "pumpsim liggghts export 1"},
        {"mix", spec.setup.mix_id},
        {"piston_speed_m_s", v},
        {"piston_ramp_s", ramp},
        {"piston_start_m", spec.setup.piston_start_m},
        {"plug_length_m", spec.setup.plug_length_m},
        {"reduction", spec.setup.reduction.describe()},
        {"wall_surface_energy_scale", spec.setup.wall_surface_energy_scale},
        {"rayleigh_fraction", spec.rayleigh_fraction},
        {"particles", result.particles},
        {"time_step_s", dt},
        {"total_steps", result.total_steps},
        {"end_time_s", result.end_time_s},
        {"pipe", {{"diameter_m", path.diameter_m}, {"horizontal_length_m", Lh}, {"bend_radius_m", Rb},
                  {"vertical_length_m", path.vertical_length_m}}},
        {"wall_law", {{"enabled", layer}, {"thickness_m", ls.thickness_m}, {"patch_m", ls.patch_m},
                      {"regularisation_speed_m_s", ls.regularisation_speed_m_s},
                      {"bulk_yield_factor", ls.bulk_yield_factor}}},
        {"record", "post/pump.txt"},
        {"record_columns", cols}};
    write_file_atomic(join_path(spec.out_dir, "pumpsim_case.json"), j.dump(2) + "\n");
  }
  result.deck_path = join_path(spec.out_dir, "in.pump");
  write_file_atomic(result.deck_path, deck.str());
  return result;
}

}  // namespace pumpsim::dem
