#include "src/cli/data_flags.hpp"

#include "src/core/pressure_model.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::cli {

std::map<std::string, std::string> user_table_files(const boost::program_options::variables_map& vm) {
  std::map<std::string, std::string> files;
  if (vm.count("mixes")) files[dem::kMixesTable] = vm["mixes"].as<std::string>();
  if (vm.count("materials")) files[dem::kMaterialsTable] = vm["materials"].as<std::string>();
  return files;
}

DataTables model_tables(const boost::program_options::variables_map& vm, const std::vector<std::string>& models) {
  return read_data_tables(ModelRegistry::global().tables_for(models), user_table_files(vm));
}

std::shared_ptr<const dem::DemTables> dem_tables(const boost::program_options::variables_map& vm) {
  return dem::parse_dem_tables(read_data_tables(dem::dem_table_names(), user_table_files(vm)));
}

}  // namespace pumpsim::cli
