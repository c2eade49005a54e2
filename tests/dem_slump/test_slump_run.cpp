// A small slump test in the DEM (a 0.35-scale cone, a few hundred particles): the cone lifts, the
// concrete collapses, the spread grows monotonically and stops, no particle is lost or created.
#include <catch2/catch.hpp>
#include <string>
#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <utility>

#include "../dem_pump/run_pumpsim.hpp"
#include "models/dem/slump/comparison.hpp"
#include "models/dem/slump/slump_case.hpp"
#include "src/core/errors.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim;
using namespace pumpsim::dem;

namespace {
SlumpSpec small_spec() {
    SlumpSpec s;
    s.tables = pumpsim::testing::bundled_dem_tables();
    s.mix_id = "B1";
    s.cone = SlumpCone{}.scaled(0.35);  // 35 / 70 / 105 mm
    s.reduction.mp_diameter_m = 0.008;
    s.reduction.shear_modulus_scale = 0.001;
    s.lift_speed_m_s = 0.12;  // twice the standard's, to keep the test short
    s.max_flow_time_s = 3;
    s.progress = false;
    // The granular collapse without bonds, on the calibration's steel plate (the defaults' bonds and
    // moistened plate: the next test and the golden case; on the moistened plate the unbonded spheres
    // roll on for longer than this test's 3 s under the sanitizer's build).
    s.rest_bond_scale = 1;
    s.plate.friction_scale = 1;
    return s;
}
const SlumpResult& small_run() {
  static const SlumpResult r = run_slump(small_spec());
  return r;
}
bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}
}  // namespace

TEST_CASE("Slump run: a small cone collapses and its flow stops before the time limit", "[dem_slump]") {
  const SlumpResult& r = small_run();
  WARN("small slump: " << r.particles << " particles, fill " << r.fill_height_m * 1e3 << " mm, slump "
                       << r.slump_m * 1e3 << " mm, slump-flow " << r.flow.mean_m * 1e3 << " mm, "
                       << r.wall_time_s << " s");
  REQUIRE(r.particles >= 200);
  CHECK(r.particles <= 1000);
  CHECK(r.settled);
  // The fill reaches the rim (within one largest diameter, 17.9 mm for B1's CAP).
  CHECK(r.fill_height_m == Approx(0.105).margin(0.018));
  // It collapses: the top falls by more than a third of the cone's height, and spreads beyond the
  // cone's 70 mm base.
  CHECK(r.slump_m > 0.035);
  CHECK(r.flow.mean_m > 0.070 * 1.3);
  CHECK(r.flow_stopped);
  CHECK(r.history.back().rms_speed_m_s < 0.005);
  CHECK(r.cone_cleared_s > r.lift_start_s);
  CHECK(r.stages.found);
  CHECK(r.stages.lift_start_s <= r.stages.rapid_start_s);
  CHECK(r.stages.rapid_start_s <= r.stages.rapid_end_s);
  CHECK(r.stages.rapid_end_s <= r.stages.end_s);
}

TEST_CASE("Slump run: the default rest bonds hold the small cone's top (less than half the unbonded slump), some kept to the end", "[dem_slump]") {
  // The same fill and plate as the unbonded run: the bonds alone differ.
  SlumpSpec s = small_spec();
  s.rest_bond_scale = SlumpSpec{}.rest_bond_scale;
  REQUIRE(s.rest_bond_scale > 1);
  const SlumpResult bonded = run_slump(s);
  const SlumpResult& free = small_run();
  WARN("small slump with rest bonds x " << s.rest_bond_scale << ": " << bonded.slump_m * 1e3 << " mm against "
                                        << free.slump_m * 1e3 << " mm, " << bonded.bonded_pairs_at_end << " bonds left");
  CHECK(bonded.particles == free.particles);  // the same fill
  CHECK(bonded.slump_m < 0.5 * free.slump_m);
  CHECK(bonded.bonded_pairs_at_end > 0);
  CHECK(free.bonded_pairs_at_end == 0);
  CHECK(bonded.flow_stopped);
}

TEST_CASE("Slump run: the spread grows monotonically after the lift, within one MP diameter", "[dem_slump]") {
  // Tolerance: the continuous-mass edge can step back by at most one particle when a sphere at
  // the edge rolls away from the mass (8 mm, the MP diameter).
  const SlumpResult& r = small_run();
  double largest = 0;
  int samples = 0;
  for (const auto& s : r.history) {
    if (s.stage == SlumpStage::Settle) continue;
    CHECK(s.slump_flow_m >= largest - 0.008);
    largest = std::max(largest, s.slump_flow_m);
    ++samples;
  }
  CHECK(samples > 20);
  CHECK(r.flow.mean_m >= largest - 0.008);
  // And the top only falls (within one MP diameter).
  double lowest = 1;
  for (const auto& s : r.history) {
    if (s.stage == SlumpStage::Settle) continue;
    CHECK(s.top_height_m <= lowest + 0.008);
    lowest = std::min(lowest, s.top_height_m);
  }
}

TEST_CASE("Slump run: mass is kept, no particle below the plate, those off the plate counted", "[dem_slump]") {
  const SlumpResult& r = small_run();
  CHECK(r.generated == r.particles + r.struck_off);
  CHECK(r.particles == r.cap_particles + r.mp_particles);
  CHECK(r.particles_at_end == r.particles);
  CHECK(r.mass_at_end_kg == Approx(r.particle_mass_kg).epsilon(1e-12));
  CHECK(r.below_plate == 0);
  CHECK(r.off_plate == 0);  // a 1.5 m plate is far beyond a 0.35-scale spread
  CHECK(r.history.back().off_plate == r.off_plate);
}

TEST_CASE("Slump CLI: an unknown mix is refused with a usage error and nothing written", "[dem_slump]") {
  const std::string out = "/tmp/pumpsim_test_slump_cli_bad-" + std::to_string(::getpid());
  const auto run = run_pumpsim("dem slump --mix Z9 --out " + out);
  CHECK(run.exit_code == kExitUsage);
  CHECK(run.output.find("Z9") != std::string::npos);
  CHECK_FALSE(exists(out));
  const auto bad_flag = run_pumpsim("dem slump --mix B1 --lift-speed-m-s -1 --out " + out);
  CHECK(bad_flag.exit_code == kExitUsage);
  CHECK_FALSE(exists(out));
}

TEST_CASE("Slump plate: its friction and adhesion scales and its layer act on the plate only, not the cone",
          "[dem_slump]") {
  const auto tables = pumpsim::testing::bundled_dem_tables();
  const MixInputs inputs = tables->mix_inputs("B1");
  const ExcessPasteResult ept = excess_paste_of(inputs);
  const MixContactParameters contact = tables->contacts("B1");
  SlumpPlate plate;
  plate.friction_scale = 0.3;  // not the default (0.5)
  plate.surface_energy_scale = 0;
  plate.lubricating_layer = true;
  const MaterialSet m = mix_material_set(inputs, ept, contact, 0.01, plate);
  REQUIRE(m.walls.size() == 2);
  for (const auto& [phase, type] : {std::pair{kPhaseCap, PairType::CapWall}, std::pair{kPhaseMp, PairType::MpWall}}) {
    const InteractionCoefficients& cone = m.wall_pair(phase, kSlumpConeMaterial);
    const InteractionCoefficients& on_plate = m.wall_pair(phase, kSlumpPlateMaterial);
    CHECK(cone.static_friction == contact[type].static_friction);
    CHECK(cone.surface_energy_J_m2 == contact[type].surface_energy_J_m2);
    CHECK(on_plate.static_friction == 0.3 * contact[type].static_friction);
    CHECK(on_plate.surface_energy_J_m2 == 0.0);
    CHECK(on_plate.rolling_friction == contact[type].rolling_friction);
    // The layer: B1's tribometer values (Table 6: 12.2 Pa, 2.2 Pa.s) with e = 3 mm, on the plate alone.
    const LubricatingLayerLaw& law = m.wall_layer_table.at(phase * 2 + kSlumpPlateMaterial);
    CHECK(law.enabled);
    CHECK(law.yield_stress_Pa == Approx(12.2));
    CHECK(law.viscous_constant_Pa_s_m == Approx(2.2 / 0.003));
    CHECK_FALSE(m.wall_layer_table.at(phase * 2 + kSlumpConeMaterial).enabled);
  }
  // The defaults: the moistened plate's friction half the cone's (SlumpPlate), its adhesion the cone's, no layer.
  const MaterialSet d = mix_material_set(inputs, ept, contact, 0.01);
  for (int phase : {kPhaseCap, kPhaseMp}) {
    CHECK(d.wall_pair(phase, kSlumpPlateMaterial).static_friction ==
          0.5 * d.wall_pair(phase, kSlumpConeMaterial).static_friction);
    CHECK(d.wall_pair(phase, kSlumpPlateMaterial).surface_energy_J_m2 ==
          d.wall_pair(phase, kSlumpConeMaterial).surface_energy_J_m2);
  }
  CHECK(d.wall_layer_table.empty());
  plate.friction_scale = -1;
  CHECK_THROWS_AS(mix_material_set(inputs, ept, contact, 0.01, plate), UsageError);
}

TEST_CASE("Slump run: a dense fill packs denser than a poured one", "[dem_slump]") {
  // A half-scale cone (about 1,100 particles: the quarter-scale cone's walls leave too little core),
  // stopped just after the lift starts: the fill is measured at the strike-off. (The plate's
  // settings reach the plate alone: the test above; the layer on a plate against closed forms:
  // tests/dem/test_wall_layer.cpp; their effect on the full test: docs/dem-slump.md.)
  const auto run = [](bool dense) {
    SlumpSpec s;
    s.tables = pumpsim::testing::bundled_dem_tables();
    s.mix_id = "B1";
    s.cone = SlumpCone{}.scaled(0.5);
    s.reduction.shear_modulus_scale = 0.001;
    s.max_flow_time_s = 0.01;
    s.progress = false;
    s.dense_fill = dense;
    s.plate.friction_scale = 1;  // the calibration's steel, as measured below (the margin is thin on the
                                 // moistened plate in the sanitizer's build: 0.665 against 0.650)
    return run_slump(s);
  };
  const SlumpResult poured = run(false), dense = run(true);
  // Settled without friction and adhesion between particles, the fill packs denser (measured: core
  // solid fraction 0.687 against 0.649, 1,133 particles below the rim against 1,076).
  CHECK(dense.fill_bulk.core_solid_fraction > poured.fill_bulk.core_solid_fraction + 0.02);
  CHECK(dense.particles > poured.particles * 1.02);
  CHECK(dense.particles_at_end == dense.particles);
}
