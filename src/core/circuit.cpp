#include "src/core/circuit.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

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

const char* to_string(SectionKind kind) {
  switch (kind) {
    case SectionKind::Bend: return "bend";
    case SectionKind::Hose: return "hose";
    case SectionKind::Reducer: return "reducer";
    case SectionKind::Valve: return "valve";
    case SectionKind::Straight: break;
  }
  return "straight";
}

double main_diameter_m(const Circuit& circuit) {
  std::vector<std::pair<double, double>> by_diameter;  // diameter, length, in order of appearance
  for (const auto& s : circuit.sections) {
    auto it = std::find_if(by_diameter.begin(), by_diameter.end(),
                           [&](const auto& d) { return std::abs(d.first - s.diameter_m) < 1e-9; });
    if (it == by_diameter.end())
      by_diameter.emplace_back(s.diameter_m, s.length_m);
    else
      it->second += s.length_m;
  }
  double best = 0, best_length = -1;
  for (const auto& [d, length] : by_diameter)
    if (length > best_length) {
      best = d;
      best_length = length;
    }
  return best;
}

}  // namespace pumpsim
