// The data tables a command's models and cases are built from: the bundled data/, with the user's
// files where the command has a flag for one (--mixes for mixes.csv, --materials for
// materials.csv). Read here, at the edge, and passed in: no model opens a data file.
#pragma once
#include <boost/program_options.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "models/dem/cases/dem_tables.hpp"
#include "src/core/data_tables.hpp"

namespace pumpsim::cli {

// --mixes FILE, --materials FILE and --contact-parameters FILE, for the DEM commands (the
// analytical ones add --mixes and --materials with their case flags, and --contact-parameters with
// add_contact_table_option).
// `contacts` false: --mixes and --materials only (a command that makes no contacts).
void add_dem_table_options(boost::program_options::options_description& options, bool contacts = true);
void add_contact_table_option(boost::program_options::options_description& options);
// The user's files by table name (mixes.csv, materials.csv, contact_parameters.csv), from the
// flags the command has.
std::map<std::string, std::string> user_table_files(const boost::program_options::variables_map& vm);
// The tables the named models are built from (ModelRegistry::tables_for).
DataTables model_tables(const boost::program_options::variables_map& vm, const std::vector<std::string>& models);
// The tables of the DEM cases, parsed.
std::shared_ptr<const dem::DemTables> dem_tables(const boost::program_options::variables_map& vm);

}  // namespace pumpsim::cli
