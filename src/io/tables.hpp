// Loaders for pumpsim's data tables (data/README.md describes each). Each checks its schema and
// throws InputError naming file, line and column of every problem.
#pragma once
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "src/core/case.hpp"
#include "src/core/circuit.hpp"
#include "src/core/data_tables.hpp"
#include "src/core/materials.hpp"
#include "src/core/mix.hpp"

namespace pumpsim {

// A prediction published by someone else for a measured row (the paper's Table 7 rows).
struct ReferencePrediction {
  std::string test_id;
  std::string mix_id;
  double flow_m3_s = 0;
  std::string reference;  // "paper_dem", "paper_calculated"
  double predicted_Pa_per_m = 0;
  std::string source;
};

// A published slump-test result (the paper's DEM, Table 8).
struct SlumpReference {
  std::string mix_id;
  std::string reference;
  double slump_m = 0;
  double slump_flow_m = 0;
  std::string source;
};

// The folder of the bundled data: $PUMPSIM_DATA_DIR, else the source tree's data/.
std::string data_dir();
std::string data_path(const std::string& name);  // data_dir() + "/" + name
// Reads the tables `names` (names in data/): each from `files[name]` when the user gave one, else
// from data_path(name). InputError naming the file when one cannot be read.
DataTables read_data_tables(const std::vector<std::string>& names,
                            const std::map<std::string, std::string>& files = {});

std::vector<MeasuredCase> load_measurements(const std::string& path);
std::vector<Mix> load_mixes(const std::string& path);
std::map<std::string, Material> load_materials(const std::string& path);
Grading load_grading(const std::string& path);
Circuit load_circuit(const std::string& path);
// The same loaders and checks for a table already in memory; `name` stands for the file in
// messages (the fuzz targets of bench/fuzz feed these bytes).
std::vector<MeasuredCase> load_measurements_from_text(std::string_view text,
                                                      const std::string& name);
std::vector<Mix> load_mixes_from_text(std::string_view text, const std::string& name);
Circuit load_circuit_from_text(std::string_view text, const std::string& name);
std::map<std::string, Material> load_materials_from_text(std::string_view text, const std::string& name);
Grading load_grading_from_text(std::string_view text, const std::string& name);
std::vector<ReferencePrediction> load_reference_predictions(const std::string& path);
std::vector<SlumpReference> load_slump_references(const std::string& path);

// Finds a mix by id; throws UsageError listing the known ids.
const Mix& find_mix(const std::vector<Mix>& mixes, const std::string& id);
// Finds a material by name; throws InputError naming the file's expected entries.
const Material& find_material(const std::map<std::string, Material>& materials,
                              const std::string& name);

}  // namespace pumpsim
