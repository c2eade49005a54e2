// The terms of a circuit beyond straight-pipe friction, shared by every model's circuit
// prediction (FrictionModel): the extra loss of a bend, and the lift of a rising section.
#pragma once
#include <string>

#include "src/core/units.hpp"

namespace pumpsim::circuit_terms {

enum class BendMethod {
  ConversionTable,   // JGJ/T 10 conversion table: 0.10 MPa per 90 deg bend, scaled by the angle
  EquivalentLength,  // the bend counts as an equivalent length of horizontal straight pipe
};
const char* to_string(BendMethod method);

// JGJ/T 10 conversion table (shared notes): 0.10 MPa per 90 deg bend (0.05 MPa per 45 deg), taken
// linear in the angle: extra pressure of a bend, Pa.
inline constexpr double kTableLossPer90DegBend_Pa = 0.10e6;
inline double bend_loss_conversion_table_Pa(double bend_angle_rad) {
  return kTableLossPer90DegBend_Pa * bend_angle_rad / (0.5 * units::pi);
}

// Equivalent horizontal length of a 90 deg bend (assumed: the conversion table of JGJ/T 10-95 as it
// is commonly quoted, not printed in the paper): 12 m for a bend radius of 0.5 m, 9 m for 1.0 m.
// Linear in the radius between those rows, held at the nearer row outside them, and linear in
// the angle (a 180 deg bend counts twice).
inline constexpr double kEquivalentLengthR05_m = 12.0;
inline constexpr double kEquivalentLengthR10_m = 9.0;
double bend_equivalent_length_m(double bend_angle_rad, double bend_radius_m);

// Fittings. Each rule is a labelled assumption taken from the conversion tables of JGJ/T 10 as
// they are commonly quoted (the paper prints neither table; /work/shared notes list the pressure
// table). Where the code gives an equivalent horizontal length, that length is used, so that the
// fitting's loss scales with the concrete and the model like the pipe's; where it gives only a
// pressure, that pressure is used.
//
// Rubber end hose: the code's table of horizontal conversion lengths counts a 5 to 8 m rubber hose
// as 20 m of horizontal pipe. Assumed: 20 m for 5-8 m, in proportion below 5 m (4 L) and above
// 8 m (2.5 L), the two ends of the code's row; the hose at its own diameter. (The code's pressure
// table gives 0.20 MPa per 3.5 m hose instead, a fixed figure that ignores the concrete.)
inline constexpr double kHoseEquivalentLength_m = 20.0;
inline constexpr double kHoseShortest_m = 5.0, kHoseLongest_m = 8.0;
double hose_equivalent_length_m(double hose_length_m);

// Reducer (taper pipe): the code's conversion table gives 4 m for 175 -> 150 mm, 8 m for 150 ->
// 125 mm and 16 m for 125 -> 100 mm of horizontal pipe (per piece). The one smooth law through the
// three rows, the loss per mm of taper doubling every 25 mm narrower, is
//   L_eq = 32 m x [2^((100 - d_out)/25) - 2^((100 - d_in)/25)], diameters in mm;
// it gives the table's rows exactly and any other pair by the same law (assumed). The equivalent
// length is of pipe at the outlet (smaller) diameter (assumed: the code does not say which).
double reducer_equivalent_length_m(double inlet_diameter_m, double outlet_diameter_m);

// Valve: the code's pressure table gives 0.80 MPa per shut-off valve, fixed (no equivalent length).
inline constexpr double kValveLoss_Pa = 0.80e6;

// Hydrostatic lift of a section rising by rise_m: rho g h, Pa (negative going down).
inline double lift_pressure_Pa(double density_kg_m3, double rise_m) {
  return density_kg_m3 * units::gravity_m_s2 * rise_m;
}

// Density used for the lift when neither the case nor the model options give one (assumed:
// typical normal-weight fresh concrete; the paper's glass-aggregate mixes weigh 2.6-2.8 t/m3 by
// their Table 4 proportions). A prediction that uses it says so in its warnings.
inline constexpr double kAssumedDensity_kg_m3 = 2400.0;

}  // namespace pumpsim::circuit_terms
