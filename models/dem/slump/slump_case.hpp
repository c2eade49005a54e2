// The slump test in the DEM (Hao et al. 2021, sections 3.4.1 and 4.1): the GB/T 50080 cone filled
// with a mix's CAP and MP (Excess Paste Theory, models/dem/mix), standing on a steel plate; the
// particles settle under gravity with the cone fixed, the excess above the rim is struck off, the
// cone is lifted at 0.06 m/s, and the run goes on until the flow stops (a kinetic-energy
// criterion). Reduced as the pumping case is (models/dem/cases/reduction.hpp).
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "models/dem/cases/dem_tables.hpp"
#include "models/dem/cases/reduction.hpp"
#include "models/dem/contact/registry.hpp"
#include "models/dem/engine/simulation.hpp"
#include "models/dem/mix/contact_parameters.hpp"
#include "models/dem/mix/excess_paste.hpp"
#include "models/dem/mix/mix_inputs.hpp"
#include "models/dem/mix/packing.hpp"
#include "models/dem/slump/cone.hpp"
#include "models/dem/slump/flow_stop.hpp"
#include "models/dem/slump/measure.hpp"

namespace pumpsim::dem {

// The plate's contact with the concrete. The defaults are the mix's MP-wall and CAP-wall rows of
// data/contact_parameters.csv, as for the cone; the other settings are there to trace the slump's
// difference from the test (docs/dem-slump.md, "Tracing the difference"), one at a time.
struct SlumpPlate {
  // Static friction of MP-plate and CAP-plate x this. 0.5: an assumption (no table of the paper
  // gives the plate's friction): GB/T 50080 moistens the plate, the paper's wall rows (Table 7 and
  // section 3.3) are the calibration's steel; one value tried, with the rest bonds (docs/dem-slump.md).
  double friction_scale = 0.5;
  double surface_energy_scale = 1;  // their surface energy (JKR adhesion to the plate) x this
  // The moistened plate as a lubricating layer: the mix's tribometer interface law (Kaplan:
  // tau0_ll_Pa + mu_ll_Pas / e x slip speed, data/mixes.csv; contact/lubricating_layer.hpp)
  // carried by the particles within e of the plate (engine/wall_layer.hpp, square patches), in place
  // of the plate's Coulomb friction (the normal repulsion, adhesion and rolling resistance stay).
  bool lubricating_layer = false;
  double layer_thickness_m = kDefaultLayerThickness_m;
  double layer_patch_m = kDefaultLayerPatch_m;
};

// The materials of a mix's DEM: phase kPhaseCap (coarse glass, the CAP density of the EPT), phase
// kPhaseMp (fine glass, the MP density), wall material 0 (stainless steel, the cone) and 1 (the
// same steel, the plate, with `plate`'s changes), every shear modulus times `shear_modulus_scale`;
// pair coefficients from the mix's rows of data/contact_parameters.csv.
constexpr int kSlumpConeMaterial = 0, kSlumpPlateMaterial = 1;
MaterialSet mix_material_set(const MixInputs& inputs, const ExcessPasteResult& ept,
                             const MixContactParameters& contact, double shear_modulus_scale,
                             const SlumpPlate& plate = {});

// Hertz-Mindlin with JKR cohesion, viscous damping from e, constant directional torque rolling
// friction: EDEM's model as the paper used it (section 3.4.1).
ContactModel slump_contact_model();

struct SlumpSpec {
  // The data tables the case is built from (the mix's row, materials, grading, contact
  // parameters), read by the caller; make_slump_filling refuses a spec without them.
  std::shared_ptr<const DemTables> tables;
  std::string mix_id = "B1";
  DemReduction reduction;
  SlumpCone cone;                // GB/T 50080: 100 / 200 / 300 mm
  double lift_speed_m_s = 0.06;  // section 2.2.1
  // Filling (assumed, docs/dem-slump.md): particles generated at this solid fraction in the cone
  // continued upwards by `fill_height_factor` (a collar on the rim), settled with the cone fixed,
  // then those with their centre above the rim struck off, as the standard strikes off the top.
  double fill_solid_fraction = 0.55;
  double fill_height_factor = 1.3;
  // A dense fill (the standard rods each of three layers): the fill settles with no friction,
  // rolling resistance or adhesion between particles, and takes the mix's coefficients at the
  // strike-off. Off: it settles with them (a poured fill).
  bool dense_fill = false;
  SlumpPlate plate;
  // Rest bonds (contact/rest_bond.hpp): the particle contacts touching when the cone starts to rise
  // (the fill that has stood in the cone) keep rest_bond_scale x the mix's surface energy until they
  // break; 1: none. 38: an assumption of the reduced model, calibrated once on B1's slump and
  // slump-flow (Table 5) with the plate's friction x 0.5, for every mix (docs/dem-slump.md, "Rest
  // bonds"); no table of the paper gives it.
  double rest_bond_scale = 38;
  FlowStopCriterion settle_stop{0.01, 0.05};
  double settle_min_s = 0.1, settle_max_s = 1.0;
  // The flow has stopped (once the cone has cleared the concrete) when the rms speed stayed below
  // 5 mm/s for 0.1 s.
  FlowStopCriterion flow_stop{0.005, 0.1};
  double max_flow_time_s = 10;  // after the lift starts; the run ends there if it has not stopped
  double plate_half_width_m = 0.75;  // the steel plate, 1500 mm x 1500 mm (GB/T 50080)
  double sample_interval_s = 0.01;    // history
  double snapshot_interval_s = 0.25;  // VTK snapshots (with snapshot_folder)
  std::string snapshot_folder;        // empty: no snapshots
  double rayleigh_safety = 0.2;       // time step = safety x Rayleigh time step of the smallest
  bool progress = true;               // a progress line on stderr every few seconds
};

// The cone's filling before it settles, as run_slump makes it (and `pumpsim export liggghts-slump`
// writes it, so that the deck starts from the same particles): the mix's EPT particles packed at
// spec.fill_solid_fraction (10 % lower per retry, up to three, when a small cone does not pack) in
// the cone continued upwards to fill_height_factor x its height, by spec.reduction.seed.
struct SlumpFilling {
  MixInputs inputs;
  ExcessPasteResult ept;
  MixContactParameters contact;
  std::vector<ParticleClass> classes;
  double fill_height_m = 0;      // the collar's top: cone height x fill_height_factor
  double fill_top_radius_m = 0;  // the cone's radius there
  double solid_fraction = 0;     // reached (lower than asked after a retry)
  Packing packing;
  std::vector<std::string> notes;
};
// Throws UsageError (the largest particle does not pass the top opening, a bad fill factor),
// InfeasibleError (no packing, or the filling would not fit in memory). `before_packing` runs
// once the inputs are checked, before the (possibly long) packing.
SlumpFilling make_slump_filling(const SlumpSpec& spec, const std::function<void()>& before_packing = {});

enum class SlumpStage { Settle = 0, Lift = 1, Flow = 2 };  // Flow: the cone has cleared the concrete

struct SlumpSample {
  double time_s = 0;
  SlumpStage stage = SlumpStage::Settle;
  double cone_lift_m = 0;        // height of the cone's rim above the plate
  double kinetic_energy_J = 0;
  double rms_speed_m_s = 0;
  double top_height_m = 0;       // highest point of the concrete near the axis (measure.hpp)
  double slump_m = 0;            // cone height - highest point (GB/T 50080; 0 before the lift)
  double spread_x_m = 0, spread_y_m = 0;  // diameters along the plate's x and y axes
  double slump_flow_m = 0;       // the standard's mean of two perpendicular diameters
  long off_plate = 0;            // particles beyond the plate's edge
};

struct SlumpResult {
  std::string mix_id;
  DemReduction reduction;
  std::string contact_model;
  SlumpCone cone;
  double fill_solid_fraction = 0;        // of the generated filling (lower than asked after a retry)
  long generated = 0, struck_off = 0, particles = 0, cap_particles = 0, mp_particles = 0;
  double particle_mass_kg = 0;           // after strike-off
  double concrete_density_kg_m3 = 0;     // mass / cone volume (the bulk density the fill reached)
  double mix_density_kg_m3 = 0;          // the concrete's: Table 4's batch mass / absolute volume
  std::int64_t bonded_pairs_at_end = 0;  // rest bonds left when the run ends (spec.rest_bond_scale)
  double fill_height_m = 0;              // highest point of the fill when the lift starts
  // The bulk (measure.hpp heap_bulk: the envelope volume, the core's solid fraction) of the fill
  // when the lift starts and of the heap at the end: the concrete keeps its volume, a packing may
  // compact.
  HeapBulk fill_bulk, heap_bulk;
  double top_height_m = 0;               // highest point at the end
  double slump_m = 0;                    // cone height - final highest point (GB/T 50080)
  SlumpFlow flow;                        // final
  long off_plate = 0, below_plate = 0, carried_by_cone = 0;
  long particles_at_end = 0;
  double mass_at_end_kg = 0;
  double time_step_s = 0;
  std::int64_t steps = 0;
  double settle_end_s = 0, lift_start_s = 0, cone_cleared_s = -1, end_s = 0;
  bool settled = false, flow_stopped = false;
  FlowStages stages;
  double wall_time_s = 0, particle_steps_per_s = 0;
  // Where the time went (wall clock, s): the packing of the filling, the settling with the cone
  // fixed, the lift and flow; and the process's CPU time (all threads) over the whole run.
  double packing_wall_s = 0, settle_wall_s = 0, flow_wall_s = 0, cpu_time_s = 0;
  std::int64_t settle_steps = 0;  // of `steps`
  std::vector<SlumpSample> history;
  HeightProfile fill_profile, final_profile_largest, final_profile_perpendicular;
  int snapshots = 0;
  std::vector<std::string> notes;
};

// Throws UsageError / InputError for bad inputs, InfeasibleError when the filling cannot be made,
// InstabilityError when the run becomes unstable.
SlumpResult run_slump(const SlumpSpec& spec);
class RunControl;
// The same with checkpoints and resume (models/dem/output/checkpoint.hpp): `control` writes them
// between steps and, resuming, gives the saved state in place of the fresh one.
SlumpResult run_slump(const SlumpSpec& spec, RunControl& control);

// The history as CSV (header names carry the unit).
std::string slump_history_csv(const SlumpResult& r);

}  // namespace pumpsim::dem
