// Pipe sections and circuits (a pipeline is an ordered list of sections).
#pragma once
#include <string>
#include <vector>

namespace pumpsim {

// Straight pipe, a bend, and three fittings whose extra loss follows a rule of circuit_terms.hpp:
// a rubber end hose, a reducer (taper) from diameter_in_m down to diameter_m, a valve.
enum class SectionKind { Straight, Bend, Hose, Reducer, Valve };

struct PipeSection {
  SectionKind kind = SectionKind::Straight;
  double length_m = 0.0;       // centreline length (a bend: radius * angle)
  double bend_angle_rad = 0.0; // bends only
  double bend_radius_m = 0.0;  // bends only, centreline radius
  double rise_m = 0.0;         // height gained from inlet to outlet (negative: going down)
  double diameter_m = 0.0;     // inner diameter (a reducer: at its outlet, the smaller end)
  double diameter_in_m = 0.0;  // reducers only: inner diameter at the inlet (the larger end)
  std::string label;           // "horizontal", "vertical bend", ...

  bool is_bend() const { return kind == SectionKind::Bend; }
  bool is_fitting() const {
    return kind == SectionKind::Hose || kind == SectionKind::Reducer || kind == SectionKind::Valve;
  }
  double radius_m() const { return 0.5 * diameter_m; }
};

struct Circuit {
  std::string id;
  std::vector<PipeSection> sections;

  double total_length_m() const;
  double total_rise_m() const;
  static Circuit single_straight(double diameter_m, double length_m, double rise_m = 0.0,
                                 std::string label = "straight");
};

const char* to_string(SectionKind kind);  // "straight", "bend", "hose", "reducer", "valve"

// The circuit's main diameter: the one holding the greatest length of pipe (the first of equal ones).
double main_diameter_m(const Circuit& circuit);

}  // namespace pumpsim
