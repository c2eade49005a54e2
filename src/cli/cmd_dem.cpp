// `pumpsim dem <subcommand>`: the DEM engine's own commands. A small table of sub-subcommands;
// a new one is one declaration and one row in dem_subcommands() (pump, slump, resume...).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "models/dem/cases/bench.hpp"
#include "models/dem/cases/calibration.hpp"
#include "models/dem/cases/impact.hpp"
#include "models/dem/engine/simulation.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"

namespace pumpsim::cli {

int cmd_dem_impact(const Args& args);
int cmd_dem_oblique(const Args& args);
int cmd_dem_calibrate(const Args& args);
int cmd_dem_bench(const Args& args);
int cmd_dem_slump(const Args& args);
int cmd_dem_pump(const Args& args);
int cmd_dem_resume(const Args& args);
int cmd_dem_cache(const Args& args);

const std::vector<Command>& dem_subcommands() {
  static const std::vector<Command> table = {
      {"impact", "binary impact against Hertz theory (duration, overlap, force, rebound)", cmd_dem_impact},
      {"oblique", "oblique sphere-on-wall impacts swept over the incidence angle (Maw et al. 1976)", cmd_dem_oblique},
      {"calibrate", "the paper's calibration tests in the DEM: drop, roll, slide, cohesion", cmd_dem_calibrate},
      {"bench", "the speed benchmark shared with LIGGGHTS (settled bed of 8 mm spheres)", cmd_dem_bench},
      {"slump", "the slump test (GB/T 50080 cone, lifted at 0.06 m/s) for a mix or all nine", cmd_dem_slump},
      {"pump", "the reduced pumping case: plug through horizontal pipe, bend, vertical pipe", cmd_dem_pump},
      {"resume", "continue a stopped dem pump / dem slump run from DIR/checkpoint", cmd_dem_resume},
      {"cache", "the cache of DEM results of the `dem` model: --list, --clear", cmd_dem_cache},
  };
  return table;
}

int cmd_dem(const Args& args) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    std::string text = "usage: pumpsim dem <subcommand> [options]     pumpsim dem <subcommand> --help\n\nsubcommands:\n";
    for (const auto& c : dem_subcommands()) text += fmt::format("  {:<10} {}\n", c.name, c.summary);
    text += "\nexamples:\n  pumpsim dem impact --radius-m 0.005 --velocity-m-s 1 --restitution 0.5 --json\n"
            "  pumpsim dem calibrate --test roll --rolling-friction 0.083 --json\n"
            "  pumpsim dem bench --particles 10088 --steps 20000 --threads 1 --json\n";
    std::fputs(text.c_str(), stdout);
    return args.empty() ? kExitUsage : kExitOk;
  }
  for (const auto& c : dem_subcommands())
    if (c.name == args[0]) return c.run(Args(args.begin() + 1, args.end()));
  throw UsageError(fmt::format("unknown dem subcommand '{}' (see `pumpsim dem --help`)", args[0]));
}

int cmd_dem_impact(const Args& args) {
  po::options_description options("options");
  options.add_options()
      ("radius-m", po::value<std::string>()->default_value("0.005"), "sphere radius (m)")
      ("density-kg-m3", po::value<std::string>()->default_value("2500"), "density (kg/m3)")
      ("youngs-modulus-pa", po::value<std::string>()->default_value("5e7"), "Young's modulus (Pa)")
      ("poisson", po::value<std::string>()->default_value("0.25"), "Poisson's ratio")
      ("velocity-m-s", po::value<std::string>()->default_value("1"), "speed of each sphere towards the other (m/s)")
      ("restitution", po::value<std::string>()->default_value("1"), "coefficient of restitution e, 0 < e <= 1")
      ("wall", po::bool_switch(), "one sphere onto a fixed wall of the same material")
      ("angle-deg", po::value<std::string>(), "oblique (with --wall): incidence angle from the wall normal (deg); "
                                              "--velocity-m-s is then the sphere's speed")
      ("friction", po::value<std::string>(), "Coulomb friction mu for the oblique impact (default 0.3)")
      ("json", po::bool_switch(), "print the result as JSON");
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim dem impact [options]",
                  "Two identical spheres meet head-on, each at V (with --wall: one sphere at V onto a fixed\n"
                  "wall of the same material), with the Hertz-Mindlin law and viscous damping from e. Prints the\n"
                  "contact duration, maximum overlap and force beside Hertz theory, and the rebound. With --wall\n"
                  "--angle-deg A the sphere arrives at speed V, A from the normal, and the rebound's tangential\n"
                  "velocity, spin and normalised angles (Maw, Barber & Fawcett 1976) are printed too.",
                  "  pumpsim dem impact --radius-m 0.005 --density-kg-m3 2500 --youngs-modulus-pa 5e7 --poisson 0.25 "
                  "--velocity-m-s 1 --restitution 0.5 --json\n  pumpsim dem impact --wall --restitution 1\n"
                  "  pumpsim dem impact --wall --angle-deg 30 --friction 0.3 --youngs-modulus-pa 7e10 --json"))
    return kExitOk;
  dem::ImpactInput in;
  in.radius_m = quantity(vm, "radius-m", "m", 1e-6, 10);
  in.density_kg_m3 = quantity(vm, "density-kg-m3", "kg/m3", 1, 1e5);
  in.youngs_modulus_Pa = quantity(vm, "youngs-modulus-pa", "Pa", 1e3, 1e13);
  in.poisson_ratio = quantity(vm, "poisson", "", -0.99, 0.49);
  in.velocity_m_s = quantity(vm, "velocity-m-s", "m/s", 1e-6, 1e3);
  in.restitution = quantity(vm, "restitution", "", 1e-3, 1);
  in.wall = vm["wall"].as<bool>();
  const auto angle_deg = optional_quantity(vm, "angle-deg", "deg", 0, 89);
  const auto friction = optional_quantity(vm, "friction", "", 1e-3, 10);
  if (angle_deg && !in.wall) throw UsageError("--angle-deg needs --wall (the oblique impact is sphere-on-wall)");
  if (friction && !angle_deg) throw UsageError("--friction goes with --angle-deg (the oblique impact)");
  if (angle_deg) {
    in.friction = friction.value_or(0.3);
    const auto pt = dem::run_oblique_impact(in, units::deg_to_rad(*angle_deg));
    const double chi = dem::maw_chi(in.poisson_ratio);
    if (vm["json"].as<bool>()) {
      nlohmann::json j = {{"incidence_deg", *angle_deg}, {"friction", in.friction},
                          {"rebound_tangential_velocity_m_s", pt.rebound_tangential_velocity_m_s},
                          {"rebound_spin_rad_s", pt.rebound_spin_rad_s}, {"chi", chi},
                          {"normalised_incident_angle", pt.psi1}, {"normalised_recoil_angle", pt.psi2},
                          {"reference_recoil_angle", pt.psi2_reference}, {"gross_sliding", pt.slid_throughout}};
      fmt::print("{}\n", j.dump(2));
    } else {
      fmt::print("incidence {:.4g} deg, mu {:.4g}: rebound v_t {:.6g} m/s, spin {:.6g} rad/s ({})\n", *angle_deg,
                 in.friction, pt.rebound_tangential_velocity_m_s, pt.rebound_spin_rad_s,
                 pt.slid_throughout ? "gross sliding" : "sticking for part of the contact");
      fmt::print("Maw et al. normalised angles (chi {:.4g}): Psi1 {:.5g}, Psi2 {:.5g} (reference {:.5g}; "
                 "sliding line Psi1 - 4 chi = {:.5g})\n",
                 chi, pt.psi1, pt.psi2, pt.psi2_reference, dem::gross_sliding_recoil(chi, pt.psi1));
    }
    return kExitOk;
  }
  const double approach = in.wall ? in.velocity_m_s : 2 * in.velocity_m_s;
  const dem::ElasticMaterial m{"sphere", in.density_kg_m3, in.youngs_modulus_Pa, in.poisson_ratio};
  const double mass = in.density_kg_m3 * 4.0 / 3.0 * units::pi * std::pow(in.radius_m, 3);
  const auto th = dem::hertz_impact_theory(dem::effective_youngs_modulus(m, m), in.wall ? in.radius_m : in.radius_m / 2,
                                           in.wall ? mass : mass / 2, approach);
  // Refused by the overlap the inputs imply: Hertz theory holds for overlaps small against the
  // radius, and the engine stops a run past SimulationConfig's max_overlap_fraction (0.2 of a
  // radius); a softer, heavier or faster sphere would pass through the other one.
  const double overlap_fraction = th.max_overlap_m / in.radius_m;
  const double overlap_limit = dem::SimulationConfig{}.max_overlap_fraction;
  if (!(overlap_fraction <= overlap_limit))
    throw InfeasibleError(fmt::format(
        "these inputs imply a Hertz overlap of {:.3g} m, {:.3g} x the radius {:g} m (limit {:g}: the contact law "
        "holds for small overlaps, and the spheres would pass through each other); use a stiffer, lighter or "
        "slower sphere",
        th.max_overlap_m, overlap_fraction, in.radius_m, overlap_limit));
  const auto r = dem::run_impact(in);
  if (!std::isfinite(r.restitution) || r.restitution < 0 || r.restitution > 1 + 1e-9 ||
      !std::isfinite(r.max_overlap_m) || !std::isfinite(r.contact_duration_s))
    throw std::runtime_error(fmt::format("the impact run is invalid: restitution {:.6g} (must lie in [0, 1]), largest "
                                         "overlap {:.3g} m; the result is not printed",
                                         r.restitution, r.max_overlap_m));
  if (vm["json"].as<bool>()) {
    nlohmann::json j = {{"contact_duration_s", r.contact_duration_s}, {"max_overlap_m", r.max_overlap_m},
                        {"max_force_N", r.max_force_N}, {"rebound_velocity_m_s", r.rebound_velocity_m_s},
                        {"restitution", r.restitution}, {"time_step_s", r.time_step_s},
                        {"hertz_contact_duration_s", th.contact_duration_s},
                        {"hertz_max_overlap_m", th.max_overlap_m}, {"hertz_max_force_N", th.max_force_N}};
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("                     DEM          Hertz (e = 1)\n");
    fmt::print("contact duration   {:.6e} s  {:.6e} s\n", r.contact_duration_s, th.contact_duration_s);
    fmt::print("max overlap        {:.6e} m  {:.6e} m\n", r.max_overlap_m, th.max_overlap_m);
    fmt::print("max force          {:.6e} N  {:.6e} N\n", r.max_force_N, th.max_force_N);
    fmt::print("rebound velocity   {:.6g} m/s, restitution {:.6g} (input {:.6g}); time step {:.3e} s\n",
               r.rebound_velocity_m_s, r.restitution, in.restitution, r.time_step_s);
  }
  return kExitOk;
}

int cmd_dem_oblique(const Args& args) {
  po::options_description options("options");
  options.add_options()
      ("out", po::value<std::string>(), "output folder (oblique_impact.csv and .svg/.png)")
      ("friction", po::value<std::string>()->default_value("0.3"), "Coulomb friction mu")
      ("poisson", po::value<std::string>()->default_value("0.25"), "Poisson's ratio (sets chi)")
      ("radius-m", po::value<std::string>()->default_value("0.005"), "sphere radius (m)")
      ("density-kg-m3", po::value<std::string>()->default_value("2500"), "density (kg/m3)")
      ("youngs-modulus-pa", po::value<std::string>()->default_value("7e10"),
       "Young's modulus (Pa); stiff, so that the lever arm R - delta is R to 0.1 %")
      ("speed-m-s", po::value<std::string>()->default_value("0.5"), "speed of the sphere (m/s)")
      ("points", po::value<std::string>()->default_value("32"), "incidence angles in the sweep");
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim dem oblique --out DIR [options]",
                  "A sphere hits a wall of the same material at speed V and angle theta from the normal (e = 1,\n"
                  "Hertz-Mindlin with the Coulomb limit), for Psi1 from 0 to 1.6 x 4 chi in Maw, Barber & Fawcett's\n"
                  "(1976) normalisation: Psi = 2 (1 - nu) / (mu (2 - nu)) V_s / V_n1, chi = 3.5 (1 - nu) / (2 - nu).\n"
                  "Writes the engine's Psi2 beside the law's reference solution and the gross-sliding line\n"
                  "Psi2 = Psi1 - 4 chi, plots them, and finds where gross sliding begins (bisection).",
                  "  pumpsim dem oblique --out out/oblique\n  pumpsim dem oblique --out out/oblique --friction 0.1 --poisson 0.3"))
    return kExitOk;
  if (!vm.count("out")) throw UsageError("--out is required (the folder for oblique_impact.csv and the plot)");
  const std::string out = vm["out"].as<std::string>();
  dem::ImpactInput base;
  base.wall = true;
  base.restitution = 1.0;
  base.friction = quantity(vm, "friction", "", 1e-3, 10);
  base.poisson_ratio = quantity(vm, "poisson", "", -0.99, 0.49);
  base.radius_m = quantity(vm, "radius-m", "m", 1e-6, 10);
  base.density_kg_m3 = quantity(vm, "density-kg-m3", "kg/m3", 1, 1e5);
  base.youngs_modulus_Pa = quantity(vm, "youngs-modulus-pa", "Pa", 1e3, 1e13);
  base.velocity_m_s = quantity(vm, "speed-m-s", "m/s", 1e-6, 1e3);
  const double points = quantity(vm, "points", "", 2, 2000);
  if (points != std::floor(points)) throw UsageError("--points: expected a whole number");
  const double nu = base.poisson_ratio, chi = dem::maw_chi(nu), kappa = 2 * (1 - nu) / (2 - nu);
  const double psi_max = 1.6 * 4 * chi;
  // Everything is computed before anything is written.
  std::vector<dem::ObliquePoint> sweep;
  for (int k = 0; k <= static_cast<int>(points); ++k) {
    const double psi1 = psi_max * k / points;
    sweep.push_back(dem::run_oblique_impact(base, std::atan(psi1 * base.friction / kappa)));
  }
  const double threshold = dem::engine_gross_sliding_threshold(base);
  const double threshold_law = dem::total_spring_gross_sliding_threshold(chi);
  std::string csv = "incidence_deg,psi1,psi2,psi2_reference,psi2_gross_sliding,rebound_tangential_velocity_m_s,"
                    "rebound_spin_rad_s,gross_sliding\n";
  double worst_reference = 0, worst_sliding = 0;
  for (const auto& p : sweep) {
    const double sliding = dem::gross_sliding_recoil(chi, p.psi1);
    csv += fmt::format("{:.6f},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{}\n", units::rad_to_deg(p.incidence_rad),
                       p.psi1, p.psi2, p.psi2_reference, sliding, p.rebound_tangential_velocity_m_s,
                       p.rebound_spin_rad_s, p.slid_throughout ? 1 : 0);
    worst_reference = std::max(worst_reference, std::fabs(p.psi2 - p.psi2_reference));
    if (p.psi1 > threshold_law) worst_sliding = std::max(worst_sliding, std::fabs(p.psi2 - sliding));
  }
  PlotSpec plot;
  plot.title = fmt::format("Oblique impact on a wall, e = 1, mu = {:.3g}, nu = {:.3g} (chi = {:.3g})", base.friction, nu, chi);
  plot.x_label = "normalised incident angle Psi1 = 2(1-nu)/(mu(2-nu)) V_s1/V_n1";
  plot.y_label = "normalised recoil angle Psi2 = 2(1-nu)/(mu(2-nu)) V_s2/V_n1";
  PlotSeries engine{"pumpsim engine", {}, {}, "points", 7};
  for (const auto& p : sweep) {
    engine.x.push_back(p.psi1);
    engine.y.push_back(p.psi2);
  }
  PlotSeries reference{"reference solution of the law (dimensionless ODE)", {}, {}, "lines", 7};
  for (int k = 0; k <= 400; ++k) {
    const double psi1 = psi_max * k / 400.0;
    reference.x.push_back(psi1);
    reference.y.push_back(dem::oblique_reference(chi, psi1).recoil);
  }
  PlotSeries sliding{"gross sliding, Coulomb: Psi2 = Psi1 - 4 chi", {dem::maw_gross_sliding_threshold(chi), psi_max},
                     {dem::gross_sliding_recoil(chi, dem::maw_gross_sliding_threshold(chi)),
                      dem::gross_sliding_recoil(chi, psi_max)}, "lines", 7};
  PlotSeries rigid{"no slip (Psi2 = 0 in rigid-body theory)", {0, 4 * chi}, {0, 0}, "lines", 7};
  plot.series = {reference, sliding, rigid, engine};
  plot.key_position = "top left";
  OutputFolder folder(out);  // written whole or not at all; a second run into it is refused
  write_file_atomic(join_path(folder.path(), "oblique_impact.csv"), csv);
  const bool drawn = render_plot(plot, join_path(folder.path(), "oblique_impact"));
  folder.commit();
  fmt::print("{} impacts, Psi1 0 .. {:.3g}; engine vs reference solution: largest |dPsi2| {:.3g} ({:.2f} % of 4 chi)\n",
             sweep.size(), psi_max, worst_reference, 100 * worst_reference / (4 * chi));
  fmt::print("above Psi1 = 4 chi - 2/3: largest |Psi2 - (Psi1 - 4 chi)| {:.3g} ({:.2f} % of 4 chi)\n", worst_sliding,
             100 * worst_sliding / (4 * chi));
  fmt::print("gross sliding from Psi1 = {:.5g} (engine, bisection); this law's closed form 4 chi - 2/3 = {:.5g} "
             "({:+.2f} %); Maw et al.'s 4 chi - 1 = {:.5g} for Mindlin's incremental law\n",
             threshold, threshold_law, 100 * (threshold - threshold_law) / threshold_law,
             dem::maw_gross_sliding_threshold(chi));
  if (drawn)
    fmt::print("wrote {}/oblique_impact.csv and {}/oblique_impact.svg/.png\n", out, out);
  else
    fmt::print("wrote {}/oblique_impact.csv; the plot oblique_impact.svg/.png is missing (gnuplot failed)\n", out);
  return kExitOk;
}

int cmd_dem_calibrate(const Args& args) {
  po::options_description options("options");
  options.add_options()
      ("test", po::value<std::string>(), "drop | roll | slide | cohesion")
      ("restitution", po::value<std::string>(), "e (drop; default 0.5, assumed)")
      ("rolling-friction", po::value<std::string>(), "mu_r (roll, cohesion; default 0.083, B1 CAP-geometry)")
      ("static-friction", po::value<std::string>(), "mu_s (slide; default 0.178, B1 CAP-geometry)")
      ("surface-energy-j-m2", po::value<std::string>(), "gamma (cohesion; default 0.374, B1)")
      ("diameter-mm", po::value<std::string>(), "sphere diameter (mm; default 12)")
      ("drop-height-mm", po::value<std::string>(), "release height H (mm; default 100)")
      ("tilt-rate-deg-s", po::value<std::string>(), "plate tilt rate (deg/s; default 5.73 = 0.1 rad/s)")
      ("json", po::bool_switch(), "print {\"test\", \"input\", \"measured\"} as JSON")
      ("materials", po::value<std::string>()->value_name("FILE"),
       "material table with the glass and steel rows (default: the bundled data/materials.csv)");
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim dem calibrate --test drop|roll|slide|cohesion [options]",
                  "Runs one of the paper's mesocalibration tests (section 2.3) in the DEM with the paper's glass\n"
                  "sphere on its stainless-steel plate, and measures the parameter as the laboratory did:\n"
                  "drop: e = sqrt(h/H) (eq. 1); roll: mu_r = tan(theta_c) (eq. 2); slide: a bonded triplet,\n"
                  "mu_s = tan(theta_c) (eq. 3); cohesion: JKR sphere, gamma from the rolling balance with\n"
                  "F_pullout = 1.5 pi gamma R*. The measured value should give back the input.",
                  "  pumpsim dem calibrate --test drop --restitution 0.6 --json\n"
                  "  pumpsim dem calibrate --test cohesion --surface-energy-j-m2 0.374 --diameter-mm 12"))
    return kExitOk;
  if (!vm.count("test")) throw UsageError("--test is required (drop, roll, slide or cohesion)");
  dem::CalibrationInput in;
  const auto tables = dem_tables(vm);
  in.particle = dem::paper_glass(*tables);
  in.plate = dem::paper_steel(*tables);
  try {
    in.test = dem::parse_calibration_test(vm["test"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--test: ") + e.what());
  }
  if (auto v = optional_quantity(vm, "restitution", "", 0.01, 1)) in.restitution = *v;
  if (auto v = optional_quantity(vm, "rolling-friction", "", 0.001, 1)) in.rolling_friction = *v;
  if (auto v = optional_quantity(vm, "static-friction", "", 0.01, 1.5)) in.static_friction = *v;
  if (auto v = optional_quantity(vm, "surface-energy-j-m2", "J/m2", 0, 100)) in.surface_energy_J_m2 = *v;
  if (auto v = optional_quantity(vm, "diameter-mm", "mm", 0.1, 100)) in.diameter_m = units::mm_to_m(*v);
  if (auto v = optional_quantity(vm, "drop-height-mm", "mm", 1, 10000)) in.drop_height_m = units::mm_to_m(*v);
  if (auto v = optional_quantity(vm, "tilt-rate-deg-s", "deg/s", 0.01, 90)) in.tilt_rate_rad_s = units::deg_to_rad(*v);
  if (in.test == dem::CalibrationTest::Slide && in.static_friction <= in.rolling_friction)
    throw UsageError("slide: --static-friction must exceed --rolling-friction");
  const auto r = dem::run_calibration(in);
  if (vm["json"].as<bool>()) {
    nlohmann::json j = {{"test", r.test}, {"parameter", r.parameter}, {"input", r.input}, {"measured", r.measured},
                        {"relative_error", (r.measured - r.input) / r.input}, {"time_step_s", r.time_step_s},
                        {"steps", r.steps}};
    if (in.test != dem::CalibrationTest::Drop) j["critical_angle_deg"] = units::rad_to_deg(r.critical_angle_rad);
    else j["rebound_height_m"] = r.rebound_height_m;
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{} test: {} input {:.6g}, measured {:.6g} ({:+.3f} %)\n", r.test, r.parameter, r.input, r.measured,
               100 * (r.measured - r.input) / r.input);
    if (in.test != dem::CalibrationTest::Drop)
      fmt::print("critical tilt angle {:.4f} deg; ", units::rad_to_deg(r.critical_angle_rad));
    else
      fmt::print("rebound height {:.6g} m from {:.6g} m; ", r.rebound_height_m, in.drop_height_m);
    fmt::print("{} steps of {:.3e} s\n", r.steps, r.time_step_s);
  }
  return kExitOk;
}

int cmd_dem_bench(const Args& args) {
  po::options_description options("options");
  options.add_options()
      ("particles", po::value<std::string>()->default_value("10088"), "number of spheres")
      ("steps", po::value<std::string>()->default_value("20000"), "timed steps of 1e-5 s")
      ("settle-steps", po::value<std::string>()->default_value("32000"), "settling steps of 2.5e-5 s")
      ("threads", po::value<std::string>()->default_value("1"), "OpenMP threads")
      ("no-cohesion", po::bool_switch(), "timed phase without sjkr cohesion and CDT rolling friction")
      ("state", po::value<std::string>(), "settled bed file: loaded if it exists, else written")
      ("liggghts-dump", po::value<std::string>(), "start from LIGGGHTS's settled bed instead: a text dump "
                                                  "(custom id x y z vx vy vz omegax omegay omegaz radius)")
      ("scalar-contacts", po::bool_switch(), "the sphere-sphere and sphere-wall laws in the scalar loops "
                                          "instead of vectorised batches (the same forces to round-off; "
                                          "for comparison)")
      ("json", po::bool_switch(), "print the result as JSON");
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim dem bench [options]",
                  "The benchmark shared with LIGGGHTS (bench/liggghts): 8 mm glass spheres settled\n"
                  "in a 100 mm cylinder, then timed in the dense bed. Prints particle-steps per second and the\n"
                  "sanity figures to compare with LIGGGHTS: contacts per particle and the bed height.",
                  "  pumpsim dem bench --particles 10088 --steps 20000 --threads 2 --json\n"
                  "  pumpsim dem bench --state /tmp/bed.state --no-cohesion --json\n"
                  "  pumpsim dem bench --liggghts-dump bed.dump --steps 2000 --no-cohesion --json"))
    return kExitOk;
  dem::BenchInput in;
  in.particles = static_cast<std::int64_t>(quantity(vm, "particles", "", 1, 5e6));
  in.steps = static_cast<std::int64_t>(quantity(vm, "steps", "", 1, 1e9));
  in.settle_steps = static_cast<std::int64_t>(quantity(vm, "settle-steps", "", 0, 1e9));
  in.threads = static_cast<int>(quantity(vm, "threads", "", 1, 256));
  in.cohesion_and_rolling = !vm["no-cohesion"].as<bool>();
  in.batched_contacts = !vm["scalar-contacts"].as<bool>();
  if (vm.count("state")) in.state_path = vm["state"].as<std::string>();
  if (vm.count("liggghts-dump")) in.liggghts_dump_path = vm["liggghts-dump"].as<std::string>();
  if (vm.count("state") && vm.count("liggghts-dump")) throw UsageError("--state and --liggghts-dump: give one bed");
  in.progress = true;
  const auto r = dem::run_bench(in);
  if (vm["json"].as<bool>()) {
    nlohmann::json j = {{"particles", r.particles}, {"steps", r.steps}, {"threads", r.threads},
                        {"cohesion_and_rolling", r.cohesion_and_rolling}, {"time_step_s", r.time_step_s},
                        {"settle_seconds", r.settle_seconds}, {"wall_seconds", r.wall_seconds},
                        {"cpu_seconds", r.cpu_seconds}, {"neighbour_builds", r.neighbour_builds},
                        {"neighbours_per_particle", r.neighbours_per_particle},
                        {"particle_steps_per_second", r.particle_steps_per_second},
                        {"contacts_per_particle", r.contacts_per_particle}, {"bed_height_m", r.bed_height_m},
                        {"centre_of_mass_z_m", r.centre_of_mass_z_m}, {"kinetic_energy_J", r.kinetic_energy_J},
                        {"kernel", r.kernel}};
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print("{} particles, {} steps, {} thread(s), contact kernel {}: {:.3e} particle-steps/s ({:.2f} s)\n",
               r.particles, r.steps, r.threads, r.kernel, r.particle_steps_per_second, r.wall_seconds);
    fmt::print("contacts per particle {:.3f}, centre of mass z {:.5f} m, bed height {:.4f} m\n",
               r.contacts_per_particle, r.centre_of_mass_z_m, r.bed_height_m);
  }
  return kExitOk;
}

}  // namespace pumpsim::cli
