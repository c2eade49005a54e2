// What the pump case and its LIGGGHTS export share: the mix turned into particles, the plug
// generated in the horizontal pipe in front of the piston, the contact coefficients by pair.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/dem/cases/dem_tables.hpp"
#include "models/dem/cases/reduction.hpp"
#include "models/dem/contact/lubricating_layer.hpp"
#include "src/core/mix.hpp"
#include "models/dem/mix/contact_parameters.hpp"
#include "models/dem/mix/excess_paste.hpp"
#include "models/dem/mix/particle_classes.hpp"
#include "models/dem/pump/pipe_path.hpp"
#include "models/dem/pump/plug.hpp"

namespace pumpsim::dem {

// c of the loop's second effect, fitted ONCE to the 18 rows of the pumping test (data/
// pumping_test.csv) from the DEM's own response, measured (`scripts/dem_loop.py --fit` over two
// batches of the 18 rows, at c = 0 and c = 24.7, the secant between them: 33.70 (33.66 with
// the plug in the packing's order), rounded; leaving one mix out the refitted c lies in 33.4-34.1
// and the error is 3.59 %; docs/dem-pump.md): an
// assumption of pumpsim fitted to the test, not a table value of the paper. The residual it closes
// is rate-independent and scales with the bulk's yield stress.
constexpr double kDemBulkYieldFactor = 33.7;

// The pipe wall's law (models/dem/engine/wall_layer.hpp; docs/dem-pump.md): off, Coulomb
// friction at the wall (the paper's); on, the lubricating layer of the mix's tribometer values
// (data/mixes.csv tau0_ll_Pa, mu_ll_Pas) in a band of thickness e replaces it, the normal
// repulsion and adhesion kept. The piston keeps Coulomb friction either way.
struct PipeLayerSpec {
  bool enabled = false;
  double thickness_m = kDefaultLayerThickness_m;  // e, the same 3 mm as `kaplan` (an assumption there)
  double patch_m = kDefaultLayerPatch_m;          // wall patch (an assumption: lubricating_layer.hpp)
  double regularisation_speed_m_s = kDefaultLayerRegularisationSpeed_m_s;
  // Coarse aggregate reaching through the layer keeps Coulomb friction where it touches the wall
  // (gap below reach_through_gap_fraction x e); off: the layer replaces it for both classes.
  bool cap_reach_through = false;
  double reach_through_gap_fraction = 0;
  // The closed loop's second effect on the DEM (docs/dem-pump.md, "Closing the loop on the DEM"):
  // a wall stress c x tau0 of the bulk added to the layer's yield stress (the `yield_wall_stress`
  // effect `pumpsim diagnose` finds for eq. 13); 0: the layer alone.
  double bulk_yield_factor = kDemBulkYieldFactor;
  // The layer's force at each particle's centre with the centre's velocity, no torque (the
  // exported LIGGGHTS deck's approximation, for comparing the two codes); off: at the point
  // nearest the wall with that point's velocity (the particles roll on the layer).
  bool at_centre = false;
};
// The layer law of one particle class for a mix's rheology (eta = mu_LL / e; c tau0 added).
LubricatingLayerLaw pipe_layer_law(const PipeLayerSpec& spec, const Rheology& rheology, bool coarse_aggregate);

struct PumpSetupSpec {
  // The data tables the case is built from (the mix's row, materials, grading, contact parameters,
  // the pipe), read by the caller; make_pump_setup refuses a spec without them.
  std::shared_ptr<const DemTables> tables;
  std::string mix_id = "B1";
  double piston_speed_m_s = 0.53;
  DemReduction reduction;                 // MP diameter, modulus scale, seed, threads
  double plug_length_m = 0.935;           // section 3.4.2
  double piston_start_m = 0.0;            // piston face's arc length at t = 0 (0: the pipe inlet)
  double solid_fraction = kDefaultPlugSolidFraction;
  std::optional<double> zeta;             // default: Desmond-Weeks of the Table 2 grading
  // Factor on the MP-wall and CAP-wall surface energies of data/contact_parameters.csv (1: the
  // table's; 0: no adhesion at the wall), for the sensitivity to wall adhesion (docs/dem-pump.md).
  double wall_surface_energy_scale = 1.0;
  PipeLayerSpec layer;  // the pipe wall's law (above)
};

struct PumpSetup {
  PumpSetupSpec spec;
  PipePath path;
  ExcessPasteResult ept;
  std::vector<ParticleClass> classes;
  Plug plug;  // positions in the pipe frame (x along the horizontal pipe, piston face at x = start)
  MixContactParameters contacts;
  Rheology rheology;  // the mix's (Table 6): the layer's constants
  // Time the plug's front reaches the bend and the tail leaves it, from the geometry (the
  // paper's 4.27 s and 7.08 s for the full case at 0.53 m/s).
  double front_at_bend_s = 0, tail_leaves_bend_s = 0;
};

// Checks the request (plug inside the horizontal pipe, Gu et al.'s ratio > 11.5) and builds the
// plug. Throws InfeasibleError / UsageError with what to change.
PumpSetup make_pump_setup(const PumpSetupSpec& spec);

}  // namespace pumpsim::dem
