#include "src/core/feasibility.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "src/core/units.hpp"

namespace pumpsim::feasibility {

double pumping_height_m(const Circuit& circuit) {
  double height = 0, highest = 0;
  for (const auto& s : circuit.sections) {
    height += s.rise_m;
    highest = std::max(highest, height);
  }
  return highest;
}

double max_aggregate_ratio(Aggregate aggregate, double h) {
  if (aggregate == Aggregate::Crushed) return h < 50 ? 1 / 3.0 : h <= 100 ? 1 / 4.0 : 1 / 5.0;
  return h < 50 ? 1 / 2.5 : h <= 100 ? 1 / 3.0 : 1 / 4.0;
}

Check aggregate_check(const Circuit& circuit, double max_aggregate_m, Aggregate aggregate) {
  double smallest = 0;
  for (const auto& s : circuit.sections)
    if (smallest == 0 || s.diameter_m < smallest) smallest = s.diameter_m;
  const double h = pumping_height_m(circuit);
  const double limit = max_aggregate_ratio(aggregate, h);
  Check c;
  c.name = "aggregate_size";
  c.passed = max_aggregate_m <= limit * smallest * (1 + 1e-12);
  c.message = fmt::format("largest aggregate {:.0f} mm in a {:.0f} mm pipe: 1:{:.2f} ({} the limit 1:{:.1f} for {} "
                          "at a pumping height of {:.0f} m{})",
                          units::m_to_mm(max_aggregate_m), units::m_to_mm(smallest), smallest / max_aggregate_m,
                          c.passed ? "within" : "beyond", 1 / limit,
                          aggregate == Aggregate::Crushed ? "crushed stone" : "rounded gravel", h,
                          c.passed ? "" : ": risk of blockage");
  c.rule = "JGJ/T 10: largest coarse aggregate to pipe diameter at most 1:3 / 1:4 / 1:5 (crushed stone) or "
           "1:2.5 / 1:3 / 1:4 (gravel) for pumping heights below 50 m / 50-100 m / above 100 m (as commonly quoted)";
  return c;
}

Check pump_share_check(double total_Pa, std::optional<double> p95_Pa, double pump_max_Pa) {
  Check c;
  c.name = "pump_share";
  const double share = total_Pa / pump_max_Pa;
  c.passed = share <= kPumpShareLimit && (!p95_Pa || *p95_Pa / pump_max_Pa <= kPumpShareLimit);
  c.message = fmt::format("the pipeline needs {:.0f} % of the pump's {:.1f} MPa", 100 * share, units::pa_to_mpa(pump_max_Pa));
  if (p95_Pa) c.message += fmt::format(" ({:.0f} % at the band's P95)", 100 * *p95_Pa / pump_max_Pa);
  c.message += c.passed ? fmt::format(": within the {:.0f} % planning limit", 100 * kPumpShareLimit)
                        : fmt::format(": above the {:.0f} % planning limit{}", 100 * kPumpShareLimit,
                                      share > 1 ? "; the pump cannot push it" : "");
  c.rule = "assumed planning limit: at most 80 % of the pump's maximum pressure, a reserve for restarts and partial "
           "blockages (pump makers' planning practice; not a rule of the paper or of JGJ/T 10)";
  return c;
}

SlumpRange recommended_slump(double h) {
  if (h < 30) return {100, 140, "below 30 m"};
  if (h < 60) return {140, 160, "30-60 m"};
  if (h < 100) return {160, 180, "60-100 m"};
  return {180, 200, "above 100 m"};
}

Check slump_check(const Circuit& circuit, double slump_m) {
  const double h = pumping_height_m(circuit);
  const SlumpRange r = recommended_slump(h);
  const double s = units::m_to_mm(slump_m);
  Check c;
  c.name = "slump_range";
  c.passed = s >= r.min_mm && s <= r.max_mm;
  c.message = fmt::format("slump {:.0f} mm for a pumping height of {:.0f} m: the code's range for {} is {:.0f}-{:.0f} mm{}",
                          s, h, r.height_row, r.min_mm, r.max_mm,
                          c.passed ? ""
                          : s < 100 ? " (below 100 mm the code does not count the concrete as pumpable)"
                          : s < r.min_mm ? " (too stiff for this height: higher pressure, risk of blockage)"
                                         : " (wetter than the code asks: risk of segregation and bleeding under pressure)");
  c.rule = "JGJ/T 10: slump at the pump inlet 100-140 / 140-160 / 160-180 / 180-200 mm for pumping heights below "
           "30 / 30-60 / 60-100 / above 100 m (as commonly quoted)";
  return c;
}

}  // namespace pumpsim::feasibility
