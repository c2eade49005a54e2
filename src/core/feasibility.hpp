// Blockage and feasibility checks of a pumping job, each with its rule and its source. The rules
// are those of the Chinese pumping code JGJ/T 10 as they are commonly quoted (the paper prints
// none of them) and one planning margin; each is a labelled assumption where it is held.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "src/core/case.hpp"

namespace pumpsim::feasibility {

struct Check {
  std::string name;     // "aggregate_size", "pump_share", "slump_range"
  bool passed = true;
  std::string message;  // what was found
  std::string rule;     // the rule and its source
};

// The highest point of the circuit above the pump outlet, m (the running sum of the rises).
double pumping_height_m(const Circuit& circuit);

// Largest coarse aggregate against the smallest pipe diameter. JGJ/T 10: d_max / D at most 1:3
// (crushed stone) or 1:2.5 (rounded gravel) for a pumping height below 50 m, 1:4 or 1:3 for 50 to
// 100 m, 1:5 or 1:4 above 100 m.
enum class Aggregate { Crushed, Gravel };
double max_aggregate_ratio(Aggregate aggregate, double pumping_height_m);
Check aggregate_check(const Circuit& circuit, double max_aggregate_m, Aggregate aggregate);

// Pressure against the pump: assumed planning limit 80 % of the pump's maximum (a reserve for
// restarts and partial blockages, the usual practice of pump makers' planning sheets; not a rule
// of the paper or of the code). `p95_Pa` (the band's, if any) is checked too.
inline constexpr double kPumpShareLimit = 0.80;
Check pump_share_check(double total_Pa, std::optional<double> p95_Pa, double pump_max_Pa);

// Slump against the pumping height. JGJ/T 10 (slump at the pump inlet by pumping height): below
// 30 m 100-140 mm, 30-60 m 140-160 mm, 60-100 m 160-180 mm, above 100 m 180-200 mm; and the
// appendix B formula's K1 reaches zero at 300 mm.
struct SlumpRange {
  double min_mm = 0, max_mm = 0;
  std::string height_row;  // "30-60 m"
};
SlumpRange recommended_slump(double pumping_height_m);
Check slump_check(const Circuit& circuit, double slump_m);

}  // namespace pumpsim::feasibility
