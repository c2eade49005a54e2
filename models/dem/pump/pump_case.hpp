// The reduced DEM pumping case (Hao et al. 2021, sections 3.4.2 and 4.2): a plug pushed by a
// piston through the horizontal pipe, the 90 deg bend and the vertical pipe of
// data/circuits/dem_pipe.csv, with Hertz-Mindlin + JKR contacts of data/contact_parameters.csv.
//
// Reduced on purpose (defaults in DemReduction and here, effects in docs/dem-pump.md):
// larger mortar particles, a softer material (shear modulus scale), and a shorter span (the
// piston starts `piston_start_m` along the pipe, so the plug is close to the bend).
//
// Stages come from where the plug is (arc lengths of the particle centres along the
// centreline, robust 0.5 % / 99.5 % quantiles as tail / front): horizontal while the front is
// before the bend (after a start-up time), bend while any of the plug is in the bend, vertical
// once the tail has left it.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "models/dem/pump/pump_setup.hpp"

namespace pumpsim::dem {

// The piston's start-up (an assumption of pumpsim, not the paper's, which does not say how its
// piston starts): the speed rises linearly from 0 to the set speed over `ramp_s`, so a loose
// plug is not hit at full speed at t = 0. ramp_s = 0 gives the step start.
//   v(t) = V t / T for t < T, V after;  s(t) = V t^2 / (2T) for t < T, V (t - T/2) after.
double ramped_piston_speed_m_s(double time_s, double speed_m_s, double ramp_s);
double ramped_piston_travel_m(double time_s, double speed_m_s, double ramp_s);
// Inverse of ramped_piston_travel_m: the time at which the piston has travelled distance_m.
double time_to_travel_s(double distance_m, double speed_m_s, double ramp_s);

// Pump-specific defaults (labelled assumptions; docs/dem-pump.md gives the measurements):
// a 0.1 s speed ramp, inside the 0.2 s start-up that the stage means exclude.
constexpr double kDefaultPistonRampS = 0.1;
// The shear-modulus scale of the whole case (`pumpsim dem pump`, default_pump_case()) and of the
// horizontal stage alone (the `dem` model and its batch): G x 0.01, the shared reduction's, with the
// lubricating layer at the wall (the default since the layer: docs/dem-pump.md). The layer's
// wall stress does not grow with the plug's axial stress, so the full plug slides at a few
// hundredths of a MPa (B1: 0.012 MPa, largest overlap 6.5 %) and its loss per metre is within 2 %
// of G x 0.03's (0.01267 vs 0.01243 MPa/m). With Coulomb friction at the wall (--wall-law coulomb,
// the paper's) the plug jams: it needs G x 0.03 for the horizontal stage and G x 0.1 for the bend.
// 35 % of the Rayleigh time step with it (below).
constexpr double kPumpShearModulusScale = 0.01;
constexpr double kHorizontalStageShearModulusScale = 0.01;
// The Coulomb wall's moduli, measured (docs/dem-pump.md): G x 0.03 carries the horizontal stage,
// G x 0.1 the bend.
constexpr double kCoulombHorizontalShearModulusScale = 0.03;
constexpr double kCoulombWholeCaseShearModulusScale = 0.1;
constexpr double kPumpRayleighSafety = 0.35;
// The neighbour list's Verlet skin, a fraction of the largest radius (the engine's default 0.2):
// the plug moves as a whole, so the list is rebuilt for its travel, not for its spheres' relative
// motion; a wider skin rebuilds it half as often for a few more listed pairs. The same results
// to the bit on one thread (every pair within reach is listed with either skin); measured: 3.2 %
// less wall time on the pump case to 0.2 s, 4.2 % on the short case (farm-bench --vs, 1 thread;
// single runs of the short case: 0.2 / 0.4 / 0.6 took 3.38 / 3.21 / 3.26 s). The slump case,
// whose spheres move apart, was 1 % slower with it and keeps the default.
constexpr double kPumpSkinFraction = 0.4;

struct PumpCaseSpec {
  PumpSetupSpec setup;         // mix, speed, reduction, plug
  double startup_s = 0.2;      // excluded from the horizontal mean (the paper: stable after 0.2 s)
  double vertical_run_m = 0.1; // piston travel after the tail has left the bend
  std::optional<double> end_time_s;  // overrides the end (CI runs)
  double sample_interval_s = 2e-3;
  int vtk_snapshots = 8;       // over the run (0: none)
  std::string out_dir;         // empty: nothing written
  std::string progress_label;  // prefix of the progress lines; empty: "dem pump MIX V m/s"
  double piston_ramp_s = kDefaultPistonRampS;  // start-up speed ramp (above)
  // Time step = rayleigh_safety x the Rayleigh time step (the engine's default 0.2).
  double rayleigh_safety = 0.2;
  // The engine's overlap guard: stop when an overlap passes this fraction of a radius.
  double max_overlap_fraction = 0.2;
  // Energy audit (piston work against the layer's and the contacts' dissipation and the change
  // of kinetic and potential energy, summary.json "energy_audit"): the contact laws then run in
  // their scalar loops (the same forces to round-off, slower).
  bool energy_audit = false;
};
PumpCaseSpec default_pump_case();  // B1, 0.53 m/s, piston 1.865 m along (front 0.4 m before the bend)

struct StageMeans {
  std::array<double, 3> pressure_Pa{};  // horizontal, bend, vertical
  std::array<double, 3> samples{};
  std::array<std::array<double, 5>, 3> contacts{};  // by stage, by kCountedPairs (below)
  std::array<std::array<double, 5>, 3> velocity_profile{};  // axial velocity / piston speed,
                                                            // 5 radial bins r/R, by stage: the
                                                            // mean over the particles in a straight
                                                            // part (NaN: none in the stage)
  std::array<std::array<double, 5>, 3> velocity_profile_particles{};  // particle samples behind it
  std::array<double, 3> cap_wall_force_share{};  // of the wall normal force on CAP
  // The lubricating layer (zero without one), by stage: its share of the pipe walls' axial force
  // (horizontal pipe; the rest is Coulomb friction of the contacts), its yield and viscous parts
  // (N), the particles in its band, those reaching through it, the wetted wall area (m^2).
  std::array<double, 3> layer_share_of_wall_axial_force{};
  std::array<double, 3> layer_yield_force_N{}, layer_viscous_force_N{};
  std::array<double, 3> layer_band_particles{}, layer_reach_through{}, layer_wetted_area_m2{};
};

// The order of the contact counts by pair (StageMeans::contacts, the history's columns, the plot;
// the paper's Figures 20-22): index = counted_pair_index(PairType).
inline constexpr std::array<PairType, 5> kCountedPairs = {PairType::CapCap, PairType::CapWall, PairType::MpCap,
                                                         PairType::MpWall, PairType::MpMp};
constexpr int counted_pair_index(PairType t) {
  int i = 0;
  while (kCountedPairs[static_cast<std::size_t>(i)] != t) ++i;
  return i;
}
const char* counted_pair_name(int index);  // of kCountedPairs: "CAP-CAP", "CAP-wall", ... (the inputs' names)

struct PumpSample {
  double time_s = 0, piston_travel_m = 0;  // the piston face's arc length (measured on the wall)
  double piston_pressure_Pa = 0;        // force on the piston along its axis / pipe area
  double piston_axial_force_N = 0;      // force the piston exerts on the particles, along x
  double pipe_axial_force_N = 0;        // force the particles exert on the horizontal pipe, along x
  double front_m = 0, tail_m = 0;       // arc lengths of the plug
  int stage = 0;                        // 0 horizontal, 1 bend, 2 vertical (-1 start-up)
  std::array<long, 5> contacts{};
  long particles_outside = 0;           // centres beyond the pipe wall (should stay 0)
  double cap_wall_force_share = 0;
  double max_overlap_fraction = 0;      // the engine's largest overlap / radius, last step
  // The lubricating layer (zero without one): its axial force on the horizontal pipe (N), its
  // yield and viscous parts over all pipe walls (N), particles in its band and reaching through,
  // wetted area (m^2).
  double layer_axial_force_N = 0, layer_yield_force_N = 0, layer_viscous_force_N = 0;
  long layer_band_particles = 0, layer_reach_through = 0;
  double layer_wetted_area_m2 = 0;
  // Energies since t = 0 (J): the piston's work on the particles, the layer's dissipation, the
  // work of the contact forces on the relative motion at the contacts (energy audit only, else
  // 0), the particles' kinetic and potential energy now.
  double piston_work_J = 0, layer_dissipation_J = 0, contact_work_J = 0, kinetic_energy_J = 0,
         potential_energy_J = 0;
};

struct PumpResult {
  std::vector<PumpSample> samples;
  StageMeans stages;
  double horizontal_loss_Pa_per_m = 0;  // horizontal mean / plug length
  std::array<double, 5> bend_rise_percent{};  // contacts: bend mean vs horizontal mean (NaN: no bend stage)
  std::size_t particles = 0, particles_final = 0;
  std::int64_t steps = 0;
  double time_step_s = 0, wall_time_s = 0, particle_steps_per_s = 0;
  double cpu_time_s = 0;  // user + system time of the process over the run (all threads)
  double max_overlap_fraction = 0;  // largest over the samples
  double front_at_bend_s = 0, tail_leaves_bend_s = 0;
  std::string reduction;
  double peak_pressure_Pa = 0, peak_time_s = 0;  // the largest piston pressure sampled (the break-out)
  // The energy audit over the horizontal stage (its first to its last sample; with
  // PumpCaseSpec::energy_audit): W_piston = D_layer + D_contacts + dKE + dPE, the closure is the
  // right side over the left minus 1. NaN without an audit or a horizontal stage.
  struct EnergyAudit {
    double piston_work_J = NAN, layer_dissipation_J = NAN, contact_dissipation_J = NAN, kinetic_change_J = NAN,
           potential_change_J = NAN, closure = NAN;
  } energy_audit;
};

// Runs the case (progress on stderr) and, with out_dir, writes pressure.csv (with the contact
// numbers), pressure.png/svg/gp, contacts.png, vtk/*.vtk and summary.json.
// When the engine stops the run (InstabilityError), it rethrows an InstabilityError whose message
// adds where the largest overlap is (pair type, arc length, distance from the piston) and which
// flags to change; with out_dir it first writes the last state as vtk/plug_failed.vtk and the
// samples so far as pressure.partial.csv (both atomically), and removes a pressure.csv and
// summary.json left by an earlier run, so the folder does not look complete.
PumpResult run_pump_case(const PumpCaseSpec& spec);
class RunControl;
// The same with checkpoints and resume (models/dem/output/checkpoint.hpp): `control` writes them
// between steps and, resuming, gives the saved state in place of the fresh one.
PumpResult run_pump_case(const PumpCaseSpec& spec, RunControl& control);

// pressure.csv's text (also pressure.partial.csv's).
std::string pump_samples_csv(const std::vector<PumpSample>& samples);

// What a run with out_dir writes (pressure.csv, pressure.png/svg/gp, contacts.png, summary.json),
// from its result; also `pumpsim import liggghts` (models/dem/export/liggghts.hpp).
void write_pump_outputs(const PumpCaseSpec& spec, const PumpResult& r);

// summary.json's text.
std::string pump_summary_json(const PumpCaseSpec& spec, const PumpResult& r);

}  // namespace pumpsim::dem
