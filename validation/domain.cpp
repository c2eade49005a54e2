#include "validation/domain.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <optional>

#include "src/core/units.hpp"

namespace pumpsim {

namespace {

void widen(Domain& d, const std::string& name, const std::string& unit, std::optional<double> value) {
  if (!value || !std::isfinite(*value)) return;
  auto it = d.find(name);
  if (it == d.end()) {
    d[name] = {*value, *value, unit};
  } else {
    it->second.min = std::min(it->second.min, *value);
    it->second.max = std::max(it->second.max, *value);
  }
}

bool outside(const InputRange& r, double v) {
  const double tol = 1e-9 * std::max({std::abs(r.min), std::abs(r.max), 1e-300});
  return v < r.min - tol || v > r.max + tol;
}

std::string format_value(double v) { return fmt::format("{:.4g}", v); }

}  // namespace

Domain fitted_domain(const std::vector<MeasuredCase>& rows) {
  Domain d;
  for (const auto& r : rows) {
    widen(d, "tau0_Pa", "Pa", r.rheology.tau0_Pa);
    widen(d, "mu_Pas", "Pa.s", r.rheology.mu_Pas);
    widen(d, "tau0_ll_Pa", "Pa", r.rheology.tau0_ll_Pa);
    widen(d, "mu_ll_Pas", "Pa.s", r.rheology.mu_ll_Pas);
    if (r.slump_m) widen(d, "slump_mm", "mm", units::m_to_mm(*r.slump_m));
    widen(d, "diameter_mm", "mm", units::m_to_mm(r.diameter_m));
    widen(d, "flow_m3h", "m3/h", units::m3s_to_m3h(r.flow_m3_s));
    widen(d, "velocity_m_s", "m/s", r.mean_velocity_m_s());
  }
  return d;
}

std::vector<DomainViolation> domain_violations(const Domain& domain, const Case& c) {
  std::vector<DomainViolation> out;
  const auto check = [&](const std::string& name, std::optional<double> value, const std::string& where) {
    const auto it = domain.find(name);
    if (it == domain.end() || !value || !std::isfinite(*value) || !outside(it->second, *value)) return;
    DomainViolation v;
    v.input = name;
    v.value = *value;
    v.range = it->second;
    v.message = fmt::format("{} = {} {}{} is outside the range the corrected model was fitted on, {} to {} {}",
                            name, format_value(*value), it->second.unit, where, format_value(it->second.min),
                            format_value(it->second.max), it->second.unit);
    out.push_back(v);
  };
  const auto& r = c.concrete.rheology;
  check("tau0_Pa", r.tau0_Pa, "");
  check("mu_Pas", r.mu_Pas, "");
  check("tau0_ll_Pa", r.tau0_ll_Pa, "");
  check("mu_ll_Pas", r.mu_ll_Pas, "");
  if (c.concrete.slump_m) check("slump_mm", units::m_to_mm(*c.concrete.slump_m), "");
  check("flow_m3h", units::m3s_to_m3h(c.operating.flow_m3_s), "");
  // Diameter and velocity: the section farthest outside, each reported once.
  const auto farthest = [&](const std::string& name, auto value_of) {
    const auto it = domain.find(name);
    if (it == domain.end()) return;
    std::optional<double> worst;
    std::string label;
    double worst_distance = 0;
    for (const auto& s : c.circuit.sections) {
      const double v = value_of(s);
      if (!outside(it->second, v)) continue;
      const double distance = v < it->second.min ? it->second.min - v : v - it->second.max;
      if (!worst || distance > worst_distance) {
        worst = v;
        worst_distance = distance;
        label = s.label;
      }
    }
    if (worst) check(name, worst, c.circuit.sections.size() > 1 ? fmt::format(" (section '{}')", label) : "");
  };
  farthest("diameter_mm", [](const PipeSection& s) { return units::m_to_mm(s.diameter_m); });
  farthest("velocity_m_s", [&](const PipeSection& s) {
    return c.operating.flow_m3_s / (units::pi * s.radius_m() * s.radius_m());
  });
  return out;
}

}  // namespace pumpsim
