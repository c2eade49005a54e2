#include "models/dem/export/deck_parts.hpp"

#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <utility>

#include "models/dem/cases/calibration.hpp"
#include "models/dem/export/liggghts.hpp"

namespace pumpsim::dem {

void add_quad(std::vector<Triangle>& t, const Vec3& p00, const Vec3& p10, const Vec3& p11, const Vec3& p01) {
  t.push_back({p00, p10, p11});
  t.push_back({p00, p11, p01});
}

std::string stl(const std::string& name, const std::vector<Triangle>& tris) {
  std::string out = "solid " + name + "\n";
  for (const auto& t : tris) {
    const Vec3 n = normalized(cross(t.b - t.a, t.c - t.a));
    out += fmt::format("facet normal {:.9g} {:.9g} {:.9g}\n outer loop\n", n.x, n.y, n.z);
    for (const Vec3* v : {&t.a, &t.b, &t.c})
      out += fmt::format("  vertex {:.9g} {:.9g} {:.9g}\n", v->x, v->y, v->z);
    out += " endloop\nendfacet\n";
  }
  return out + "endsolid " + name + "\n";
}

DeckMaterials deck_materials(const DemTables& tables, const ExcessPasteResult& ept, double modulus_scale) {
  const ElasticMaterial steel = paper_steel(tables);
  return {scaled_material(paper_glass(tables), modulus_scale, ept.cap_density_kg_m3),
          scaled_material(paper_fine_glass(tables), modulus_scale, ept.mp_density_kg_m3),
          scaled_material(steel, modulus_scale, steel.density_kg_m3)};
}

std::string pair_coefficient_fixes(int types, const MixContactParameters& c, const DeckMaterials& m, double r_cap_m,
                                   double r_mp_m, const std::string& comment,
                                   const std::function<double(int, int, double)>& friction) {
  const auto coef = [&](int i, int j) -> const InteractionCoefficients& {
    if (i > j) std::swap(i, j);
    if (i == 1 && j == 1) return c[PairType::CapCap];
    if (i == 1 && j == 2) return c[PairType::MpCap];
    if (i == 2 && j == 2) return c[PairType::MpMp];
    if (i == 1 && j >= 3) return c[PairType::CapWall];
    if (i == 2 && j >= 3) return c[PairType::MpWall];
    return c[PairType::CapWall];  // wall-wall: never used
  };
  const auto mat = [&](int i) -> const ElasticMaterial& { return i == 1 ? m.cap : i == 2 ? m.mp : m.steel; };
  const auto radius = [&](int i) { return i == 1 ? r_cap_m : i == 2 ? r_mp_m : 0.0; };
  const auto matrix = [&](auto value) {
    std::string s;
    for (int i = 1; i <= types; ++i) {
      s += " &\n   ";
      for (int j = 1; j <= types; ++j) s += fmt::format(" {:.6g}", value(i, j));
    }
    return s;
  };
  const auto ced = [&](int i, int j) {
    const double rs = effective_radius(radius(i) > 0 ? radius(i) : radius(j),
                                       radius(i) > 0 && radius(j) > 0 ? radius(j) : 0.0);
    return sjkr_energy_density_matching_jkr(coef(i, j).surface_energy_J_m2, rs,
                                            effective_youngs_modulus(mat(i), mat(j)));
  };
  std::string out = "fix m1 all property/global youngsModulus peratomtype";
  for (int i = 1; i <= types; ++i) out += fmt::format(" {:.6g}", mat(i).youngs_modulus_Pa);
  out += "\nfix m2 all property/global poissonsRatio peratomtype";
  for (int i = 1; i <= types; ++i) out += fmt::format(" {}", mat(i).poisson_ratio);
  out += "\n" + comment;
  out += fmt::format("fix m3 all property/global coefficientRestitution peratomtypepair {}", types) +
         matrix([&](int i, int j) { return coef(i, j).restitution; }) + "\n";
  out += fmt::format("fix m4 all property/global coefficientFriction peratomtypepair {}", types) +
         matrix([&](int i, int j) {
           const double mu = coef(i, j).static_friction;
           return friction ? friction(i, j, mu) : mu;
         }) +
         "\n";
  out += fmt::format("fix m5 all property/global coefficientRollingFriction peratomtypepair {}", types) +
         matrix([&](int i, int j) { return coef(i, j).rolling_friction; }) + "\n";
  out += "# sjkr energy density (J/m3) matching EDEM's JKR pull-off 1.5 pi gamma R* at the zero-load contact radius\n";
  out += fmt::format("fix m6 all property/global cohesionEnergyDensity peratomtypepair {}", types) + matrix(ced) +
         "\n\n";
  return out;
}

std::string read_run_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the file (expected the output of an exported LIGGGHTS deck)");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int line_of_offset(const std::string& text, std::size_t offset) {
  int line = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

std::vector<double> numbers_of_line(const std::string& line, const std::string& path, int lineno) {
  std::istringstream cells(line);
  std::vector<double> x;
  std::string cell;
  while (cells >> cell) {
    char* end = nullptr;
    const double value = std::strtod(cell.c_str(), &end);
    if (end == cell.c_str() || *end != '\0' || !std::isfinite(value))
      throw InputError(path, lineno, 0, fmt::format("expected a number, got '{}'", cell));
    x.push_back(value);
  }
  return x;
}

nlohmann::json read_case_file(const std::string& path, const std::string& format, const std::string& writer) {
  const std::string text = read_run_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, line_of_offset(text, e.byte), 0, fmt::format("expected JSON (pumpsim_case.json of `{}`)", writer));
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != format)
    throw InputError(path, 1, 0, fmt::format("expected \"format\": \"{}\" (written by `{}`)", format, writer));
  return j;
}

}  // namespace pumpsim::dem
