#include "src/core/circuit.hpp"

namespace pumpsim {

double Circuit::total_length_m() const {
  double sum = 0;
  for (const auto& s : sections) sum += s.length_m;
  return sum;
}

double Circuit::total_rise_m() const {
  double sum = 0;
  for (const auto& s : sections) sum += s.rise_m;
  return sum;
}

Circuit Circuit::single_straight(double diameter_m, double length_m, double rise_m,
                                 std::string label) {
  PipeSection s;
  s.kind = SectionKind::Straight;
  s.length_m = length_m;
  s.rise_m = rise_m;
  s.diameter_m = diameter_m;
  s.label = std::move(label);
  return Circuit{"single", {s}};
}

const char* to_string(SectionKind kind) { return kind == SectionKind::Bend ? "bend" : "straight"; }

}  // namespace pumpsim
