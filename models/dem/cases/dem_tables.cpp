#include "models/dem/cases/dem_tables.hpp"

#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::dem {

const std::vector<std::string>& dem_table_names() {
  static const std::vector<std::string> names = {kMixesTable, kMaterialsTable, kCoarseGradingTable,
                                                 kContactParametersTable, kDemPipeTable};
  return names;
}

MixContactParameters DemTables::contacts(const std::string& mix_id) const {
  return load_contact_parameters_from_text(contacts_table.text, contacts_table.file, mix_id);
}

MixInputs DemTables::mix_inputs(const std::string& mix_id) const {
  return make_mix_inputs(find_mix(mixes, mix_id), materials, materials_table.file, coarse_grading);
}

const Material& DemTables::elastic_material_row(const std::string& name, const std::string& purpose) const {
  const auto it = materials.find(name);
  if (it == materials.end())
    throw InputError(materials_table.file, 0, 0, fmt::format("expected a row '{}' ({})", name, purpose));
  if (!it->second.shear_modulus_Pa || !it->second.poisson_ratio)
    throw InputError(materials_table.file, 0, 0,
                     fmt::format("expected the shear modulus and Poisson's ratio of '{}' ({})", name, purpose));
  return it->second;
}

std::shared_ptr<const DemTables> parse_dem_tables(const DataTables& tables) {
  auto t = std::make_shared<DemTables>();
  t->mixes_table = tables.at(kMixesTable);
  t->materials_table = tables.at(kMaterialsTable);
  t->grading_table = tables.at(kCoarseGradingTable);
  t->contacts_table = tables.at(kContactParametersTable);
  t->pipe_table = tables.at(kDemPipeTable);
  t->mixes = load_mixes_from_text(t->mixes_table.text, t->mixes_table.file);
  t->materials = load_materials_from_text(t->materials_table.text, t->materials_table.file);
  t->coarse_grading = load_grading_from_text(t->grading_table.text, t->grading_table.file);
  t->pipe = pipe_path_from_circuit(load_circuit_from_text(t->pipe_table.text, t->pipe_table.file), t->pipe_table.file);
  return t;
}

}  // namespace pumpsim::dem
