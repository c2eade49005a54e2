// What the pump case and its LIGGGHTS export share: the mix turned into particles, the plug
// generated in the horizontal pipe in front of the piston, the contact coefficients by pair.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "models/dem/cases/reduction.hpp"
#include "models/dem/mix/contact_parameters.hpp"
#include "models/dem/mix/excess_paste.hpp"
#include "models/dem/mix/particles.hpp"
#include "models/dem/pump/pipe_path.hpp"
#include "models/dem/pump/plug.hpp"

namespace pumpsim::dem {

struct PumpSetupSpec {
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
};

struct PumpSetup {
  PumpSetupSpec spec;
  PipePath path;
  ExcessPasteResult ept;
  std::vector<ParticleClass> classes;
  Plug plug;  // positions in the pipe frame (x along the horizontal pipe, piston face at x = start)
  MixContactParameters contacts;
  // Time the plug's front reaches the bend and the tail leaves it, from the geometry (the
  // paper's 4.27 s and 7.08 s for the full case at 0.53 m/s).
  double front_at_bend_s = 0, tail_leaves_bend_s = 0;
};

// Checks the request (plug inside the horizontal pipe, Gu et al.'s ratio > 11.5) and builds the
// plug. Throws InfeasibleError / UsageError with what to change.
PumpSetup make_pump_setup(const PumpSetupSpec& spec);

}  // namespace pumpsim::dem
