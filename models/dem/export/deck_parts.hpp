// Parts shared by the LIGGGHTS decks that pumpsim exports (liggghts.hpp: the pump case,
// liggghts_slump.hpp: the slump test): the ASCII STL writer and the block of material and
// pair-coefficient fixes (types 1 CAP, 2 MP, 3 and up the equipment's steel).
#pragma once
#include <fmt/format.h>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "models/dem/cases/dem_tables.hpp"
#include "models/dem/contact/mixing.hpp"
#include "models/dem/engine/vec3.hpp"
#include "models/dem/mix/contact_parameters.hpp"
#include "models/dem/mix/excess_paste.hpp"
#include "src/core/errors.hpp"

namespace pumpsim::dem {

struct Triangle {
  Vec3 a, b, c;
};

// Two triangles p00 p10 p11 and p00 p11 p01.
void add_quad(std::vector<Triangle>& t, const Vec3& p00, const Vec3& p10, const Vec3& p11, const Vec3& p01);

// An ASCII STL solid (normals from the vertices' order, right hand).
std::string stl(const std::string& name, const std::vector<Triangle>& tris);

// The deck's materials: the coarse glass for CAP, the fine glass for MP (section 2.1.2, at the
// EPT densities), the steel (section 2.3); every modulus times `modulus_scale`.
struct DeckMaterials {
  ElasticMaterial cap, mp, steel;
};
DeckMaterials deck_materials(const DemTables& tables, const ExcessPasteResult& ept, double modulus_scale);

// `fix m1 ... m6` (Young's moduli, Poisson ratios, restitution, friction, rolling friction, sjkr
// energy density matched to JKR) for `types` atom types: 1 CAP, 2 MP, 3..types steel; the pair
// coefficients of `contacts` (CAP-wall and MP-wall for every steel type). sjkr's R* from the
// representative radii: r_cap_m (CAP), r_mp_m (MP), a wall's infinite. `friction(i, j, mu)` may
// change a pair's sliding friction (the pump's lubricated pipe); `comment` goes before m3.
std::string pair_coefficient_fixes(int types, const MixContactParameters& contacts, const DeckMaterials& m,
                                   double r_cap_m, double r_mp_m, const std::string& comment,
                                   const std::function<double(int, int, double)>& friction = {});

// The imports of a deck's run (`pumpsim import liggghts`, `import liggghts-slump`):
// A run's file, whole; InputError (expected the output of an exported deck) when it cannot be opened.
std::string read_run_file(const std::string& path);
// The 1-based line of a byte offset.
int line_of_offset(const std::string& text, std::size_t offset);
// The whitespace-separated numbers of line `lineno` of `path`, strictly: InputError (file:line,
// expected a number) on a cell that is not a finite number as a whole.
std::vector<double> numbers_of_line(const std::string& line, const std::string& path, int lineno);
// DIR's pumpsim_case.json, parsed and checked to hold "format": `format` (written by `writer`).
nlohmann::json read_case_file(const std::string& path, const std::string& format, const std::string& writer);

// A field of pumpsim_case.json ("a.b" for a nested one) that must be there with the right type.
template <class T>
T field(const nlohmann::json& j, const std::string& file, const std::string& key) {
  const nlohmann::json* node = &j;
  std::string rest = key;
  for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1)) {
    const std::string part = rest.substr(0, dot);
    if (!node->contains(part)) throw InputError(file, 1, 0, fmt::format("expected the field '{}'", key));
    node = &(*node)[part];
  }
  if (!node->contains(rest)) throw InputError(file, 1, 0, fmt::format("expected the field '{}'", key));
  try {
    return (*node)[rest].get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError(file, 1, 0, fmt::format("the field '{}' has the wrong type", key));
  }
}

}  // namespace pumpsim::dem
