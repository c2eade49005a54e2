// The contact model: one law of each kind, chosen by keyword ("none" for the optional kinds), and
// the check of combinations done once at set-up (message names both laws). The laws, their
// keywords and summaries are the rows of law_table.hpp; the composer (contact_kernel.hpp) takes the
// chosen enums as template arguments, so the hot loop has no virtual call.
#pragma once
#include <string>
#include <type_traits>
#include <vector>

#include "models/dem/contact/cohesion.hpp"
#include "models/dem/contact/damping.hpp"
#include "models/dem/contact/law_table.hpp"
#include "models/dem/contact/normal.hpp"
#include "models/dem/contact/rolling.hpp"
#include "models/dem/contact/tangential.hpp"

namespace pumpsim::dem {

struct ContactModel {
  NormalLaw normal = NormalLaw::Hertz;
  DampingLaw damping = DampingLaw::Viscous;
  TangentialLaw tangential = TangentialLaw::MindlinHistory;
  RollingLaw rolling = RollingLaw::None;
  CohesionLaw cohesion = CohesionLaw::None;
  std::string describe() const;  // "normal hertz, damping viscous, ..."
};

// Calls f(normal, damping, tangential, rolling, cohesion) with the model's laws as
// std::integral_constant (decltype(normal)::value is the NormalLaw), once per set-up: how a
// kernel compiled for each combination is picked.
template <class F> auto with_laws(const ContactModel& m, const F& f) {
  return with_law(m.normal, [&](auto n) {
    return with_law(m.damping, [&](auto d) {
      return with_law(m.tangential, [&](auto t) {
        return with_law(m.rolling, [&](auto r) { return with_law(m.cohesion, [&](auto c) { return f(n, d, t, r, c); }); });
      });
    });
  });
}

struct LawEntry {
  std::string kind;     // normal, damping, tangential, rolling, cohesion
  std::string keyword;  // hertz, jkr, viscous, mindlin, cdt, epsd, sjkr, none
  std::string summary;  // the equation and its source
};

// Every law, for --help and docs/dem-engine.md (the rows of law_table.hpp, kind by kind).
const std::vector<LawEntry>& contact_law_table();

// Builds a model from keywords (e.g. {"hertz","viscous","mindlin","cdt","sjkr"}); throws
// std::invalid_argument naming the unknown keyword and listing the known ones, or naming both
// laws of an impossible combination (jkr with sjkr).
ContactModel make_contact_model(const std::string& normal, const std::string& damping,
                                const std::string& tangential, const std::string& rolling,
                                const std::string& cohesion);
// The check alone (called by Simulation at set-up too).
void check_contact_model(const ContactModel& model);

}  // namespace pumpsim::dem
