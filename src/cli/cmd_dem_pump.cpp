// `pumpsim dem pump`: the reduced DEM pumping case (models/dem/pump/pump_case.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "models/dem/engine/limits.hpp"
#include "models/dem/pump/pump_case.hpp"
#include "src/cli/cli.hpp"
#include "src/cli/data_flags.hpp"
#include "src/cli/dem_flags.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::cli {

int cmd_dem_pump(const Args& args) {
  dem::PumpCaseSpec defaults = dem::default_pump_case();
  // The whole case is the long run users start by hand: all the machine's cores by default (the
  // dem model and the batch keep 1 thread a run; results are bit-identical for a thread count).
  defaults.setup.reduction.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  po::options_description options("options");
  options.add_options()
      ("mix", po::value<std::string>()->default_value("B1"), "mix id of data/mixes.csv (A1..C3)")
      ("speed-m-s", po::value<std::string>()->default_value("0.53"), "piston speed (the paper: 0.53 or 0.71)")
      ("out", po::value<std::string>()->required(), "output folder")
      ("plug-length-m", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.setup.plug_length_m)),
       "plug length (section 3.4.2: 0.935)")
      ("piston-start-m", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.setup.piston_start_m)),
       "piston's start along the horizontal pipe (0 = the paper's inlet; default: front 0.4 m before the bend)")
      ("wall-surface-energy-scale", po::value<std::string>()->default_value("1"),
       "factor on the MP-wall and CAP-wall surface energies of data/contact_parameters.csv (0: no "
       "adhesion at the wall)")
      ("solid-fraction", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.setup.solid_fraction)),
       "share of the plug's volume filled by the generated particles")
      ("end-time-s", po::value<std::string>(), "stop at this time (default: tail out of the bend + --vertical-run-m)")
      ("vertical-run-m", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.vertical_run_m)),
       "piston travel after the plug's tail has left the bend")
      ("piston-ramp-s", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.piston_ramp_s)),
       "the piston's speed rises linearly from 0 over this time (assumed; 0: full speed at t = 0)")
      ("startup-s", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.startup_s)),
       "start-up time left out of the horizontal mean (the paper: stable after 0.2 s)")
      ("rayleigh-safety", po::value<std::string>()->default_value(fmt::format("{:g}", defaults.rayleigh_safety)),
       "time step as a fraction of the Rayleigh time step (EDEM's guidance: up to 0.4; ignored with --time-step-s)")
      ("max-overlap-fraction",
       po::value<std::string>()->default_value(fmt::format("{:g}", defaults.max_overlap_fraction)),
       "stop the run when an overlap passes this fraction of a radius (the engine's guard)")
      ("energy-audit", po::bool_switch(),
       "audit the horizontal stage's energy (piston work = layer + contact dissipation + kinetic and potential "
       "energy change; summary.json energy_audit); the contact laws then run unbatched (slower)");
  add_wall_law_options(options, defaults.setup.layer);
  options.add_options()
      ("layer-at-centre", po::bool_switch(),
       "the layer's force at each particle's centre with the centre's velocity, no torque (the exported "
       "LIGGGHTS deck's approximation, for comparing the two codes; default: at the point nearest the wall)");
  add_reduction_options(options, defaults.setup.reduction);  // the whole case's G x 0.1
  add_dem_table_options(options);
  po::variables_map vm;
  if (!parse_args(args, options, vm, "pumpsim dem pump --mix ID --speed-m-s V --out DIR [options]",
                  fmt::format(
                  "The reduced DEM of pumping (Hao et al. 2021, sections 3.4.2, 4.2): a plug pushed by a piston\n"
                  "through a horizontal pipe, a 90 deg bend of radius 0.35 m and a vertical pipe (100 mm).\n"
                  "Writes pressure.csv and pressure.png (Figure 18), contacts.png (Figures 20-22), vtk/ and\n"
                  "summary.json (stage means found from where the plug is, horizontal loss per metre,\n"
                  "contacts by pair type, velocity profiles, CAP share of the wall force, the layer's share of\n"
                  "the wall force). The pipe wall's law (--wall-law): the lubricating layer of the mix's\n"
                  "tribometer values (default), tau_w = tau0_LL + (mu_LL / e) u, carried by the particles in a\n"
                  "band e at the wall, or Coulomb friction (the paper's; its plug jams: add\n"
                  "--shear-modulus-scale {coulomb_h:g} for the horizontal stage, {coulomb_w:g} for the bend).\n"
                  "Reductions: --mp-diameter-mm, --shear-modulus-scale (default {scale:g}), --piston-start-m,\n"
                  "--rayleigh-safety (docs/dem-pump.md).\n"
                  "The defaults (--threads: this machine's {cores} cores) run the whole B1 case: a long run,\n"
                  "minutes; see docs/dem-pump.md.\n"
                  "A run the engine stops (an overlap past --max-overlap-fraction) exits 1 and leaves\n"
                  "vtk/plug_failed.vtk and pressure.partial.csv.",
                  fmt::arg("scale", defaults.setup.reduction.shear_modulus_scale),
                  fmt::arg("coulomb_h", dem::kCoulombHorizontalShearModulusScale),
                  fmt::arg("coulomb_w", dem::kCoulombWholeCaseShearModulusScale),
                  fmt::arg("cores", defaults.setup.reduction.threads)),
                  "  pumpsim dem pump --mix B1 --speed-m-s 0.53 --out out/dem-pump-B1\n"
                  "  pumpsim dem pump --mix B1 --speed-m-s 0.53 --end-time-s 0.6 --out out/dem-pump-B1-h\n"
                  "  pumpsim dem pump --mix B1 --speed-m-s 0.53 --end-time-s 0.6 --wall-law coulomb --shear-modulus-scale 0.03 --out out/dem-pump-B1-coulomb\n"
                  "  pumpsim dem pump --mix B1 --speed-m-s 0.53 --out /tmp/p --plug-length-m 0.15 "
                  "--piston-start-m 2.9 --end-time-s 0.2"))
    return kExitOk;
  dem::PumpCaseSpec spec = defaults;
  spec.setup.tables = dem_tables(vm);
  spec.setup.mix_id = vm["mix"].as<std::string>();
  spec.setup.piston_speed_m_s = quantity(vm, "speed-m-s", "m/s", 0.01, 10);
  spec.setup.reduction = read_reduction(vm);
  spec.setup.plug_length_m = quantity(vm, "plug-length-m", "m", 0.02, 3.2);
  spec.setup.piston_start_m = quantity(vm, "piston-start-m", "m", 0, 3.2);
  spec.setup.solid_fraction = quantity(vm, "solid-fraction", "", 0.05, 0.62);
  spec.setup.wall_surface_energy_scale = quantity(vm, "wall-surface-energy-scale", "", 0, 10);
  spec.end_time_s = optional_quantity(vm, "end-time-s", "s", 1e-6, 100);
  spec.vertical_run_m = quantity(vm, "vertical-run-m", "m", 0, 1.2);
  spec.piston_ramp_s = quantity(vm, "piston-ramp-s", "s", 0, 10);
  spec.startup_s = quantity(vm, "startup-s", "s", 0, 10);
  spec.rayleigh_safety = quantity(vm, "rayleigh-safety", "", 0.01, dem::kMaxTimeStepRayleighFraction);
  spec.max_overlap_fraction = quantity(vm, "max-overlap-fraction", "", 1e-6, 1);
  spec.setup.layer = read_wall_law(vm);
  spec.setup.layer.at_centre = vm["layer-at-centre"].as<bool>();
  if (spec.setup.layer.at_centre && !spec.setup.layer.enabled)
    throw UsageError("--layer-at-centre: the layer's point of action needs --wall-law layer");
  spec.energy_audit = vm["energy-audit"].as<bool>();
  spec.out_dir = vm["out"].as<std::string>();
  dem::RunControl control(checkpoint_options(vm, "pump", args, spec.out_dir));
  const auto r = dem::run_pump_case(spec, control);
  control.finished();  // the outputs are written: a checkpoint would be stale
  const auto& st = r.stages;
  fmt::print("mix {} at {} m/s ({}, dt {:.3g} s): {} particles, {} steps, {:.1f} s wall, {:.1f} s CPU, {:.3g} "
             "particle-steps/s, largest overlap {:.1f} % of a radius\n",
             spec.setup.mix_id, spec.setup.piston_speed_m_s, r.reduction, r.time_step_s, r.particles, r.steps,
             r.wall_time_s, r.cpu_time_s, r.particle_steps_per_s, 100 * r.max_overlap_fraction);
  fmt::print("stage mean pressure (MPa): horizontal {:.4f}, bend {:.4f}, vertical {:.4f}\n",
             units::pa_to_mpa(st.pressure_Pa[0]), units::pa_to_mpa(st.pressure_Pa[1]),
             units::pa_to_mpa(st.pressure_Pa[2]));
  fmt::print("horizontal loss {:.4f} MPa/m; break-out peak {:.4f} MPa at {:.3f} s\n",
             units::pa_to_mpa(r.horizontal_loss_Pa_per_m), units::pa_to_mpa(r.peak_pressure_Pa), r.peak_time_s);
  if (spec.setup.layer.enabled)
    fmt::print("wall law: lubricating layer (e {:g} mm{}{}{}); in the horizontal stage it carries {:.1f} % of the "
               "pipe's axial force ({:.0f} particles in its band, {:.0f} reaching through)\n",
               units::m_to_mm(spec.setup.layer.thickness_m),
               spec.setup.layer.cap_reach_through ? ", CAP reach through" : "",
               spec.setup.layer.at_centre ? ", at the centres" : "",
               spec.setup.layer.bulk_yield_factor > 0
                   ? fmt::format(", + {:g} tau0", spec.setup.layer.bulk_yield_factor)
                   : std::string(),
               100 * st.layer_share_of_wall_axial_force[0], st.layer_band_particles[0], st.layer_reach_through[0]);
  else
    fmt::print("wall law: Coulomb friction\n");
  if (spec.energy_audit && std::isfinite(r.energy_audit.closure))
    fmt::print("energy audit, horizontal stage: piston work {:.4g} J = layer {:.4g} + contacts {:.4g} + kinetic {:.4g} "
               "+ potential {:.4g} J, closure {:+.2f} %\n",
               r.energy_audit.piston_work_J, r.energy_audit.layer_dissipation_J, r.energy_audit.contact_dissipation_J,
               r.energy_audit.kinetic_change_J, r.energy_audit.potential_change_J, 100 * r.energy_audit.closure);
  fmt::print("written to {}\n", spec.out_dir);
  return kExitOk;
}

}  // namespace pumpsim::cli
