// The `dem` PressureModel (models/dem/pump/pump_model.hpp), its result cache
// (models/dem/cache/result_cache.hpp) and the diagnose report's DEM evidence
// (validation/diagnose/dem_evidence.hpp).
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "models/dem/cache/result_cache.hpp"
#include "models/dem/pump/pump_model.hpp"
#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/tables.hpp"
#include "tests/dem_pump/run_pumpsim.hpp"
#include "validation/diagnose/dem_evidence.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim;
using namespace pumpsim::dem;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("pumpsim_test_pump_model_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A measured row of the bundled data, as validate sees it.
MeasuredCase row(const std::string& test_id) {
  for (const auto& r : load_measurements(data_path("pumping_test.csv")))
    if (r.test_id == test_id) return r;
  FAIL("no row " << test_id);
  return {};
}

// A summary JSON as the pump case writes it, with a given horizontal loss (no simulation).
std::string fake_summary(const PumpCaseSpec& spec, double loss_Pa_per_m) {
  PumpResult r;
  r.horizontal_loss_Pa_per_m = loss_Pa_per_m;
  r.stages.samples = {10, 0, 0};
  r.stages.pressure_Pa[0] = loss_Pa_per_m * spec.setup.plug_length_m;
  r.stages.velocity_profile[0] = {1.0, 1.0, 0.99, 0.98, 0.97};
  r.stages.cap_wall_force_share[0] = 0.6;
  r.stages.contacts[0] = {100, 20, 300, 80, 900};
  r.reduction = spec.setup.reduction.describe();
  return pump_summary_json(spec, r);
}

// The tiny settings of the end-to-end test: a 0.04 m plug (a few hundred spheres), 0.16 s (the
// start-up holds the pump case's piston ramp).
ModelOptions tiny_options() {
  return {{"plug_length_m", 0.04}, {"startup_s", 0.1}, {"end_time_s", 0.16}};
}

}  // namespace

TEST_CASE("DEM model: the piston speed of a flow is Q / (pi D^2 / 4)", "[dem_pump][dem_model]") {
  // Hand calculation: 15 m3/h = 0.0041667 m3/s; pi (0.1 m)^2 / 4 = 0.0078540 m2; U = 0.53052 m/s.
  CHECK(piston_speed_for_flow(units::m3h_to_m3s(15), 0.1) == Approx(0.53052).epsilon(1e-4));
  // 20 m3/h: 0.0055556 / 0.0078540 = 0.70736 m/s (the paper: 0.71).
  CHECK(piston_speed_for_flow(units::m3h_to_m3s(20), 0.1) == Approx(0.70736).epsilon(1e-4));
  // The model runs the pump case at that speed: the spec it builds for row B1-15.
  const auto model =
      DemPressureModel::make_with_cache({}, pumpsim::testing::bundled_dem_tables(), std::make_shared<DemResultCache>(scratch("speed").string(), ""));
  const PumpCaseSpec spec = model->case_spec("B1", piston_speed_for_flow(row("B1-15").flow_m3_s, 0.1));
  CHECK(spec.setup.piston_speed_m_s == Approx(0.53052).epsilon(1e-4));
  CHECK(spec.setup.mix_id == "B1");
  // The full plug, front before the bend, and the pump case's own defaults (not copied here).
  PumpCaseSpec defaults = default_pump_case();
  defaults.setup.tables = pumpsim::testing::bundled_dem_tables();
  CHECK(spec.setup.plug_length_m == defaults.setup.plug_length_m);
  CHECK(spec.setup.piston_start_m == defaults.setup.piston_start_m);
  CHECK(spec.setup.reduction.shear_modulus_scale == kHorizontalStageShearModulusScale);  // not the whole case's
  CHECK(spec.setup.reduction.mp_diameter_m == defaults.setup.reduction.mp_diameter_m);
  // It ends after the start-up plus the horizontal window, before the front reaches the bend.
  REQUIRE(spec.end_time_s);
  CHECK(*spec.end_time_s <= spec.startup_s + kHorizontalWindow_s + 1e-12);
  const double gap = pumpsim::testing::bundled_dem_tables()->pipe.horizontal_length_m - spec.setup.piston_start_m - spec.setup.plug_length_m;
  CHECK(*spec.end_time_s <= time_to_travel_s(gap, spec.setup.piston_speed_m_s, spec.piston_ramp_s) + 1e-12);
}

TEST_CASE("DEM model: a circuit's bends and rise come from the whole case's stage means", "[dem_pump][dem_model]") {
  // Cached results made by hand (the model reads its numbers from them, nothing is run): the
  // horizontal run's loss per metre, and the whole case's three stage means.
  const auto cache = std::make_shared<DemResultCache>(scratch("whole").string(), "");
  const auto model = DemPressureModel::make_with_cache({{"cached_only", 1}}, pumpsim::testing::bundled_dem_tables(), cache);
  Case c = row("B1-15").to_case();
  PipeSection bend;
  bend.kind = SectionKind::Bend;
  bend.label = "90 deg bend";
  bend.length_m = 0.5498;
  bend.bend_angle_rad = 0.5 * units::pi;
  bend.bend_radius_m = 0.35;
  bend.rise_m = 0.35;
  bend.diameter_m = 0.1;
  PipeSection riser = c.circuit.sections.front();
  riser.label = "vertical pipe";
  riser.length_m = 3;
  riser.rise_m = 3;
  c.circuit.sections.push_back(bend);
  c.circuit.sections.push_back(riser);
  const PumpCaseSpec horizontal = model->spec_for_case(c);
  // Without the whole case cached, cached_only refuses, naming it.
  cache->store(dem_cache_key(horizontal), R"({"horizontal_loss_MPa_per_m": 0.0125, "stage_samples": {"horizontal": 100, "bend": 0, "vertical": 0}, "stage_mean_pressure_MPa": {"horizontal": 0.0117, "bend": null, "vertical": null}})");
  CHECK_THROWS_WITH(model->predict(c), Contains("the whole case"));
  const PumpCaseSpec whole = model->whole_case_spec(horizontal.setup.mix_id, horizontal.setup.piston_speed_m_s);
  CHECK_FALSE(whole.end_time_s);
  cache->store(dem_cache_key(whole), R"({"horizontal_loss_MPa_per_m": 0.0124, "stage_samples": {"horizontal": 100, "bend": 100, "vertical": 10}, "stage_mean_pressure_MPa": {"horizontal": 0.0116, "bend": 0.0416, "vertical": 0.0516}})");
  const PressureBreakdown b = model->predict(c);
  REQUIRE(b.sections.size() == 3);
  const double L = horizontal.setup.plug_length_m;
  // Straight friction from the horizontal run's loss per metre along every section.
  CHECK(b.sections[0].friction_Pa == Approx(12500 * c.circuit.sections[0].length_m));
  CHECK(b.sections[1].friction_Pa == Approx(12500 * 0.5498));
  // The bend: (P_bend - P_horizontal) per 90 deg; its rise and the riser's: (P_vertical - P_horizontal) / L.
  CHECK(b.sections[1].bend_Pa == Approx(41600 - 11600));
  CHECK(b.sections[1].lift_Pa == Approx((51600 - 11600) / L * 0.35));
  CHECK(b.sections[2].bend_Pa == 0);
  CHECK(b.sections[2].lift_Pa == Approx((51600 - 11600) / L * 3));
  CHECK(b.total_pressure_Pa == Approx(12500 * (c.circuit.sections[0].length_m + 0.5498 + 3) + 30000 +
                                      (51600 - 11600) / L * 3.35));
}

TEST_CASE("DEM model: a 125 mm pipe and a case without a mix are refused", "[dem_pump][dem_model]") {
  const auto model =
      DemPressureModel::make_with_cache({}, pumpsim::testing::bundled_dem_tables(), std::make_shared<DemResultCache>(scratch("refuse").string(), ""));
  MeasuredCase wide = row("B1-15");
  wide.diameter_m = 0.125;
  CHECK_THROWS_WITH(model->predict(wide.to_case()), Contains("125 mm") && Contains("the DEM pipe is 100 mm"));
  CHECK_THROWS_AS(model->predict(wide.to_case()), InfeasibleError);
  Case no_mix = row("B1-15").to_case();
  no_mix.concrete.mix_id.clear();
  CHECK_THROWS_WITH(model->predict(no_mix), Contains("needs a mix"));
  // Nothing was run, so nothing was cached.
  CHECK(model->cache().list().empty());
}

TEST_CASE("DEM model: a mix without contact parameters is refused, saying so", "[dem_pump][dem_model]") {
  // A contact table without mix C3, given in place of the bundled one.
  const fs::path data = scratch("data");
  fs::create_directories(data);
  std::ifstream in(data_path("contact_parameters.csv"));
  std::string line, kept;
  while (std::getline(in, line))
    if (line.rfind("C3,", 0) != 0) kept += line + "\n";
  in.close();
  std::ofstream(data / "contact_parameters.csv") << kept;
  const auto tables = parse_dem_tables(
      read_data_tables(dem_table_names(), {{kContactParametersTable, (data / "contact_parameters.csv").string()}}));
  const auto model =
      DemPressureModel::make_with_cache({}, tables, std::make_shared<DemResultCache>(scratch("nocontact").string(), ""));
  Case c = row("B1-15").to_case();
  c.concrete.mix_id = "C3";
  CHECK_THROWS_AS(model->predict(c), InfeasibleError);
  CHECK_THROWS_WITH(model->predict(c), Contains("mix 'C3' has no contact parameters"));
  fs::remove_all(data);
}

TEST_CASE("DEM model: unknown options and options out of range are refused", "[dem_pump][dem_model]") {
  CHECK_THROWS_WITH(DemPressureModel::make({{"colour", 1}}, pumpsim::testing::bundled_dem_data()), Contains("has no option 'colour'"));
  CHECK_THROWS_WITH(DemPressureModel::make({{"seed", 1.5}}, pumpsim::testing::bundled_dem_data()), Contains("whole number"));
  CHECK_THROWS_WITH(DemPressureModel::make({{"shear_modulus_scale", 2}}, pumpsim::testing::bundled_dem_data()), Contains("shear_modulus_scale"));
  // An end before the start-up is over leaves no horizontal sample: refused before running.
  const auto model =
      DemPressureModel::make_with_cache({{"end_time_s", 0.1}}, pumpsim::testing::bundled_dem_tables(),
                                        std::make_shared<DemResultCache>(scratch("opt").string(), ""));
  CHECK_THROWS_AS(model->predict(row("B1-15").to_case()), InfeasibleError);
}

TEST_CASE("DEM cache: the key changes with the seed, the speed, the plug and the mix's data row", "[dem_pump][dem_model]") {
  PumpCaseSpec spec = default_pump_case();
  spec.setup.tables = pumpsim::testing::bundled_dem_tables();
  spec.end_time_s = 0.6;
  const DemCacheKey base = dem_cache_key(spec);
  CHECK(base.hash.size() == 16);
  CHECK(dem_cache_key(spec).hash == base.hash);  // the same case: the same key
  PumpCaseSpec seed = spec;
  seed.setup.reduction.seed = 2;
  CHECK(dem_cache_key(seed).hash != base.hash);
  PumpCaseSpec speed = spec;
  speed.setup.piston_speed_m_s = 0.71;
  CHECK(dem_cache_key(speed).hash != base.hash);
  PumpCaseSpec plug = spec;
  plug.setup.plug_length_m = 0.5;
  CHECK(dem_cache_key(plug).hash != base.hash);
  PumpCaseSpec stiffer = spec;
  stiffer.setup.reduction.shear_modulus_scale *= 2;
  CHECK(dem_cache_key(stiffer).hash != base.hash);
  PumpCaseSpec other_mix = spec;
  other_mix.setup.mix_id = "C1";
  CHECK(dem_cache_key(other_mix).hash != base.hash);
  // The key holds the mix's data row and contact rows in clear.
  CHECK(base.fields["mix_row"]["coarse_aggregate_kg_m3"] == "1122");
  CHECK(base.fields["contact_parameter_rows"].size() == 5);
  CHECK(base.fields["cache_schema"] == kDemCacheSchemaVersion);

  // The same mix id with a changed data row (B1's coarse aggregate 1122 -> 1123 kg/m3), given as
  // the user's mix table, misses.
  const fs::path data = scratch("data_row");
  fs::create_directories(data);
  std::string mixes = read_all(fs::path(data_path("mixes.csv")));
  const auto at = mixes.find(",1122,");
  REQUIRE(at != std::string::npos);
  mixes.replace(at, 6, ",1123,");
  std::ofstream(data / "mixes.csv") << mixes;
  PumpCaseSpec changed = spec;
  changed.setup.tables =
      parse_dem_tables(read_data_tables(dem_table_names(), {{kMixesTable, (data / "mixes.csv").string()}}));
  CHECK(dem_cache_key(changed).hash != base.hash);
  CHECK(changed.setup.tables->mixes_table.file == (data / "mixes.csv").string());
  fs::remove_all(data);
  // FNV-1a 64 of "a" (the published test vector): af63dc4c8601ec8c.
  CHECK(fnv1a64_hex("a") == "af63dc4c8601ec8c");
}

TEST_CASE("DEM cache: the same key hits, a changed key misses, a corrupt file is reported and recomputed", "[dem_pump][dem_model]") {
  const fs::path dir = scratch("cache");
  const DemResultCache cache(dir.string(), "");  // no bundled results
  PumpCaseSpec spec = default_pump_case();
  spec.setup.tables = pumpsim::testing::bundled_dem_tables();
  spec.end_time_s = 0.6;
  const DemCacheKey key = dem_cache_key(spec);
  int computed = 0;
  const auto compute = [&] {
    ++computed;
    return fake_summary(spec, 41900.0);
  };
  const auto first = cache.get_or_compute(key, compute);
  CHECK_FALSE(first.hit);
  CHECK(computed == 1);
  CHECK(first.result.horizontal_loss_Pa_per_m == Approx(41900.0).epsilon(1e-12));
  CHECK(fs::exists(cache.path_of(key)));
  const auto second = cache.get_or_compute(key, compute);
  CHECK(second.hit);
  CHECK(computed == 1);
  CHECK(second.result.horizontal_loss_Pa_per_m == first.result.horizontal_loss_Pa_per_m);
  // The file: the summary plus the key in clear.
  const auto j = nlohmann::json::parse(read_all(cache.path_of(key)));
  CHECK(j["mix"] == "B1");
  CHECK(j["cache"]["key"] == key.fields);
  CHECK(j["cache"]["key_hash"] == key.hash);

  PumpCaseSpec other = spec;
  other.setup.reduction.seed = 7;
  const auto third = cache.get_or_compute(dem_cache_key(other), compute);
  CHECK_FALSE(third.hit);
  CHECK(computed == 2);

  // A truncated file is not trusted: reported, recomputed, rewritten whole.
  std::string text = read_all(cache.path_of(key));
  std::ofstream(cache.path_of(key)) << text.substr(0, text.size() / 2);
  CHECK_THAT(cache.find(key).problem, Contains("not valid JSON"));
  const auto fourth = cache.get_or_compute(key, compute);
  CHECK_FALSE(fourth.hit);
  CHECK_THAT(fourth.problem, Contains("recomputing"));
  CHECK(computed == 3);
  CHECK(cache.find(key).hit);
  // A whole file whose stored key is another case's is not trusted either.
  auto forged = nlohmann::json::parse(read_all(cache.path_of(key)));
  forged["cache"]["key"]["piston_speed_m_s"] = 0.71;
  std::ofstream(cache.path_of(key)) << forged.dump(2);
  CHECK_THAT(cache.find(key).problem, Contains("does not hash to the file name"));

  // Listing and clearing.
  const auto entries = cache.list();
  REQUIRE(entries.size() == 2);
  std::size_t bad = 0;
  for (const auto& e : entries) bad += e.problem.empty() ? 0 : 1;
  CHECK(bad == 1);
  CHECK(cache.clear() == 2);
  CHECK(cache.list().empty());
  fs::remove_all(dir);
}

TEST_CASE("DEM cache: two threads computing the same key run it once and leave one whole file", "[dem_pump][dem_model]") {
  const fs::path dir = scratch("threads");
  const DemResultCache cache(dir.string(), "");  // no bundled results
  PumpCaseSpec spec = default_pump_case();
  spec.setup.tables = pumpsim::testing::bundled_dem_tables();
  spec.end_time_s = 0.3;
  const DemCacheKey key = dem_cache_key(spec);
  std::atomic<int> computed{0};
  const auto compute = [&] {
    ++computed;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    return fake_summary(spec, 30000.0);
  };
  DemResultCache::Outcome a, b;
  std::thread t1([&] { a = cache.get_or_compute(key, compute); });
  std::thread t2([&] { b = cache.get_or_compute(key, compute); });
  t1.join();
  t2.join();
  CHECK(computed == 1);
  CHECK(a.result.horizontal_loss_Pa_per_m == b.result.horizontal_loss_Pa_per_m);
  CHECK(cache.find(key).hit);
  std::size_t files = 0;
  for (const auto& f : fs::directory_iterator(dir)) files += f.is_regular_file() ? 1 : 0;
  CHECK(files == 1);  // no temporary left behind
  fs::remove_all(dir);
}

TEST_CASE("DEM model: the registry lists dem, by name only (not in 'all')", "[dem_pump][dem_model]") {
  cli::register_all_models();
  const auto names = ModelRegistry::global().names();
  CHECK(std::find(names.begin(), names.end(), "dem") != names.end());
  const auto all = ModelRegistry::global().names_in_all();
  CHECK(std::find(all.begin(), all.end(), "dem") == all.end());
  CHECK(std::find(all.begin(), all.end(), "kaplan") != all.end());
  const PumpsimRun models = run_pumpsim("models");
  CHECK(models.exit_code == 0);
  CHECK_THAT(models.output, Contains("dem "));
}

TEST_CASE("DEM cache: a bundled result is read when the cache folder has none, never cleared, and cached_only refuses "
          "a case with neither",
          "[dem_pump][dem_model]") {
  const fs::path dir = scratch("bundle-cache"), bundled = scratch("bundle-bundled");
  ModelOptions options = tiny_options();
  options["cached_only"] = 1;
  const auto cache = std::make_shared<DemResultCache>(dir.string(), bundled.string());
  const auto model = DemPressureModel::make_with_cache(options, pumpsim::testing::bundled_dem_tables(), cache);
  const Case c = row("B1-15").to_case();
  // Neither folder holds it: refused at once, nothing run, nothing written.
  const auto started = std::chrono::steady_clock::now();
  CHECK_THROWS_AS(model->predict(c), InfeasibleError);
  CHECK_THROWS_WITH(model->predict(c), Contains("no cached or bundled DEM result for mix B1") &&
                                           Contains("scripts/dem_pump_batch.sh"));
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() < 1.0);
  CHECK_FALSE(fs::exists(dir));
  // A result in the bundled folder (as `dem cache --bundle` puts it there) is found and used.
  const DemCacheKey key = model->cache_key(c);
  const DemResultCache maker(bundled.string(), "");
  maker.store(key, fake_summary(model->spec_for_case(c), 41900.0));
  const PressureBreakdown b = model->predict(c);
  CHECK(b.sections[0].pressure_loss_Pa_per_m == Approx(41900.0).epsilon(1e-12));
  CHECK_THAT(b.sections[0].notes.front(), Contains("cached") && Contains(bundled.string()));
  CHECK_FALSE(fs::exists(dir));  // read, not copied
  CHECK(cache->list().empty());
  CHECK(cache->list_bundled().size() == 1);
  REQUIRE(newest_cached(*cache, "B1", 0.5305));
  CHECK(newest_cached(*cache, "B1", 0.5305)->path == maker.path_of(key));
  // A file of the cache folder that is not trusted is reported; the bundled one is used.
  fs::create_directories(dir);
  { std::ofstream(cache->path_of(key)) << "{ truncated"; }
  const auto found = cache->find(key);
  REQUIRE(found.hit);
  CHECK(found.hit->path == maker.path_of(key));
  CHECK_THAT(found.problem, Contains("is not valid JSON") && !Contains("recomputing"));
  // --clear empties the cache folder only.
  CHECK(cache->clear() == 1);
  CHECK(fs::exists(maker.path_of(key)));
  CHECK(model->predict(c).sections[0].pressure_loss_Pa_per_m == Approx(41900.0).epsilon(1e-12));
  fs::remove_all(dir);
  fs::remove_all(bundled);
}

TEST_CASE("DEM cache: --bundle from a cache without every row is refused, exit 4, and the bundle is left as it was",
          "[dem_pump][dem_model]") {
  const fs::path dir = scratch("bundle-refused");
  fs::create_directories(dir);
  const DemResultCache cache(dir.string());
  const auto bundled_paths = [&cache] {
    std::vector<std::string> paths;
    for (const auto& e : cache.list_bundled()) paths.push_back(e.path);
    return paths;
  };
  const std::vector<std::string> before = bundled_paths();
  const PumpsimRun r = run_pumpsim("dem cache --bundle --dir " + dir.string());
  CHECK(r.exit_code == 4);
  CHECK_THAT(r.output, Contains("18 of 18 rows have no result") && Contains("nothing written"));
  CHECK(bundled_paths() == before);
  CHECK_FALSE(fs::exists(cache.bundled_dir() + ".tmp"));
  CHECK(run_pumpsim("dem cache --clear --bundled --dir " + dir.string()).exit_code == 2);
  fs::remove_all(dir);
}

TEST_CASE("DEM model: a run the overlap guard stops is retried once at G x 0.03, and the result says so",
          "[dem_pump][dem_model]") {
  const fs::path dir = scratch("retry");
  ModelOptions options = tiny_options();
  options["shear_modulus_scale"] = 1e-5;  // far too soft: the piston pushes through the plug
  const auto model = DemPressureModel::make_with_cache(options, pumpsim::testing::bundled_dem_tables(), std::make_shared<DemResultCache>(dir.string(), ""));
  const Case c = row("B1-15").to_case();
  const PressureBreakdown b = model->predict(c);
  CHECK(std::isfinite(b.sections[0].pressure_loss_Pa_per_m));
  CHECK(b.sections[0].pressure_loss_Pa_per_m > 0);
  CHECK_THAT(b.sections[0].notes.front(), Contains("G x 0.03") && Contains("retried"));
  const auto entries = model->cache().list();
  REQUIRE(entries.size() == 1);
  const auto& j = entries[0].summary;
  REQUIRE(j.contains("retried_at_stiffer_modulus"));
  CHECK_THAT(j["retried_at_stiffer_modulus"]["first_reduction"].get<std::string>(), Contains("G x 1e-05"));
  CHECK_THAT(j["retried_at_stiffer_modulus"]["first_run_stopped"].get<std::string>(), Contains("overlap"));
  CHECK_THAT(j["reduction"].get<std::string>(), Contains("G x 0.03"));
  // The key is the one asked for: the same model finds it again without running.
  CHECK(model->cache().find(model->cache_key(c)).hit);
  // At or above G x 0.03 there is no retry: the guard's stop is the answer (not tested here: it
  // would need a load that breaks G x 0.1 on a tiny plug).
  fs::remove_all(dir);
}

TEST_CASE("DEM model: a tiny run end to end, then the same row hits the cache", "[dem_pump][dem_model]") {
  const fs::path dir = scratch("tiny");
  const auto started = std::chrono::steady_clock::now();
  const auto model = DemPressureModel::make_with_cache(tiny_options(), pumpsim::testing::bundled_dem_tables(), std::make_shared<DemResultCache>(dir.string()));
  const Case c = row("B1-15").to_case();
  const PressureBreakdown first = model->predict(c);
  REQUIRE(first.sections.size() == 1);
  const double loss = first.sections[0].pressure_loss_Pa_per_m;
  CHECK(std::isfinite(loss));
  CHECK(loss > 0);
  CHECK(first.sections[0].velocity_m_s == Approx(0.53052).epsilon(1e-4));
  CHECK_THAT(first.sections[0].notes.front(), Contains("computed"));
  const auto entries = model->cache().list();
  REQUIRE(entries.size() == 1);
  CHECK(entries[0].problem.empty());
  CHECK(entries[0].mix_id == "B1");
  CHECK(entries[0].particles > 100);
  CHECK(entries[0].particles < 1000);
  // A new model (a new process would do the same) reads the file: same loss, no run.
  const auto again = DemPressureModel::make_with_cache(tiny_options(), pumpsim::testing::bundled_dem_tables(), std::make_shared<DemResultCache>(dir.string()));
  const auto hit_start = std::chrono::steady_clock::now();
  const PressureBreakdown second = again->predict(c);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - hit_start).count() < 1.0);
  CHECK(second.sections[0].pressure_loss_Pa_per_m == loss);
  CHECK_THAT(second.sections[0].notes.front(), Contains("cached"));
  // Two metres of the same pipe: twice the pressure, from the same cached run.
  Case two = c;
  two.circuit.sections[0].length_m = 2.0;
  CHECK(again->predict(two).total_pressure_Pa == Approx(2 * loss).epsilon(1e-12));
  CHECK(again->cache().list().size() == 1);

  // The same options given on the command line (--model-option) reach the model: predict finds
  // the file (a run would take seconds and write a second file); malformed options exit 2.
  ::setenv("PUMPSIM_CACHE_DIR", dir.string().c_str(), 1);
  const std::string predict = "predict --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 2 --model dem --json";
  const PumpsimRun cli = run_pumpsim(predict + " --model-option dem.plug_length_m=0.04 --model-option dem.startup_s=0.1"
                                               " --model-option dem.end_time_s=0.16");
  CHECK(cli.exit_code == 0);
  CHECK_THAT(cli.output, Contains("cached"));
  CHECK(nlohmann::json::parse(cli.output.substr(cli.output.find('{')))["total_pressure_Pa"].get<double>() ==
        Approx(2 * loss).epsilon(1e-12));
  CHECK(again->cache().list().size() == 1);
  for (const std::string bad : {"dem.no_such_key=1", "kaplan.seed=1", "dem.seed=two", "dem.seed", "seed=1"}) {
    const PumpsimRun refused = run_pumpsim(predict + " --model-option " + bad);
    INFO(bad << ": " << refused.output);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.output, Contains("--model-option") || Contains("has no option 'no_such_key'; it takes:"));
  }
  ::unsetenv("PUMPSIM_CACHE_DIR");

  // The cache file is a pump summary the diagnose report can quote.
  DemEvidence e = load_dem_evidence(entries[0].path);
  CHECK(e.mix_id == "B1");
  REQUIRE_FALSE(e.stages.empty());
  CHECK(e.stages.front().stage == "horizontal");
  match_measured_row(e, load_measurements(data_path("pumping_test.csv")));
  CHECK(e.measured_row == "B1-15");
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() < 60.0);

  // `pumpsim dem cache` lists it and clears it.
  PumpsimRun list = run_pumpsim("dem cache --list --dir " + dir.string());
  CHECK(list.exit_code == 0);
  CHECK_THAT(list.output, Contains("B1") && Contains("1 result"));
  CHECK(run_pumpsim("dem cache --list --clear --dir " + dir.string()).exit_code == 2);
  PumpsimRun clear = run_pumpsim("dem cache --clear --dir " + dir.string());
  CHECK(clear.exit_code == 0);
  CHECK_THAT(clear.output, Contains("removed 1 file"));
  CHECK_THAT(run_pumpsim("dem cache --list --dir " + dir.string()).output, Contains("no cached DEM results"));
  fs::remove_all(dir);
}

TEST_CASE("DEM evidence: the shear index of a plug is 0, of a no-slip parabola 0.81", "[dem_pump][dem_model]") {
  CHECK(velocity_profile_shear_index({1, 1, 1, 1, 1}) == Approx(0.0).margin(1e-12));
  // u/U = 2 (1 - r^2) at r = 0.1, ..., 0.9: 1.98 ... 0.38; 1 - 0.38 / 1.98 = 0.80808.
  std::array<double, 5> parabola{};
  for (int b = 0; b < 5; ++b) parabola[b] = 2 * (1 - std::pow(0.1 + 0.2 * b, 2));
  CHECK(velocity_profile_shear_index(parabola) == Approx(0.80808).epsilon(1e-4));
  CHECK(profile_reading(0.05) == "plug flow");
  CHECK(profile_reading(0.2) == "partly sheared");
  CHECK(profile_reading(0.81) == "sheared bulk");
}

TEST_CASE("DEM evidence: a plug profile supports yield_wall_stress, a sheared bulk contradicts it", "[dem_pump][dem_model]") {
  DemEvidence e;
  e.file = "summary.json";
  e.mix_id = "B1";
  e.piston_speed_m_s = 0.53;
  e.plug_length_m = 0.935;
  e.horizontal_loss_MPa_per_m = 0.03;
  DemStageView h;
  h.stage = "horizontal";
  h.samples = 100;
  h.velocity_over_piston = {1.0, 1.0, 0.99, 0.98, 0.97};
  h.cap_wall_force_share = 0.7;
  h.cap_wall_contact_share = 0.4;
  e.stages = {h};
  const std::string plug = dem_evidence_markdown(e, {"yield_wall_stress"});
  CHECK_THAT(plug, Contains("## What the DEM sees") && Contains("plug flow"));
  CHECK_THAT(plug, Contains("**supports** it"));
  CHECK_THAT(plug, Contains("70 % of the wall normal force with 40 % of the wall contacts"));
  e.stages[0].velocity_over_piston = {1.9, 1.6, 1.2, 0.8, 0.4};
  const std::string sheared = dem_evidence_markdown(e, {"yield_wall_stress"});
  CHECK_THAT(sheared, Contains("sheared bulk") && Contains("**contradicts** it"));
  CHECK_THAT(dem_evidence_markdown(e, {"layer_thickness"}), Contains("cannot say"));

  // A file without the profile is refused naming the key.
  const fs::path bad = scratch("bad_summary.json");
  std::ofstream(bad) << R"({"mix": "B1", "piston_speed_m_s": 0.53, "plug_length_m": 0.935, "horizontal_loss_MPa_per_m": 0.03})";
  CHECK_THROWS_AS(load_dem_evidence(bad.string()), InputError);
  CHECK_THROWS_WITH(load_dem_evidence(bad.string()), Contains("velocity_profile_axial_over_piston_speed"));
  fs::remove(bad);
}

TEST_CASE("DEM evidence: pumpsim diagnose --dem-summary adds What the DEM sees, a bad file writes nothing", "[dem_pump][dem_model]") {
  PumpCaseSpec spec = default_pump_case();
  spec.setup.tables = pumpsim::testing::bundled_dem_tables();
  spec.setup.piston_speed_m_s = 0.5305;
  const fs::path summary = scratch("summary.json");
  std::ofstream(summary) << fake_summary(spec, 30000.0);  // a plug-flow profile (1.00 ... 0.97)
  const fs::path out = scratch("diag");
  const PumpsimRun r = run_pumpsim("diagnose --quiet --permutations 99 --out " + out.string() + " --dem-summary " +
                                   summary.string());
  REQUIRE(r.exit_code == 0);
  const std::string md = read_all(out / "diagnosis.md");
  CHECK_THAT(md, Contains("## What the DEM sees") && Contains("row B1-15"));
  CHECK_THAT(md, Contains("`yield_wall_stress` (a wall stress c tau0") && Contains("**supports** it"));
  fs::remove_all(out);
  const PumpsimRun none = run_pumpsim("diagnose --quiet --permutations 99 --out " + out.string() + " --dem-summary none");
  REQUIRE(none.exit_code == 0);
  CHECK_THAT(read_all(out / "diagnosis.md"), !Contains("What the DEM sees"));
  fs::remove_all(out);
  const PumpsimRun bad = run_pumpsim("diagnose --quiet --out " + out.string() + " --dem-summary " + out.string() + ".json");
  CHECK(bad.exit_code == 3);
  CHECK_THAT(bad.output, Contains("cannot open the DEM summary"));
  CHECK_FALSE(fs::exists(out));
  fs::remove(summary);
}

TEST_CASE("DEM evidence: a stage with the whole plug in the bend has no velocity profile, said as such", "[dem_pump][dem_model]") {
  // A short plug can sit wholly in the bend: no particle in a straight part, so the stage's
  // profile is null in summary.json (not zeros that would read as a stopped plug).
  PumpCaseSpec spec = default_pump_case();
  spec.setup.tables = pumpsim::testing::bundled_dem_tables();
  PumpResult r;
  r.stages.samples = {10, 5, 0};
  r.stages.pressure_Pa = {1000, 5000, 0};
  r.stages.velocity_profile[0] = {1.0, 1.0, 0.99, 0.98, 0.97};
  const double nan = std::nan("");
  r.stages.velocity_profile[1] = {nan, nan, nan, nan, nan};
  r.stages.contacts[0] = r.stages.contacts[1] = {100, 20, 300, 80, 900};
  const nlohmann::json j = nlohmann::json::parse(pump_summary_json(spec, r));
  CHECK(j["velocity_profile_axial_over_piston_speed"]["by_stage"]["bend"][2].is_null());
  const fs::path path = scratch("bend_only_summary.json");
  std::ofstream(path) << j.dump();
  const DemEvidence e = load_dem_evidence(path.string());
  REQUIRE(e.stages.size() == 2);
  CHECK(e.stages[0].profile_sampled);
  CHECK_FALSE(e.stages[1].profile_sampled);
  CHECK_THAT(dem_evidence_markdown(e, {"yield_wall_stress"}),
             Contains("| bend | 5 | not sampled (no particle in a straight part)") && Contains("plug flow"));
  fs::remove(path);
}

TEST_CASE("DEM evidence: the pair names are the inputs' (CAP-wall, MP-wall, MP-CAP), a summary with the earlier -pipe names still reads",
          "[dem_pump][dem_model]") {
  PumpCaseSpec spec = default_pump_case();
  spec.setup.tables = pumpsim::testing::bundled_dem_tables();
  PumpResult r;
  r.stages.samples = {10, 0, 0};
  r.stages.pressure_Pa = {1000, 0, 0};
  r.stages.velocity_profile[0] = {1.0, 1.0, 0.99, 0.98, 0.97};
  r.stages.contacts[0] = {100, 20, 300, 80, 900};  // CAP-CAP, CAP-wall, MP-CAP, MP-wall, MP-MP
  nlohmann::json j = nlohmann::json::parse(pump_summary_json(spec, r));
  auto& c = j["contacts"]["horizontal"];
  for (const char* name : {"CAP-CAP", "CAP-wall", "MP-CAP", "MP-wall", "MP-MP"}) CHECK(c.contains(name));
  const fs::path now = scratch("names_now.json");
  std::ofstream(now) << j.dump();
  CHECK(load_dem_evidence(now.string()).stages.at(0).cap_wall_contact_share == Approx(20.0 / 100.0));
  c["CAP-pipe"] = c["CAP-wall"];
  c["MP-pipe"] = c["MP-wall"];
  c.erase("CAP-wall");
  c.erase("MP-wall");
  const fs::path before = scratch("names_before.json");
  std::ofstream(before) << j.dump();
  CHECK(load_dem_evidence(before.string()).stages.at(0).cap_wall_contact_share == Approx(20.0 / 100.0));
  fs::remove(now);
  fs::remove(before);
}
