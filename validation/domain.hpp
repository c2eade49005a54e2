// The domain of a fitted model: the range of every input over the rows it was fitted on, and
// the inputs of a case that fall outside it. A corrected model (corrected_model.json) records its
// domain; every prediction outside it warns, naming the input and the range.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "src/core/case.hpp"

namespace pumpsim {

struct InputRange {
  double min = 0, max = 0;
  std::string unit;
};

// Input name (as the data's column: tau0_Pa, mu_Pas, tau0_ll_Pa, mu_ll_Pas, slump_mm, diameter_mm,
// flow_m3h, velocity_m_s) -> range.
using Domain = std::map<std::string, InputRange>;

// The range of every input over the measured rows (inputs a row does not hold are left out of it).
Domain fitted_domain(const std::vector<MeasuredCase>& rows);

struct DomainViolation {
  std::string input;  // "tau0_Pa"
  double value = 0;   // the case's value (for diameter and velocity: the section farthest out)
  InputRange range;
  std::string message;  // "tau0_Pa = 600 Pa is outside the fitted range 19 to 38 Pa"
};

// Every input of the case outside the domain: the rheology, the slump, and the diameter and mean
// velocity of every section (a circuit of several diameters is checked section by section). An
// input the case does not hold is skipped. A relative tolerance of 1e-9 keeps the ends inside.
std::vector<DomainViolation> domain_violations(const Domain& domain, const Case& c);

}  // namespace pumpsim
