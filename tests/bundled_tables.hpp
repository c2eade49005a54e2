// The bundled data tables (data/), read once per test executable, for tests that build models and
// DEM cases themselves (the CLI reads them from its flags: src/cli/data_flags.hpp).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "models/dem/cases/dem_tables.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::testing {

inline const std::shared_ptr<const dem::DemTables>& bundled_dem_tables() {
  static const std::shared_ptr<const dem::DemTables> tables =
      dem::parse_dem_tables(read_data_tables(dem::dem_table_names()));
  return tables;
}

// The bundled texts of the DEM's tables, unparsed (what DemPressureModel::make takes).
inline DataTables bundled_dem_data() { return read_data_tables(dem::dem_table_names()); }

}  // namespace pumpsim::testing
