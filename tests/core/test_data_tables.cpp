// The data tables a model is built from: read at the edge (the user's file in place of the
// bundled one where given), named by the registry per model, parsed by the DEM without opening a
// file, with a bad table refused naming the file it came from.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

#include "models/dem/cases/dem_tables.hpp"
#include "src/core/errors.hpp"
#include "src/core/pressure_model.hpp"
#include "src/io/tables.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {

std::unique_ptr<PressureModel> no_model(const ModelOptions&, const DataTables&) { return nullptr; }

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("Data tables: the registry names each model's tables, and a file's name may stand for any model",
          "[core][tables]") {
  ModelRegistry registry;
  registry.add("plain", "no tables", no_model);
  registry.add("dem_like", "two tables", no_model, false, {"mixes.csv", "circuits/dem_pipe.csv"});
  registry.add("other", "one shared, one own", no_model, true, {"mixes.csv", "materials.csv"});
  CHECK(registry.tables_for({"plain"}).empty());
  CHECK(registry.tables_for({"dem_like"}) == std::vector<std::string>{"mixes.csv", "circuits/dem_pipe.csv"});
  // Each table once, in the order the models name them.
  CHECK(registry.tables_for({"other", "dem_like", "plain"}) ==
        std::vector<std::string>{"mixes.csv", "materials.csv", "circuits/dem_pipe.csv"});
  // A saved model's file (not registered) may be built on any model: every model's tables.
  CHECK(registry.tables_for({"out/diag/corrected_model.json"}).size() == 3);
}

TEST_CASE("Data tables: read from the user's file where given, else the bundled one; a missing table is named",
          "[core][tables]") {
  const std::string user = "/tmp/pumpsim_test_tables-" + std::to_string(::getpid()) + ".csv";
  {
    std::ofstream(user) << "material,density_kg_m3,source\nwater,1000,test\n";
  }
  const DataTables t = read_data_tables({"mixes.csv", "materials.csv"}, {{"materials.csv", user}});
  CHECK(t.at("materials.csv").file == user);
  CHECK(t.at("materials.csv").text == "material,density_kg_m3,source\nwater,1000,test\n");
  CHECK(t.at("mixes.csv").file == data_path("mixes.csv"));
  CHECK(t.at("mixes.csv").text == text_of(data_path("mixes.csv")));
  CHECK(t.names() == std::vector<std::string>{"materials.csv", "mixes.csv"});
  CHECK_THROWS_WITH(t.at("grading_coarse.csv"), Contains("'grading_coarse.csv' was not given"));
  std::remove(user.c_str());
  // A file that cannot be read is refused naming it.
  try {
    (void)read_data_tables({"mixes.csv"}, {{"mixes.csv", user}});
    FAIL("read a file that does not exist");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains(user));
  }
}

TEST_CASE("Data tables: the DEM parses the texts it is given, and a bad one is refused naming its file",
          "[core][tables][dem]") {
  DataTables t = read_data_tables(dem::dem_table_names());
  const auto tables = dem::parse_dem_tables(t);
  CHECK(tables->mixes.size() == 9);
  CHECK(tables->pipe.diameter_m == Approx(0.1));
  CHECK(tables->pipe.horizontal_length_m == Approx(3.2));
  CHECK(tables->contacts("B1")[dem::PairType::MpMp].surface_energy_J_m2 == Approx(0.374));
  CHECK(tables->mix_inputs("B1").mix.id == "B1");
  CHECK_THROWS_AS(tables->contacts("Z9"), UsageError);
  // The texts, not the files: a pipe of another diameter given as text is the pipe parsed.
  DataTable pipe = t.at("circuits/dem_pipe.csv");
  const std::string from = ",100,", to = ",125,";
  std::size_t at = 0, replaced = 0;
  while ((at = pipe.text.find(from, at)) != std::string::npos) pipe.text.replace(at, from.size(), to), ++replaced;
  REQUIRE(replaced == 3);  // one diameter per section
  pipe.file = "user_pipe.csv";
  t.set("circuits/dem_pipe.csv", pipe);
  CHECK(dem::parse_dem_tables(t)->pipe.diameter_m == Approx(0.125));
  // A bad cell: InputError naming the file it came from, with its line.
  DataTable mixes = t.at("mixes.csv");
  mixes.file = "user_mixes.csv";
  mixes.text.replace(mixes.text.find(",1122,"), 6, ",-5,");
  t.set("mixes.csv", mixes);
  try {
    (void)dem::parse_dem_tables(t);
    FAIL("a negative mass was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("user_mixes.csv:"));
  }
  // A table left out is a caller's mistake, named.
  CHECK_THROWS_AS(dem::parse_dem_tables(DataTables{}), std::invalid_argument);
}
