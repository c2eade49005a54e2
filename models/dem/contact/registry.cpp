#include "models/dem/contact/registry.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace pumpsim::dem {

const std::vector<LawEntry>& contact_law_table() {
  static const std::vector<LawEntry> table = [] {
    std::vector<LawEntry> rows;
#define PUMPSIM_LAW_ENTRIES(Type, field, ROWS)                                        \
  for (std::size_t k = 0; k < LawRows<Type>::size; ++k)                              \
    rows.push_back({LawRows<Type>::kind, LawRows<Type>::keyword[k], LawRows<Type>::summary[k]});
    PUMPSIM_LAW_KINDS(PUMPSIM_LAW_ENTRIES)
#undef PUMPSIM_LAW_ENTRIES
    return rows;
  }();
  return table;
}

std::string ContactModel::describe() const {
  std::string out;
#define PUMPSIM_LAW_DESCRIBE(Type, field, ROWS) \
  out += fmt::format("{}{} {}", out.empty() ? "" : ", ", LawRows<Type>::kind, law_keyword(field));
  PUMPSIM_LAW_KINDS(PUMPSIM_LAW_DESCRIBE)
#undef PUMPSIM_LAW_DESCRIBE
  return out;
}

namespace {

// The law of a kind named by its keyword; throws naming the unknown keyword and the known ones.
template <class Law> Law parse_law(const std::string& word) {
  using Rows = LawRows<Law>;
  std::string known;
  for (std::size_t k = 0; k < Rows::size; ++k) {
    if (word == Rows::keyword[k]) return Rows::value[k];
    known += (known.empty() ? "" : ", ") + std::string(Rows::keyword[k]);
  }
  throw std::invalid_argument(fmt::format("unknown {} law '{}' (known: {})", Rows::kind, word, known));
}

}  // namespace

void check_contact_model(const ContactModel& m) {
  if (!laws_compatible(m.normal, m.cohesion))
    throw std::invalid_argument(fmt::format(
        "normal law '{}' already carries adhesion; it cannot be combined with cohesion law '{}' "
        "(choose cohesion none with jkr, or normal hertz with sjkr)",
        law_keyword(m.normal), law_keyword(m.cohesion)));
}

ContactModel make_contact_model(const std::string& normal, const std::string& damping,
                                const std::string& tangential, const std::string& rolling,
                                const std::string& cohesion) {
  ContactModel m;
  m.normal = parse_law<NormalLaw>(normal);
  m.damping = parse_law<DampingLaw>(damping);
  m.tangential = parse_law<TangentialLaw>(tangential);
  m.rolling = parse_law<RollingLaw>(rolling);
  m.cohesion = parse_law<CohesionLaw>(cohesion);
  check_contact_model(m);
  return m;
}

}  // namespace pumpsim::dem
