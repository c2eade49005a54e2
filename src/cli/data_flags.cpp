#include "src/cli/data_flags.hpp"

#include "src/core/pressure_model.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::cli {

namespace po = boost::program_options;

void add_contact_table_option(po::options_description& options) {
  options.add_options()("contact-parameters", po::value<std::string>()->value_name("FILE"),
                        "contact parameter table of the DEM, one row per mix and pair (default: the bundled "
                        "data/contact_parameters.csv; data/README.md)");
}

void add_dem_table_options(po::options_description& options, bool contacts) {
  options.add_options()("mixes", po::value<std::string>()->value_name("FILE"),
                        "mix table (default: the bundled data/mixes.csv)")(
      "materials", po::value<std::string>()->value_name("FILE"),
      "material table: densities and the moduli of the DEM's glass and steel (default: the bundled "
      "data/materials.csv)");
  if (contacts) add_contact_table_option(options);
}

std::map<std::string, std::string> user_table_files(const po::variables_map& vm) {
  std::map<std::string, std::string> files;
  if (vm.count("mixes")) files[dem::kMixesTable] = vm["mixes"].as<std::string>();
  if (vm.count("materials")) files[dem::kMaterialsTable] = vm["materials"].as<std::string>();
  if (vm.count("contact-parameters")) files[dem::kContactParametersTable] = vm["contact-parameters"].as<std::string>();
  return files;
}

DataTables model_tables(const boost::program_options::variables_map& vm, const std::vector<std::string>& models) {
  return read_data_tables(ModelRegistry::global().tables_for(models), user_table_files(vm));
}

std::shared_ptr<const dem::DemTables> dem_tables(const boost::program_options::variables_map& vm) {
  return dem::parse_dem_tables(read_data_tables(dem::dem_table_names(), user_table_files(vm)));
}

}  // namespace pumpsim::cli
