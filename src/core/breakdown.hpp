// What a model returns: per section the loss per metre and the pressure, the total, diagnostics.
#pragma once
#include <string>
#include <vector>

#include "src/core/circuit.hpp"

namespace pumpsim {

struct SectionResult {
  SectionKind kind = SectionKind::Straight;
  std::string label;
  double length_m = 0.0;
  double rise_m = 0.0;
  double friction_Pa = 0.0;  // wall friction along the section
  double bend_Pa = 0.0;      // extra loss of a bend beyond its straight length
  double fitting_Pa = 0.0;   // extra loss of a hose, reducer or valve beyond its straight length
  // The bend or fitting term is a fixed pressure read from a table (JGJ/T 10's 0.1 MPa per 90 deg
  // bend, 0.8 MPa per valve), not a multiple of the pipe's loss per metre: a band built from the
  // model's error per metre of pipe leaves it unscaled (validation/band.hpp).
  bool fixed_extra = false;
  double lift_Pa = 0.0;      // rho g h
  double pressure_Pa = 0.0;  // friction + bend + fitting + lift
  double pressure_loss_Pa_per_m = 0.0;  // pressure / length
  // The straight-pipe friction per metre along the section (friction / length): what a table
  // shows as the section's loss per metre; a bend's or fitting's extra loss is shown in Pa.
  double friction_loss_Pa_per_m() const { return length_m > 0 ? friction_Pa / length_m : 0.0; }
  // Diagnostics (NaN or empty where they do not apply).
  std::string regime;  // "plug", "sheared", "" (no regime)
  double wall_shear_stress_Pa = 0.0;
  double velocity_m_s = 0.0;
  std::vector<std::string> notes;
};

struct PressureBreakdown {
  std::string model;
  std::vector<SectionResult> sections;
  double total_pressure_Pa = 0.0;
  std::vector<std::string> warnings;

  // Recompute each section's pressure and per-metre loss and the total from the components.
  void finalize();
};

// What is physically impossible in a breakdown, or "" when nothing is: a number that is not
// finite, a wall friction, a bend or a fitting loss below zero (a lift may be negative: a pipe going
// down).
std::string impossible_result(const PressureBreakdown& b);

}  // namespace pumpsim
