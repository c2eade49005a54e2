#include "models/dem/contact/registry.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace pumpsim::dem {

const std::vector<LawEntry>& contact_law_table() {
  static const std::vector<LawEntry> table = {
      {"normal", "hertz", "F = 4/3 E* sqrt(R*) delta^1.5 (Hertz; Johnson 1985 eq. 4.23)"},
      {"normal", "jkr",
       "F = 4E*a^3/(3R*) - 4 sqrt(pi gamma E*) a^1.5, delta = a^2/R* - sqrt(4 pi gamma a/E*), down to "
       "delta_c (EDEM's JKR)"},
      {"damping", "viscous", "F_d = -2 sqrt(5/6) beta sqrt(S m*) v, beta = ln e/sqrt(ln^2 e + pi^2) (EDEM)"},
      {"damping", "none", "no damping"},
      {"tangential", "mindlin", "S_t = 8 G* a spring with history, Coulomb limit mu N (Mindlin 1949)"},
      {"tangential", "none", "frictionless"},
      {"rolling", "cdt", "M = -mu_r R_r N w/|w| (constant directional torque; Ai et al. 2011 A)"},
      {"rolling", "epsd", "elastic-plastic spring, k_r = 2.25 S_n mu_r^2 R_r^2, |M| <= mu_r R_r N (Ai 2011 C)"},
      {"rolling", "none", "no rolling resistance"},
      {"cohesion", "sjkr", "F = k A, A the intersection-circle area (LIGGGHTS sjkr)"},
      {"cohesion", "none", "no added cohesion"},
  };
  return table;
}

std::string ContactModel::describe() const {
  const char* n = normal == NormalLaw::Hertz ? "hertz" : "jkr";
  const char* d = damping == DampingLaw::Viscous ? "viscous" : "none";
  const char* t = tangential == TangentialLaw::MindlinHistory ? "mindlin" : "none";
  const char* r = rolling == RollingLaw::Cdt ? "cdt" : rolling == RollingLaw::Epsd ? "epsd" : "none";
  const char* c = cohesion == CohesionLaw::Sjkr ? "sjkr" : "none";
  return fmt::format("normal {}, damping {}, tangential {}, rolling {}, cohesion {}", n, d, t, r, c);
}

static std::string known(const std::string& kind) {
  std::string out;
  for (const auto& e : contact_law_table())
    if (e.kind == kind) out += (out.empty() ? "" : ", ") + e.keyword;
  return out;
}

static std::invalid_argument unknown(const std::string& kind, const std::string& word) {
  return std::invalid_argument(
      fmt::format("unknown {} law '{}' (known: {})", kind, word, known(kind)));
}

void check_contact_model(const ContactModel& m) {
  if (m.normal == NormalLaw::Jkr && m.cohesion == CohesionLaw::Sjkr)
    throw std::invalid_argument(
        "normal law 'jkr' already carries adhesion; it cannot be combined with cohesion law 'sjkr' "
        "(choose cohesion none with jkr, or normal hertz with sjkr)");
}

ContactModel make_contact_model(const std::string& normal, const std::string& damping,
                                const std::string& tangential, const std::string& rolling,
                                const std::string& cohesion) {
  ContactModel m;
  if (normal == "hertz") m.normal = NormalLaw::Hertz;
  else if (normal == "jkr") m.normal = NormalLaw::Jkr;
  else throw unknown("normal", normal);
  if (damping == "viscous") m.damping = DampingLaw::Viscous;
  else if (damping == "none") m.damping = DampingLaw::None;
  else throw unknown("damping", damping);
  if (tangential == "mindlin") m.tangential = TangentialLaw::MindlinHistory;
  else if (tangential == "none") m.tangential = TangentialLaw::None;
  else throw unknown("tangential", tangential);
  if (rolling == "cdt") m.rolling = RollingLaw::Cdt;
  else if (rolling == "epsd") m.rolling = RollingLaw::Epsd;
  else if (rolling == "none") m.rolling = RollingLaw::None;
  else throw unknown("rolling", rolling);
  if (cohesion == "sjkr") m.cohesion = CohesionLaw::Sjkr;
  else if (cohesion == "none") m.cohesion = CohesionLaw::None;
  else throw unknown("cohesion", cohesion);
  check_contact_model(m);
  return m;
}

}  // namespace pumpsim::dem
