// Excess Paste Theory (Hao et al. 2021, eqs. 4-12) against hand calculations.
#include <catch2/catch.hpp>
#include <cmath>

#include "models/dem/mix/excess_paste.hpp"
#include "models/dem/mix/mix_inputs.hpp"
#include "models/dem/mix/particle_classes.hpp"
#include "src/core/errors.hpp"
#include "tests/dem_pump/run_pumpsim.hpp"
#include "tests/bundled_tables.hpp"

using namespace pumpsim;
using namespace pumpsim::dem;

namespace {
// B1 by hand (Table 4 masses over the densities of data/materials.csv), m^3 per batch.
constexpr double kB1Coarse = 1122.0 / 2530.0;
constexpr double kB1Fine = 780.0 / 2487.0;
constexpr double kB1Paste = 193.6 / 1000.0 + 320.0 / 3100.0 + 150.0 / 2780.0 + 100.0 / 2810.0 +
                            35.0 / 2200.0 + 3.9 / 1060.0;
constexpr double kB1Total = kB1Coarse + kB1Fine + kB1Paste;

Grading single_size(double d) { return {{d, 1.0}}; }
}  // namespace

TEST_CASE("EPT: B1 volumes are Table 4 over the densities, scaled to the absolute total", "[dem_pump]") {
  const MixInputs in = pumpsim::testing::bundled_dem_tables()->mix_inputs("B1");
  CHECK(in.volumes.absolute_total_m3 == Approx(kB1Total).epsilon(1e-12));
  CHECK(in.volumes.absolute_total_m3 == Approx(1.1631).margin(1e-4));  // the > 1 m^3 of the brief
  CHECK(in.volumes.coarse_aggregate == Approx(kB1Coarse / kB1Total).epsilon(1e-12));
  CHECK(in.volumes.fine_aggregate == Approx(kB1Fine / kB1Total).epsilon(1e-12));
  CHECK(in.volumes.cement_paste == Approx(kB1Paste / kB1Total).epsilon(1e-12));
  CHECK(in.volumes.coarse_aggregate + in.volumes.fine_aggregate + in.volumes.cement_paste ==
        Approx(1.0).epsilon(1e-14));
  const double mass = 193.6 + 320 + 150 + 100 + 35 + 780 + 1122 + 3.9;
  CHECK(in.volumes.concrete_density_kg_m3 == Approx(mass / kB1Total).epsilon(1e-12));
}

TEST_CASE("EPT eqs. 5, 6, 11, 12: void paste, excess paste, CAP and mortar volumes of B1", "[dem_pump]") {
  const MixInputs in = pumpsim::testing::bundled_dem_tables()->mix_inputs("B1");
  const double zeta = 0.64;
  const auto r = excess_paste_of(in, zeta);
  const double va = kB1Coarse / kB1Total, vp = kB1Paste / kB1Total;
  const double vpv = (1 / 0.64 - 1) * va;  // 0.5625 V_a
  CHECK(r.V_a == Approx(va).epsilon(1e-12));
  CHECK(r.V_pv == Approx(0.5625 * va).epsilon(1e-12));
  CHECK(r.V_pex == Approx(vp - vpv).epsilon(1e-12));
  CHECK(r.V_c == Approx(va + vp - vpv).epsilon(1e-12));
  CHECK(r.V_m == Approx(1 - va - vp + vpv).epsilon(1e-12));
  // With V_t = V_a + V_fine + V_p, the mortar particles hold the fine aggregate and the void paste.
  CHECK(r.V_m == Approx(kB1Fine / kB1Total + vpv).epsilon(1e-12));
  // Mass is shared without loss: rho_CAP V_c + rho_MP V_m = rho_concrete.
  CHECK(r.cap_density_kg_m3 * r.V_c + r.mp_density_kg_m3 * r.V_m ==
        Approx(in.volumes.concrete_density_kg_m3).epsilon(1e-12));
}

TEST_CASE("EPT eq. 8: the proportional layer found by root finding equals the closed form", "[dem_pump]") {
  const MixInputs in = pumpsim::testing::bundled_dem_tables()->mix_inputs("B1");
  const auto r = excess_paste_of(in, 0.64);
  // (1 + phi)^3 = 1 + V_pex / V_a, by hand for B1 at zeta = 0.64.
  const double closed = std::cbrt(1 + r.V_pex / r.V_a) - 1;
  CHECK(r.phi_pex == Approx(closed).epsilon(1e-10));
  CHECK(r.phi_pex == Approx(0.1060).margin(5e-4));
  CHECK(std::abs(r.eq8_residual_solution) < 1e-10);
  // CAP 16 mm = 16 (1 + phi) mm
  CHECK(r.cap_diameters_m.back() == Approx(0.016 * (1 + closed)).epsilon(1e-10));
}

TEST_CASE("EPT eq. 8: the uniform layer of one size is R phi, and eq. 8 holds for the grading", "[dem_pump]") {
  // One size: 4/3 pi N ((R + d)^3 - R^3) = V_pex with N R^3 4/3 pi = V_a gives d = R (cbrt(1 + V_pex/V_a) - 1).
  const double d = solve_layer_eq8(single_size(0.010), 0.4, 0.1, LayerModel::Uniform);
  CHECK(d == Approx(0.005 * (std::cbrt(1.25) - 1)).epsilon(1e-10));
  const MixInputs in = pumpsim::testing::bundled_dem_tables()->mix_inputs("B1");
  const auto r = excess_paste_of(in, 0.64, PasteDefinition::CementPaste, LayerModel::Uniform);
  CHECK(std::abs(r.eq8_residual_solution) < 1e-10);
  // a uniform layer is thicker than the proportional one on the small sizes, thinner on the large
  const auto p = excess_paste_of(in, 0.64);
  CHECK(r.uniform_delta_m > 0.003 * p.phi_pex);
  CHECK(r.uniform_delta_m < 0.008 * p.phi_pex);
}

TEST_CASE("EPT eq. 10 as printed does not satisfy eq. 8", "[dem_pump]") {
  const MixInputs in = pumpsim::testing::bundled_dem_tables()->mix_inputs("B1");
  const auto r = excess_paste_of(in, 0.64);
  // 1 - cbrt(1 - V_p / V_a), by hand: V_p / V_a = 0.3490 / 0.3813 = 0.9153
  const double printed = 1 - std::cbrt(1 - r.V_p / r.V_a);
  CHECK(r.phi_pex_eq10_printed == Approx(printed).epsilon(1e-12));
  CHECK(r.phi_pex_eq10_printed == Approx(0.561).margin(2e-3));
  // eq. (8) with that phi over-fills the layers: V_a((1 + phi)^3 - 1) vs V_pex
  const double eq8_with_printed = r.V_a * (std::pow(1 + printed, 3) - 1);
  CHECK(r.eq8_residual_eq10_printed == Approx(eq8_with_printed / r.V_pex - 1).epsilon(1e-9));
  CHECK(r.eq8_residual_eq10_printed > 1.0);  // more than twice the excess paste
  // Even with V_pex in place of V_p the printed form differs from the eq. (8) root.
  CHECK(std::abs(r.phi_pex_eq10_with_excess - r.phi_pex) > 0.02);
  // Mixes with more paste than aggregate (B2: V_p > V_a) make the printed cube root negative.
  const auto b2 = excess_paste_of(pumpsim::testing::bundled_dem_tables()->mix_inputs("B2"), 0.64);
  CHECK(b2.V_p > b2.V_a);
  CHECK(b2.phi_pex_eq10_printed > 1.0);
}

TEST_CASE("EPT zeta: Desmond-Weeks gives 0.634 for one size and 0.6605 for Table 2", "[dem_pump]") {
  CHECK(random_close_packing_desmond_weeks(single_size(0.01)).zeta == Approx(0.634).epsilon(1e-12));
  const MixInputs in = pumpsim::testing::bundled_dem_tables()->mix_inputs("B1");
  // Table 2 by number (n_i ~ f_i / d_i^3): mean 8.310 mm, std 2.348 mm, skewness 1.157 (by hand).
  CHECK(in.default_packing.polydispersity == Approx(0.28256).margin(1e-4));
  CHECK(in.default_packing.skewness == Approx(1.1570).margin(1e-3));
  CHECK(in.default_packing.zeta == Approx(0.6605).margin(1e-4));
}

TEST_CASE("EPT zeta: a packing too loose for the paste is refused, naming zeta", "[dem_pump]") {
  const MixInputs a1 = pumpsim::testing::bundled_dem_tables()->mix_inputs("A1");
  // A1: V_pv = (1/0.6 - 1) 0.4261 = 0.284 > V_p = 0.2726
  CHECK_THROWS_AS(excess_paste_of(a1, 0.60), InfeasibleError);
  CHECK_NOTHROW(excess_paste_of(a1, 0.66));
  CHECK_THROWS_AS(excess_paste_of(a1, 1.2), UsageError);
}

TEST_CASE("EPT particles: counts fill the solid volume, CAP:MP as V_c:V_m", "[dem_pump]") {
  const auto r = excess_paste_of(pumpsim::testing::bundled_dem_tables()->mix_inputs("B1"));
  const auto classes = particle_classes(r, 0.004);
  REQUIRE(classes.size() == 11);
  const double solid = 0.58 * 7.343e-3;
  const auto n = particle_counts(classes, solid);
  double cap = 0, mp = 0;
  for (size_t i = 0; i < classes.size(); ++i) {
    const double v = static_cast<double>(n[i]) * M_PI / 6 * std::pow(classes[i].diameter_m, 3);
    (classes[i].kind == ParticleKind::CAP ? cap : mp) += v;
  }
  // rounding to whole particles: at most half a particle per class
  CHECK(cap + mp == Approx(solid).epsilon(0.01));
  CHECK(cap / (cap + mp) == Approx(r.V_c).epsilon(0.01));
  // MP count by hand: V_m * solid / (pi/6 * 0.004^3)
  CHECK(n.back() == std::lround(r.V_m * solid / (M_PI / 6 * 6.4e-8)));
}

TEST_CASE("EPT CLI: mix volumes shows eq. 8 next to eq. 10 and refuses an unknown mix", "[dem_pump]") {
  const auto ok = run_pumpsim("mix volumes --mix B1");
  CHECK(ok.exit_code == 0);
  CHECK(ok.output.find("satisfying eq. (8) by root finding: phi_pex = 0.1191") != std::string::npos);
  CHECK(ok.output.find("eq. (10) as printed, 1 - cbrt(1 - V_p/V_a) = 0.5610") != std::string::npos);
  CHECK(ok.output.find("Sensitivity to zeta") != std::string::npos);
  const auto bad = run_pumpsim("mix volumes --mix Z9");
  CHECK(bad.exit_code == 2);
  const auto bad_zeta = run_pumpsim("mix volumes --mix B1 --zeta 1.5");
  CHECK(bad_zeta.exit_code == 2);
}
