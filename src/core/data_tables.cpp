#include "src/core/data_tables.hpp"

#include <stdexcept>

namespace pumpsim {

const DataTable& DataTables::at(const std::string& name) const {
  const auto it = tables_.find(name);
  if (it == tables_.end())
    throw std::invalid_argument("the data table '" + name + "' was not given to the model that needs it");
  return it->second;
}

std::vector<std::string> DataTables::names() const {
  std::vector<std::string> out;
  for (const auto& entry : tables_) out.push_back(entry.first);
  return out;
}

}  // namespace pumpsim
