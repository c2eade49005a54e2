#include "models/dem/mix/contact_parameters.hpp"

#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "src/io/csv.hpp"

namespace pumpsim::dem {

const char* to_string(PairType p) {
  switch (p) {
    case PairType::MpMp: return "MP-MP";
    case PairType::MpCap: return "MP-CAP";
    case PairType::CapCap: return "CAP-CAP";
    case PairType::MpWall: return "MP-wall";
    case PairType::CapWall: return "CAP-wall";
  }
  return "?";
}

namespace {

MixContactParameters contact_parameters_from_table(CsvTable table, const std::string& mix_id) {
  const std::string path = table.file;
  TableSchema schema;
  schema.what = "contact parameter table";
  schema.key_columns = {"mix_id", "pair"};
  std::vector<std::string> pair_names;
  for (PairType p : kPairTypes) pair_names.emplace_back(to_string(p));
  schema.columns = {
      text_column("mix_id"), choice_column("pair", std::move(pair_names)),
      number_column("restitution", "coefficient of restitution, in (0, 1]", 0, true, 1),
      number_column("static_friction", "static friction coefficient, >= 0", 0, false, 10),
      number_column("rolling_friction", "rolling friction coefficient, >= 0", 0, false, 10),
      number_column("surface_energy_J_m2", "JKR surface energy, J/m2, >= 0", 0, false, 1e3),
      text_column("source"),
  };
  const CheckedTable t = check_table(std::move(table), schema);
  MixContactParameters out;
  out.mix_id = mix_id;
  std::array<bool, 5> seen{};
  for (const auto& row : t.rows()) {
    if (t.text(row, "mix_id") != mix_id) continue;
    const std::string name = t.text(row, "pair");
    for (PairType p : kPairTypes) {
      if (name != to_string(p)) continue;
      InteractionCoefficients& c = out[p];
      c.restitution = t.required_number(row, "restitution");
      c.static_friction = t.required_number(row, "static_friction");
      c.rolling_friction = t.required_number(row, "rolling_friction");
      c.surface_energy_J_m2 = t.required_number(row, "surface_energy_J_m2");
      seen[static_cast<int>(p)] = true;
    }
  }
  bool any = false;
  for (bool s : seen) any = any || s;
  if (!any) throw UsageError(fmt::format("mix '{}' has no rows in {}", mix_id, path));
  for (PairType p : kPairTypes)
    if (!seen[static_cast<int>(p)])
      throw InputError(path, 0, 0,
                       fmt::format("mix '{}' has no row for pair '{}'; expected one row per pair "
                                   "(MP-MP, MP-CAP, CAP-CAP, MP-wall, CAP-wall)",
                                   mix_id, to_string(p)));
  return out;
}

}  // namespace

MixContactParameters load_contact_parameters(const std::string& path, const std::string& mix_id) {
  return contact_parameters_from_table(read_csv(path), mix_id);
}

MixContactParameters load_contact_parameters_from_text(std::string_view text, const std::string& name,
                                                       const std::string& mix_id) {
  return contact_parameters_from_table(parse_csv(text, name), mix_id);
}

}  // namespace pumpsim::dem
