// The data tables a DEM case is built from (data/mixes.csv, materials.csv, grading_coarse.csv,
// contact_parameters.csv, circuits/dem_pipe.csv, or the user's files in their place), parsed from
// the texts the caller read (src/core/data_tables.hpp): the cases, the `dem` model and the
// exports take them in their specs and open no data file. The texts are kept: the result cache's
// key holds the mix's rows and the digests of the other tables (cache/result_cache.hpp).
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "models/dem/mix/contact_parameters.hpp"
#include "models/dem/mix/mix_inputs.hpp"
#include "models/dem/pump/pipe_path.hpp"
#include "src/core/data_tables.hpp"
#include "src/core/materials.hpp"
#include "src/core/mix.hpp"

namespace pumpsim::dem {

// The tables' names in data/: the keys of the DataTables a caller reads for the DEM.
inline constexpr const char* kMixesTable = "mixes.csv";
inline constexpr const char* kMaterialsTable = "materials.csv";
inline constexpr const char* kCoarseGradingTable = "grading_coarse.csv";
inline constexpr const char* kContactParametersTable = "contact_parameters.csv";
inline constexpr const char* kDemPipeTable = "circuits/dem_pipe.csv";
const std::vector<std::string>& dem_table_names();

struct DemTables {
  DataTable mixes_table, materials_table, grading_table, contacts_table, pipe_table;  // file and text
  std::vector<Mix> mixes;
  std::map<std::string, Material> materials;
  Grading coarse_grading;
  PipePath pipe;  // the DEM's pumping pipe

  // The five rows of a mix (load_contact_parameters: UsageError when it has none).
  MixContactParameters contacts(const std::string& mix_id) const;
  // The mix with its materials, grading and EPT volumes (UsageError for an unknown mix).
  MixInputs mix_inputs(const std::string& mix_id) const;
  // A material row with the DEM's elastic constants; InputError naming the file when it is missing
  // or has no shear modulus and Poisson's ratio (`purpose` says what the DEM needs it for).
  const Material& elastic_material_row(const std::string& name, const std::string& purpose) const;
};

// Parses the tables of dem_table_names() from `tables`; InputError (file, line, column) for a bad
// table, std::invalid_argument when one was not given.
std::shared_ptr<const DemTables> parse_dem_tables(const DataTables& tables);

}  // namespace pumpsim::dem
