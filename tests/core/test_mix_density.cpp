// The mix's absolute volumes and the concrete density (src/core/mix_density.hpp) against a hand
// calculation for B1 (Table 4 masses; densities of data/materials.csv).
#include <catch2/catch.hpp>

#include "src/core/errors.hpp"
#include "src/core/mix_density.hpp"
#include "src/io/tables.hpp"

using namespace pumpsim;
using Catch::Matchers::Contains;

namespace {
Mix b1() {
  Mix m;
  m.id = "B1";
  // Table 4, B1: water 193.6, cement 320, fly ash 150, slag 100, silica fume 35, fine 780,
  // coarse 1122, admixture 3.9 kg/m3 (sum 2704.5 kg)
  m.kg_per_m3 = {193.6, 320, 150, 100, 35, 780, 1122, 3.9};
  return m;
}
std::map<std::string, Material> table_densities() {
  // data/materials.csv: Table 1 binders, section 2.1.2 glass, assumed water and admixture
  std::map<std::string, Material> t;
  for (const auto& [name, rho] : std::map<std::string, double>{{"water", 1000},      {"cement", 3100},
                                                                {"fly_ash", 2780},    {"slag", 2810},
                                                                {"silica_fume", 2200}, {"fine_glass", 2487},
                                                                {"coarse_glass", 2530}, {"admixture", 1060}})
    t[name] = Material{name, rho, {}, {}, "test"};
  return t;
}
}  // namespace

TEST_CASE("Mix density: B1's absolute volumes by hand", "[core]") {
  const AbsoluteVolumes v = absolute_volumes(b1(), table_densities(), "materials.csv");
  // m / rho: 193.6/1000 = 0.193600, 320/3100 = 0.103226, 150/2780 = 0.053957, 100/2810 = 0.035587,
  // 35/2200 = 0.015909, 780/2487 = 0.313631, 1122/2530 = 0.443478, 3.9/1060 = 0.003679 m3
  CHECK(v.water == Approx(0.193600).epsilon(1e-6));
  CHECK(v.cement == Approx(0.103226).epsilon(1e-5));
  CHECK(v.fly_ash == Approx(0.053957).epsilon(1e-5));
  CHECK(v.slag == Approx(0.035587).epsilon(1e-5));
  CHECK(v.silica_fume == Approx(0.015909).epsilon(1e-5));
  CHECK(v.fine_aggregate == Approx(0.313631).epsilon(1e-5));
  CHECK(v.coarse_aggregate == Approx(0.443478).epsilon(1e-5));
  CHECK(v.admixture == Approx(0.003679).epsilon(1e-4));
  // binder and water 0.402279; paste + admixture 0.405958; all 1.163067 m3 (> 1 m3)
  CHECK(v.binder_and_water() == Approx(0.402279).epsilon(1e-5));
  CHECK(v.cement_paste() == Approx(0.405958).epsilon(1e-5));
  CHECK(v.total() == Approx(1.163067).epsilon(1e-6));
}

TEST_CASE("Mix density: B1 is its batch mass over its absolute volume, 2325.3 kg/m3", "[core]") {
  // 2704.5 kg / 1.163067 m3 = 2325.32 kg/m3, not the 2704.5 of the summed masses
  CHECK(concrete_density_kg_m3(b1(), table_densities(), "materials.csv") == Approx(2325.317).epsilon(1e-6));
  // The bundled tables give the same.
  const Mix bundled = find_mix(load_mixes(data_path("mixes.csv")), "B1");  // a copy: the table is a temporary
  CHECK(concrete_density_kg_m3(bundled, load_materials(data_path("materials.csv")),
                               data_path("materials.csv")) == Approx(2325.317).epsilon(1e-6));
}

TEST_CASE("Mix density: a constituent without a density is named, an absent one needs none", "[core]") {
  auto materials = table_densities();
  materials.erase("slag");
  try {
    absolute_volumes(b1(), materials, "my_materials.csv");
    FAIL("accepted a mix with slag but no slag density");
  } catch (const InputError& e) {
    CHECK(e.diagnostics().front().file == "my_materials.csv");
    CHECK_THAT(e.what(), Contains("material 'slag'"));
    CHECK_THAT(e.what(), Contains("mix B1"));
  }
  // Without slag in the mix, no slag density is needed: 2604.5 kg / (1.163067 - 0.035587) m3.
  Mix no_slag = b1();
  no_slag.kg_per_m3.slag = 0;
  CHECK(concrete_density_kg_m3(no_slag, materials, "my_materials.csv") ==
        Approx(2604.5 / (1.163067 - 0.035587)).epsilon(1e-5));
}

TEST_CASE("Mix density: other material names per constituent", "[core]") {
  auto materials = table_densities();
  materials["basalt"] = Material{"basalt", 2900, {}, {}, "test"};
  ConstituentMaterials names;
  names.coarse_aggregate = "basalt";
  // coarse 1122 / 2900 = 0.386897 in place of 0.443478: 1.163067 - 0.443478 + 0.386897 = 1.106486 m3
  CHECK(absolute_volumes(b1(), materials, "m.csv", names).total() == Approx(1.106486).epsilon(1e-5));
  CHECK(concrete_density_kg_m3(b1(), materials, "m.csv", names) == Approx(2704.5 / 1.106486).epsilon(1e-5));
}
