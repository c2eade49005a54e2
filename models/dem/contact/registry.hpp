// The contact-model registry: a keyword per law, "none" for the optional kinds, and the check of
// combinations done once at set-up (message names both laws). The composer (pair_kernel.hpp)
// takes the chosen enums as template arguments, so the hot loop has no virtual call.
#pragma once
#include <string>
#include <vector>

#include "models/dem/contact/cohesion.hpp"
#include "models/dem/contact/damping.hpp"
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

struct LawEntry {
  std::string kind;     // normal, damping, tangential, rolling, cohesion
  std::string keyword;  // hertz, jkr, viscous, mindlin, cdt, epsd, sjkr, none
  std::string summary;  // the equation and its source
};

// Every law, for --help and docs/dem-engine.md.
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
