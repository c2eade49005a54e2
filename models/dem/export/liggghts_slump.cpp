#include "models/dem/export/liggghts_slump.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/dem/contact/mixing.hpp"
#include "models/dem/export/deck_parts.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

namespace {

// The inner surface of the frustum from z = 0 (radius r0) to z = top (radius r1), open at both
// ends, with a ring of vertices at the rim's height `rim` too (the collar starts there). The
// vertices lie on the cone; the normals point inwards (to the axis), where the concrete is.
std::vector<Triangle> cone_mesh(double r0, double r1, double top, double rim, int around) {
  std::vector<double> z = {0.0};
  const int n_low = std::max(1, static_cast<int>(std::ceil(rim / 0.05)));
  for (int i = 1; i <= n_low; ++i) z.push_back(rim * i / n_low);
  if (top > rim) z.push_back(top);
  const auto ring = [&](double h, int k) {
    const double r = r0 + (r1 - r0) * h / top;
    const double phi = 2 * units::pi * k / around;
    return Vec3{r * std::cos(phi), r * std::sin(phi), h};
  };
  std::vector<Triangle> tris;
  for (std::size_t i = 0; i + 1 < z.size(); ++i)
    for (int k = 0; k < around; ++k)  // up, then around: (e_z x e_phi) = -e_r, the normal to the axis
      add_quad(tris, ring(z[i], k), ring(z[i + 1], k), ring(z[i + 1], k + 1), ring(z[i], k + 1));
  return tris;
}

// The plate: the square |x|, |y| <= half at z = 0, normal +z.
std::vector<Triangle> plate_mesh(double half) {
  std::vector<Triangle> tris;
  add_quad(tris, {-half, -half, 0}, {half, -half, 0}, {half, half, 0}, {-half, half, 0});
  return tris;
}

// A loop of short runs of `sample_steps` that ends by FlowStopMonitor's rule (flow_stop.hpp): the
// rms speed v_vrms, read after each run, stayed below `speed` for `hold_samples` sampling
// intervals (hold_samples + 1 consecutive samples), counting only samples at time >= armed_from_s;
// at most `max_samples` runs.
std::string stop_rule_loop(const std::string& name, std::int64_t sample_steps, std::int64_t max_samples,
                           double speed, std::int64_t hold_samples, double armed_from_s) {
  return fmt::format(
      "variable {n}_below equal 0\n"
      "variable {n}_slow equal (v_vrms<{v:.9g})*(time>={t0:.9g})\n"
      "label {n}_loop\n"
      "variable {n}_k loop {max}\n"
      "run {steps} pre no post no\n"
      "variable {n}_below equal (${{{n}_below}}+1)*${{{n}_slow}}\n"
      "if \"${{{n}_below}} > {hold}\" then \"jump SELF {n}_done\"\n"
      "next {n}_k\n"
      "jump SELF {n}_loop\n"
      "label {n}_done\n"
      "variable {n}_k delete\n",
      fmt::arg("n", name), fmt::arg("v", speed), fmt::arg("t0", armed_from_s), fmt::arg("max", max_samples),
      fmt::arg("steps", sample_steps), fmt::arg("hold", hold_samples));
}

constexpr const char* kDumpColumns = "id type radius x y z";

// The full-scale slump deck's speed in Debian's LIGGGHTS 3.8, one rank (docs/liggghts.md): B1's
// 49,275 particles, 200 steps from the generated filling, 3.50 s of loop time on a shared 2-core
// machine: 2.8e6 particle-steps per second. Measured at the start of the settling (3.4 neighbours
// per particle); the settled heap has more contacts: for README.txt's projection of the cost.
constexpr double kMeasuredSlumpDeckParticleStepsPerCoreSecond = 2.8e6;

}  // namespace

LiggghtsSlumpExportSpec default_liggghts_slump_export() {
  LiggghtsSlumpExportSpec s;
  s.slump.reduction.mp_diameter_m = 0.004;      // the paper's MP (section 2.3)
  s.slump.reduction.shear_modulus_scale = 1.0;  // the glass's real modulus
  s.slump.progress = false;
  return s;
}

LiggghtsSlumpExportResult export_liggghts_slump(const LiggghtsSlumpExportSpec& spec) {
  const SlumpSpec& ss = spec.slump;
  if (!(ss.lift_speed_m_s > 0)) throw UsageError("the cone's lift speed must be > 0 m/s");
  if (!(spec.dump_interval_s > 0)) throw UsageError("the dump interval must be > 0 s");
  const SlumpFilling filling = make_slump_filling(ss);
  const SlumpCone& cone = ss.cone;
  const auto& spheres = filling.packing.spheres;
  const double g_scale = ss.reduction.shear_modulus_scale;
  const DeckMaterials materials = deck_materials(*ss.tables, filling.ept, g_scale);

  std::vector<double> radii;
  double r_cap_mean = 0, r_min = 1e300;
  std::size_t n_cap = 0;
  for (const auto& s : spheres) {
    radii.push_back(s.radius_m);
    r_min = std::min(r_min, s.radius_m);
    if (s.kind == ParticleKind::CAP) {
      r_cap_mean += s.radius_m;
      ++n_cap;
    }
  }
  if (spheres.empty()) throw InfeasibleError("the cone's filling holds no particle");
  r_cap_mean = n_cap ? r_cap_mean / static_cast<double>(n_cap) : 0.5 * filling.classes.front().diameter_m;
  const double r_mp = 0.5 * ss.reduction.mp_diameter_m;
  // run_slump's gauge: widths from the generated particles' largest diameter, the top read within
  // the top opening's radius of the axis.
  const SlumpGauge gauge = gauge_for(radii, cone.top_radius_m);
  const double d_max = gauge.column_m;
  const double dt = ss.reduction.time_step_s > 0
                        ? ss.reduction.time_step_s
                        : ss.rayleigh_safety * std::min(rayleigh_time_step(r_min, materials.cap),
                                                        rayleigh_time_step(r_min, materials.mp));

  LiggghtsSlumpExportResult result;
  result.particles = spheres.size();
  result.time_step_s = dt;
  result.sample_steps = std::max<std::int64_t>(1, std::llround(ss.sample_interval_s / dt));
  const double sample_s = static_cast<double>(result.sample_steps) * dt;
  const auto samples = [&](double seconds) {
    return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(seconds / sample_s - 1e-9)));
  };
  // The lift: until the cone's bottom is one largest diameter above the rim (assumed upper bound of
  // run_slump's clearance: the struck-off concrete's top is at most the rim plus a radius).
  const double lift_distance = cone.height_m + d_max;
  result.lift_time_s = lift_distance / ss.lift_speed_m_s;
  const std::int64_t lift_steps = std::llround(result.lift_time_s / dt);
  const std::int64_t settle_samples = samples(ss.settle_max_s);
  const std::int64_t flow_samples = std::max<std::int64_t>(
      1, samples(ss.max_flow_time_s) - static_cast<std::int64_t>(std::ceil(static_cast<double>(lift_steps) /
                                                                            static_cast<double>(result.sample_steps))));
  result.max_steps = (settle_samples + flow_samples) * result.sample_steps + lift_steps;
  const double t_max = static_cast<double>(result.max_steps) * dt;
  const std::int64_t dump_steps = std::max<std::int64_t>(1, std::llround(spec.dump_interval_s / dt));
  // FlowStopMonitor stops at the sample whose time is hold_s after the first sample below:
  // hold_samples intervals later.
  const auto hold = [&](double hold_s) {
    return static_cast<std::int64_t>(std::ceil(hold_s / sample_s - 1e-9));
  };

  // The box: the plate (GB/T 50080's 1500 mm) and the cone at its highest, with a margin (assumed,
  // no physics: room for the meshes' facets and a particle's size).
  const double half = ss.plate_half_width_m, margin = 0.02;
  const double fill_top = filling.fill_height_m;
  const double zhi = fill_top + lift_distance + margin;

  std::ostringstream deck;
  deck << fmt::format(
      "# pumpsim export liggghts-slump: Hao et al. (2021) DEM slump test, sections 3.4.1 and 4.1, for LIGGGHTS 3.8\n"
      "# mix {mix}, cone {dt_mm:.0f}/{db_mm:.0f}/{h_mm:.0f} mm (top/bottom diameter, height), lift {v} m/s, MP {mp:.1f} mm, "
      "modulus x {gs:g}, seed {seed}\n"
      "# {n} particles generated; dt {dt:.3e} s (= {rf} x Rayleigh); at most {steps} steps ({tmax:.3f} s)\n"
      "# run: mpirun -np 16 liggghts -in in.slump   (see README.txt)\n"
      "# not carried (LIGGGHTS 3.8 has no such law; docs/dem-slump.md): pumpsim's rest bonds (the contacts touching\n"
      "# when the cone rises keep {bond:g} x the surface energy) and the wetted plate (its friction x {pf:g}; here the plate is the cone's steel)\n"
      "atom_style   granular\n"
      "atom_modify  map array\n"
      "boundary     f f f\n"
      "newton       off\n"
      "communicate  single vel yes\n"
      "units        si\n"
      "read_data    fill.data\n"
      "neighbor     {skin:.6g} bin\n"
      "neigh_modify delay 0\n\n"
      "# materials: 1 CAP (coarse glass + paste layer), 2 MP (fine glass), 3 the steel of the cone and the plate (section 2.1.2, 2.3)\n"
      "hard_particles yes\n{soft}",
      fmt::arg("mix", ss.mix_id), fmt::arg("dt_mm", units::m_to_mm(2 * cone.top_radius_m)),
      fmt::arg("db_mm", units::m_to_mm(2 * cone.bottom_radius_m)), fmt::arg("h_mm", units::m_to_mm(cone.height_m)),
      fmt::arg("v", ss.lift_speed_m_s), fmt::arg("mp", units::m_to_mm(2 * r_mp)), fmt::arg("gs", g_scale),
      fmt::arg("seed", ss.reduction.seed), fmt::arg("n", result.particles), fmt::arg("dt", dt),
      fmt::arg("rf", ss.rayleigh_safety), fmt::arg("steps", result.max_steps), fmt::arg("tmax", t_max),
      fmt::arg("skin", 0.4 * r_mp), fmt::arg("bond", ss.rest_bond_scale), fmt::arg("pf", ss.plate.friction_scale),
      fmt::arg("soft", std::min(materials.cap.youngs_modulus_Pa, materials.mp.youngs_modulus_Pa) < 5e6
                           ? "# (a heavily reduced modulus: LIGGGHTS refuses E < 5 MPa in SI units without this)\n"
                             "soft_particles yes\n"
                           : ""));
  deck << pair_coefficient_fixes(3, filling.contact, materials, r_cap_mean, r_mp,
                                 "# data/contact_parameters.csv, mix " + ss.mix_id +
                                     " (1-1 CAP-CAP, 1-2 MP-CAP, 2-2 MP-MP, i-3 the steel)\n");
  deck << fmt::format(
      "pair_style gran model hertz tangential history cohesion sjkr rolling_friction cdt\n"
      "pair_coeff * *\n"
      "timestep {dt:.6e}\n\n"
      "# the plate (1500 mm square, GB/T 50080) and the cone's inner surface up to the collar's top ({top:.6g} m)\n"
      "fix plate all mesh/surface/stress file plate.stl type 3\n"
      "fix cone  all mesh/surface/stress file cone.stl type 3\n"
      "fix walls all wall/gran model hertz tangential history cohesion sjkr rolling_friction cdt mesh n_meshes 2 meshes plate cone\n"
      "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n"
      "fix integr all nve/sphere\n\n"
      "# the stop rules' rms speed sqrt(2 (E_translational + E_rotational) / M), as pumpsim's (flow_stop.hpp)\n"
      "compute erot all erotate/sphere\n"
      "variable vrms equal sqrt(2*(ke(all)+c_erot)/mass(all))\n"
      "variable progress_pct equal 100*time/{tmax:.9g}\n"
      "variable lift0 equal 1e30\n"
      "variable dlift equal time-v_lift0\n"
      "variable cone_lift_m equal {v:.9g}*(v_dlift*(v_dlift>0)*(v_dlift<{tl:.9g})+{tl:.9g}*(v_dlift>={tl:.9g}))\n"
      "variable now equal time\n"
      "# the cone's lift: one move/mesh for the whole run, its speed {v:g} m/s from the lift's start (lift0, set after\n"
      "# the strike-off) for {tl:.6g} s, 0 before and after (a move/mesh created between runs crashes LIGGGHTS 3.8)\n"
      "variable vcone equal {v:.9g}*(v_dlift>=0)*(v_dlift<{tl:.9g})\n"
      "variable vzero equal 0\n"
      "fix lift all move/mesh mesh cone linear/variable v_vzero v_vzero v_vcone\n"
      "# columns: step, time, per cent of the longest run (the stop rules end it earlier), atoms, kinetic energy\n"
      "# (translational, J), rotational (J), rms speed (m/s), the cone's lift (m), the particles' force on the cone (N)\n"
      "thermo_style custom step time v_progress_pct atoms ke c_erot v_vrms v_cone_lift_m f_cone[1] f_cone[2] f_cone[3]\n"
      "thermo       {thermo}\n"
      "thermo_modify lost ignore norm no flush yes\n"
      "shell mkdir post\n"
      "dump d1 all custom {dump} post/dump*.txt {cols}\n"
      "dump d2 all mesh/stl {dump} post/cone*.stl cone\n\n",
      fmt::arg("dt", dt), fmt::arg("top", fill_top), fmt::arg("tmax", t_max), fmt::arg("v", ss.lift_speed_m_s),
      fmt::arg("tl", result.lift_time_s), fmt::arg("thermo", result.sample_steps), fmt::arg("dump", dump_steps),
      fmt::arg("cols", kDumpColumns));
  deck << fmt::format(
      "# stage 1: settle with the cone fixed; pumpsim's rule: stop once the rms speed stayed below {v:g} m/s for\n"
      "# {hold:g} s (sampled every {dts:.4g} s), not before {tmin:g} s, at the latest at {tmax:g} s\n"
      "print \"pumpsim: stage 1 (settle), at most {n} steps\"\n",
      fmt::arg("v", ss.settle_stop.speed_m_s), fmt::arg("hold", ss.settle_stop.hold_s), fmt::arg("dts", sample_s),
      fmt::arg("tmin", ss.settle_min_s), fmt::arg("tmax", ss.settle_max_s),
      fmt::arg("n", settle_samples * result.sample_steps));
  deck << stop_rule_loop("settle", result.sample_steps, settle_samples, ss.settle_stop.speed_m_s,
                         hold(ss.settle_stop.hold_s), ss.settle_min_s - 0.5 * dt);
  deck << fmt::format(
      "write_dump all custom post/settled.txt {cols}\n\n"
      "# stage 2: strike-off: the particles whose centre is above the rim ({h:.9g} m) deleted\n"
      "print \"pumpsim: stage 2 (strike-off at z = {h:.9g} m)\"\n"
      "region above block INF INF INF INF {h:.9g} INF units box\n"
      "delete_atoms region above\n"
      "write_dump all custom post/lift_start.txt {cols}\n\n"
      "# stage 3: the cone lifted at {v:g} m/s for {tl:.6g} s (to {ld:.6g} m: the cone's height plus the largest\n"
      "# diameter, the concrete's top at most the rim plus a radius), then it stops\n"
      "print \"pumpsim: stage 3 (lift), {nl} steps\"\n"
      "variable lift0 equal ${{now}}\n"
      "run {nl}\n\n"
      "# stage 4: the flow until pumpsim's stop rule: the rms speed below {vs:g} m/s for {hs:g} s, at the latest\n"
      "# {tf:g} s after the lift started\n"
      "print \"pumpsim: stage 4 (flow), at most {nf} steps\"\n",
      fmt::arg("cols", kDumpColumns), fmt::arg("h", cone.height_m), fmt::arg("v", ss.lift_speed_m_s),
      fmt::arg("tl", result.lift_time_s), fmt::arg("ld", lift_distance), fmt::arg("nl", lift_steps),
      fmt::arg("vs", ss.flow_stop.speed_m_s), fmt::arg("hs", ss.flow_stop.hold_s), fmt::arg("tf", ss.max_flow_time_s),
      fmt::arg("nf", flow_samples * result.sample_steps));
  deck << stop_rule_loop("flow", result.sample_steps, flow_samples, ss.flow_stop.speed_m_s, hold(ss.flow_stop.hold_s),
                         0.0);
  deck << fmt::format("write_dump all custom post/final.txt {cols}\n"
                      "print \"pumpsim: done\"\n",
                      fmt::arg("cols", kDumpColumns));

  // fill.data: the box holds the plate and the cone at its highest.
  std::string data = fmt::format(
      "LIGGGHTS data file: pumpsim slump cone filling, mix {}, seed {}\n\n{} atoms\n3 atom types\n\n"
      "{:.6g} {:.6g} xlo xhi\n{:.6g} {:.6g} ylo yhi\n{:.6g} {:.6g} zlo zhi\n\nAtoms\n\n",
      ss.mix_id, ss.reduction.seed, result.particles, -half - margin, half + margin, -half - margin, half + margin,
      -margin, zhi);
  long id = 1;
  for (const auto& s : spheres) {
    const bool is_cap = s.kind == ParticleKind::CAP;
    data += fmt::format("{} {} {:.9g} {:.6g} {:.9g} {:.9g} {:.9g}\n", id++, is_cap ? 1 : 2, 2 * s.radius_m,
                        is_cap ? materials.cap.density_kg_m3 : materials.mp.density_kg_m3, s.position.x, s.position.y,
                        s.position.z);
  }

  const double particle_steps = static_cast<double>(result.particles) * static_cast<double>(result.max_steps);
  const std::string readme = fmt::format(
      "pumpsim export liggghts-slump: the DEM slump test of Hao et al. (2021), sections 3.4.1 and 4.1.\n\n"
      "Run (LIGGGHTS 3.8, e.g. Debian's liggghts package, or a cluster build):\n"
      "  mpirun -np 16 liggghts -in in.slump        (or: liggghts -in in.slump)\n"
      "Then: pumpsim import liggghts-slump THIS_FOLDER   (slump and slump-flow by pumpsim's gauge)\n\n"
      "Size: {n} particles generated (mix {mix}, MP {mp:.1f} mm, modulus x {gs:g}, seed {seed}: the\n"
      "filling of `pumpsim dem slump` with the same options), time step {dt:.3e} s, at most {steps}\n"
      "steps ({tmax:.3f} s: settling up to {smax:g} s, then up to {fmax:g} s after the lift starts).\n"
      "Cost: at most {ps:.3e} particle-steps (fewer after the strike-off and when the stop rules end\n"
      "the stages earlier); at the rate measured for this deck at full scale (docs/liggghts.md: {rate:.2g}\n"
      "particle-steps per second on one core, at the start of the settling; the settled heap has more\n"
      "contacts and may run up to about half as fast), at most {hours:.0f} core-hours.\n\n"
      "Stages (print lines 'pumpsim: stage N' in the log): 1 settle with the cone fixed until the rms\n"
      "speed stayed below {sv:g} m/s for {sh:g} s (not before {smin:g} s); 2 strike-off of the particles\n"
      "whose centre is above the {h:.0f} mm rim; 3 the cone lifted at {v:g} m/s for {tl:.3f} s (its height\n"
      "plus the largest diameter: assumed, the upper bound of pumpsim's clearance), then stopped;\n"
      "4 the flow until the rms speed stayed below {fv:g} m/s for {fh:g} s. The rules are sampled\n"
      "every {dts:.4g} s as in pumpsim, from the end of short runs.\n\n"
      "Output, flushed as it runs: the log's thermo table (progress column: per cent of the longest\n"
      "run), post/settled.txt, post/lift_start.txt, post/dump*.txt every {di:g} s, post/cone*.stl (the\n"
      "cone's mesh), post/final.txt (dump custom: {cols}).\n\n"
      "Assumptions (see pumpsim's docs/dem-slump.md and docs/liggghts.md): sjkr cohesion in place of\n"
      "JKR, its energy density matched to EDEM's JKR pull-off at the zero-load contact radius; the\n"
      "contact coefficients of data/contact_parameters.csv (restitution assumed: Figure 12 is not in\n"
      "the paper's text); the cone filled at solid fraction {sf:.3f} to {fh_factor:g} x its height by\n"
      "pumpsim's generator; the plate a {pw:.0f} mm square mesh (particles beyond it fall and leave the box).\n",
      fmt::arg("n", result.particles), fmt::arg("mix", ss.mix_id), fmt::arg("mp", units::m_to_mm(2 * r_mp)),
      fmt::arg("gs", g_scale), fmt::arg("seed", ss.reduction.seed), fmt::arg("dt", dt),
      fmt::arg("steps", result.max_steps), fmt::arg("tmax", t_max), fmt::arg("smax", ss.settle_max_s),
      fmt::arg("fmax", ss.max_flow_time_s), fmt::arg("ps", particle_steps),
      fmt::arg("rate", kMeasuredSlumpDeckParticleStepsPerCoreSecond),
      fmt::arg("hours", particle_steps / kMeasuredSlumpDeckParticleStepsPerCoreSecond / 3600),
      fmt::arg("sv", ss.settle_stop.speed_m_s), fmt::arg("sh", ss.settle_stop.hold_s),
      fmt::arg("smin", ss.settle_min_s), fmt::arg("h", units::m_to_mm(cone.height_m)), fmt::arg("v", ss.lift_speed_m_s),
      fmt::arg("tl", result.lift_time_s), fmt::arg("fv", ss.flow_stop.speed_m_s), fmt::arg("fh", ss.flow_stop.hold_s),
      fmt::arg("dts", sample_s), fmt::arg("di", spec.dump_interval_s), fmt::arg("cols", kDumpColumns),
      fmt::arg("sf", filling.solid_fraction), fmt::arg("fh_factor", ss.fill_height_factor),
      fmt::arg("pw", units::m_to_mm(2 * half)));

  const nlohmann::json j = {
      {"format", "pumpsim liggghts slump export 1"},
      {"mix", ss.mix_id},
      {"reduction", ss.reduction.describe()},
      {"cone", {{"bottom_radius_m", cone.bottom_radius_m}, {"top_radius_m", cone.top_radius_m},
                {"height_m", cone.height_m}}},
      {"fill_height_m", fill_top},
      {"fill_solid_fraction", filling.solid_fraction},
      {"lift_speed_m_s", ss.lift_speed_m_s},
      {"lift_time_s", result.lift_time_s},
      {"particles", result.particles},
      {"time_step_s", dt},
      {"max_steps", result.max_steps},
      {"gauge", {{"axis_radius_m", gauge.axis_radius_m}, {"column_m", gauge.column_m},
                 {"strip_half_width_m", gauge.strip_half_width_m}, {"gap_m", gauge.gap_m},
                 {"angle_step_deg", gauge.angle_step_deg}}},
      {"dump_columns", kDumpColumns},
      {"lift_start_dump", "post/lift_start.txt"},
      {"final_dump", "post/final.txt"},
      {"interval_dumps", "post/dump*.txt"}};

  ensure_directory(spec.out_dir);
  write_file_atomic(join_path(spec.out_dir, "fill.data"), data);
  write_file_atomic(join_path(spec.out_dir, "cone.stl"),
                    stl("cone", cone_mesh(cone.bottom_radius_m, filling.fill_top_radius_m, fill_top, cone.height_m,
                                          std::max(8, spec.cone_facets_around))));
  write_file_atomic(join_path(spec.out_dir, "plate.stl"), stl("plate", plate_mesh(half)));
  write_file_atomic(join_path(spec.out_dir, "README.txt"), readme);
  write_file_atomic(join_path(spec.out_dir, "pumpsim_case.json"), j.dump(2) + "\n");
  result.deck_path = join_path(spec.out_dir, "in.slump");
  write_file_atomic(result.deck_path, deck.str());
  return result;
}

}  // namespace pumpsim::dem
