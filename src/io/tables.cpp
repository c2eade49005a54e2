#include "src/io/tables.hpp"

#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/csv.hpp"
#include "src/io/number.hpp"

namespace pumpsim {

// The lubricating layer is the bulk's paste, without the coarse aggregate that gives the bulk its
// yield stress: tau0_LL above tau0 is not a concrete (and eq. (13) then exceeds its own no-slip
// ceiling). Refused, at the cell.
static void check_layer_yield_stress(const CheckedTable& t, const CsvRow& row, const Rheology& r) {
  if (!(r.tau0_ll_Pa > r.tau0_Pa)) return;
  const auto& cell = row.fields[static_cast<std::size_t>(t.index("tau0_ll_Pa"))];
  throw InputError(t.file(), cell.line, cell.column,
                   fmt::format("tau0_ll_Pa = {:g} exceeds the bulk's tau0_Pa = {:g}: the lubricating layer is the "
                               "bulk's paste without its coarse aggregate, so its yield stress cannot be the larger",
                               r.tau0_ll_Pa, r.tau0_Pa));
}

std::string data_dir() {
  if (const char* env = std::getenv("PUMPSIM_DATA_DIR"); env && *env) return env;
  return std::string(PUMPSIM_SOURCE_DIR) + "/data";
}

std::string data_path(const std::string& name) { return data_dir() + "/" + name; }

DataTables read_data_tables(const std::vector<std::string>& names, const std::map<std::string, std::string>& files) {
  DataTables out;
  for (const auto& name : names) {
    const auto given = files.find(name);
    const std::string file = given != files.end() ? given->second : data_path(name);
    out.set(name, {file, read_input_file(file)});
  }
  return out;
}

static std::vector<MeasuredCase> measurements_from_table(CsvTable table) {
  TableSchema schema;
  schema.what = "measurement table";
  schema.extra_numeric_columns = true;
  schema.extra_text_columns = true;  // a text column (pipe_line, operator, pump) is a grouping
  schema.key_columns = {"test_id", "section"};
  schema.columns = {
      text_column("test_id"),
      text_column("mix_id"),
      choice_column("section", {"horizontal", "vertical", "bend"}),
      // 1 mm floor as for --pipe-diameter-mm: a vanishing diameter overflowed Q / (pi R^2)
      number_column("diameter_mm", "inner pipe diameter, mm", 1, false, 2000),
      number_column("flow_m3h", "pumping flow rate, m3/h", 0, true, 1000),
      number_column("tau0_Pa", "yield stress of the bulk, Pa", 0),
      number_column("mu_Pas", "plastic viscosity of the bulk, Pa.s", 0, true),
      number_column("tau0_ll_Pa", "yield stress of the lubricating layer, Pa", 0),
      number_column("mu_ll_Pas", "plastic viscosity of the lubricating layer, Pa.s", 0, true),
      number_column("measured_MPa_per_m", "measured pressure loss per metre, MPa/m", 0, true, 100),
      optional_column(number_column("slump_mm", "slump, mm", 0, false, 350)),
      optional_column(number_column("density_kg_m3", "density of the fresh concrete, kg/m3", 0, true, 10000)),
      optional_column(number_column("e_ll_mm", "lubricating layer thickness, mm", 0, true, 50)),
      optional_column(number_column("bend_radius_m", "centreline radius of a bend row, m", 0, true, 100)),
      text_column("source", false),
  };
  const CheckedTable t = check_table(std::move(table), schema);
  const std::string& path = t.file();
  std::vector<MeasuredCase> out;
  std::vector<Diagnostic> errors;
  for (const auto& row : t.rows()) {
    MeasuredCase m;
    m.test_id = t.text(row, "test_id");
    m.mix_id = t.text(row, "mix_id");
    const std::string section = t.text(row, "section");
    m.section = section == "vertical" ? MeasuredSection::Vertical
                : section == "bend"   ? MeasuredSection::Bend
                                      : MeasuredSection::Horizontal;
    m.diameter_m = units::mm_to_m(t.required_number(row, "diameter_mm"));
    m.flow_m3_s = units::m3h_to_m3s(t.required_number(row, "flow_m3h"));
    m.rheology = {t.required_number(row, "tau0_Pa"), t.required_number(row, "mu_Pas"),
                  t.required_number(row, "tau0_ll_Pa"), t.required_number(row, "mu_ll_Pas")};
    check_layer_yield_stress(t, row, m.rheology);
    m.measured_Pa_per_m = units::mpa_to_pa(t.required_number(row, "measured_MPa_per_m"));
    if (auto v = t.number(row, "slump_mm")) m.slump_m = units::mm_to_m(*v);
    m.density_kg_m3 = t.number(row, "density_kg_m3");
    if (auto v = t.number(row, "e_ll_mm")) m.layer_thickness_m = units::mm_to_m(*v);
    m.bend_radius_m = t.number(row, "bend_radius_m");
    if (m.section == MeasuredSection::Bend && !m.bend_radius_m)
      errors.push_back({path, row.line, 0,
                        "a 'bend' row needs a value in column 'bend_radius_m' (centreline radius, m)"});
    m.source = t.text(row, "source");
    for (std::size_t k = 0; k < t.extra_columns().size(); ++k)
      if (const auto& cell = row.fields[static_cast<std::size_t>(t.extra_indices()[k])].text; !cell.empty())
        if (auto v = parse_number(cell)) m.covariates.emplace_hint(m.covariates.end(), t.extra_columns()[k], *v);
    for (std::size_t k = 0; k < t.extra_text_columns().size(); ++k)
      m.labels.emplace_hint(m.labels.end(), t.extra_text_columns()[k],
                            row.fields[static_cast<std::size_t>(t.extra_text_indices()[k])].text);
    m.file = path;
    m.line = row.line;
    out.push_back(std::move(m));
  }
  if (!errors.empty()) throw InputError(errors);
  return out;
}

std::vector<MeasuredCase> load_measurements(const std::string& path) {
  return measurements_from_table(read_csv(path));
}

std::vector<MeasuredCase> load_measurements_from_text(std::string_view text,
                                                      const std::string& name) {
  return measurements_from_table(parse_csv(text, name));
}

static std::vector<Mix> mixes_from_table(CsvTable table) {
  TableSchema schema;
  schema.what = "mix table";
  schema.key_columns = {"mix_id"};
  // At most 10000 kg in a cubic metre of concrete (steel is 7850 kg/m3): unbounded masses let
  // MixProportions::total() overflow to infinity.
  const auto kg = [](const char* name, const char* what) {
    return number_column(name, std::string(what) + ", kg per m3 of concrete", 0, false, 10000);
  };
  schema.columns = {
      text_column("mix_id"),
      text_column("group", false),
      number_column("w_c", "water-cement ratio", 0, true, 5),
      number_column("sand_rate", "sand rate (fine / all aggregate)", 0, false, 1),
      kg("water_kg_m3", "water"),
      kg("cement_kg_m3", "cement"),
      kg("fly_ash_kg_m3", "fly ash"),
      kg("slag_kg_m3", "slag"),
      kg("silica_fume_kg_m3", "silica fume"),
      kg("fine_aggregate_kg_m3", "fine aggregate"),
      kg("coarse_aggregate_kg_m3", "coarse aggregate"),
      kg("admixture_kg_m3", "admixture"),
      optional_column(number_column("slump_mm", "slump, mm", 0, false, 350)),
      optional_column(number_column("slump_flow_mm", "slump-flow, mm", 0, false, 1500)),
      number_column("tau0_Pa", "yield stress of the bulk, Pa", 0),
      number_column("mu_Pas", "plastic viscosity of the bulk, Pa.s", 0, true),
      number_column("tau0_ll_Pa", "yield stress of the lubricating layer, Pa", 0),
      number_column("mu_ll_Pas", "plastic viscosity of the lubricating layer, Pa.s", 0, true),
      optional_column(number_column("surface_energy_J_m2", "surface energy, J/m2", 0, false, 100)),
      text_column("source"),
  };
  const CheckedTable t = check_table(std::move(table), schema);
  std::vector<Mix> out;
  for (const auto& row : t.rows()) {
    Mix m;
    m.id = t.text(row, "mix_id");
    m.group = t.text(row, "group");
    m.water_cement_ratio = t.required_number(row, "w_c");
    m.sand_rate = t.required_number(row, "sand_rate");
    auto& p = m.kg_per_m3;
    p.water = t.required_number(row, "water_kg_m3");
    p.cement = t.required_number(row, "cement_kg_m3");
    p.fly_ash = t.required_number(row, "fly_ash_kg_m3");
    p.slag = t.required_number(row, "slag_kg_m3");
    p.silica_fume = t.required_number(row, "silica_fume_kg_m3");
    p.fine_aggregate = t.required_number(row, "fine_aggregate_kg_m3");
    p.coarse_aggregate = t.required_number(row, "coarse_aggregate_kg_m3");
    p.admixture = t.required_number(row, "admixture_kg_m3");
    if (auto v = t.number(row, "slump_mm")) m.slump_m = units::mm_to_m(*v);
    if (auto v = t.number(row, "slump_flow_mm")) m.slump_flow_m = units::mm_to_m(*v);
    m.rheology = {t.required_number(row, "tau0_Pa"), t.required_number(row, "mu_Pas"),
                  t.required_number(row, "tau0_ll_Pa"), t.required_number(row, "mu_ll_Pas")};
    check_layer_yield_stress(t, row, m.rheology);
    m.surface_energy_J_m2 = t.number(row, "surface_energy_J_m2");
    m.source = t.text(row, "source");
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<Mix> load_mixes(const std::string& path) { return mixes_from_table(read_csv(path)); }

std::vector<Mix> load_mixes_from_text(std::string_view text, const std::string& name) {
  return mixes_from_table(parse_csv(text, name));
}

static std::map<std::string, Material> materials_from_table(CsvTable table) {
  TableSchema schema;
  schema.what = "material table";
  schema.key_columns = {"material"};
  schema.columns = {
      text_column("material"),
      number_column("density_kg_m3", "density, kg/m3", 0, true, 30000),
      optional_column(number_column("shear_modulus_GPa", "shear modulus, GPa", 0, true, 1000)),
      optional_column(number_column("poisson_ratio", "Poisson's ratio", -1, true, 0.5)),
      text_column("source"),
  };
  const CheckedTable t = check_table(std::move(table), schema);
  std::map<std::string, Material> out;
  for (const auto& row : t.rows()) {
    Material m;
    m.name = t.text(row, "material");
    m.density_kg_m3 = t.required_number(row, "density_kg_m3");
    if (auto g = t.number(row, "shear_modulus_GPa")) m.shear_modulus_Pa = units::gpa_to_pa(*g);
    m.poisson_ratio = t.number(row, "poisson_ratio");
    m.source = t.text(row, "source");
    out.emplace(m.name, m);
  }
  return out;
}

std::map<std::string, Material> load_materials(const std::string& path) {
  return materials_from_table(read_csv(path));
}

std::map<std::string, Material> load_materials_from_text(std::string_view text, const std::string& name) {
  return materials_from_table(parse_csv(text, name));
}

static Grading grading_from_table(CsvTable table) {
  const std::string path = table.file;
  TableSchema schema;
  schema.what = "grading table";
  schema.key_columns = {"size_mm"};
  schema.columns = {
      number_column("size_mm", "particle diameter, mm", 0, true, 1000),
      number_column("volume_percent", "share of the volume, %", 0, false, 100),
      text_column("source"),
  };
  const CheckedTable t = check_table(std::move(table), schema);
  Grading g;
  double sum = 0;
  for (const auto& row : t.rows()) {
    const double percent = t.required_number(row, "volume_percent");
    g.push_back({units::mm_to_m(t.required_number(row, "size_mm")), percent / 100.0});
    sum += percent;
  }
  if (std::abs(sum - 100.0) > 0.5)
    throw InputError(path, 0, 0,
                     fmt::format("the column 'volume_percent' sums to {} %; expected 100 %", sum));
  return g;
}

Grading load_grading(const std::string& path) { return grading_from_table(read_csv(path)); }

Grading load_grading_from_text(std::string_view text, const std::string& name) {
  return grading_from_table(parse_csv(text, name));
}

static Circuit circuit_from_table(CsvTable table) {
  TableSchema schema;
  schema.what = "circuit table";
  schema.key_columns = {"section_id"};
  schema.columns = {
      text_column("section_id"),
      choice_column("kind", {"straight", "bend", "hose", "reducer", "valve"}),
      // Blank for a bend: its centreline arc, radius x angle.
      optional_column(number_column("length_m", "centreline length, m", 0, true, 1e5)),
      optional_column(number_column("bend_angle_deg", "bend angle, degrees", 0, true, 360)),
      optional_column(number_column("bend_radius_m", "centreline bend radius, m", 0, true, 1e3)),
      number_column("rise_m", "height gained along the section, m", -1e4, false, 1e4),
      number_column("diameter_mm", "inner diameter, mm", 1, false, 2000),  // 1 mm floor as above
      // Reducers only: the inlet (larger) diameter; diameter_mm is the outlet.
      optional_column(number_column("diameter_in_mm", "inlet inner diameter of a reducer, mm", 1, false, 2000)),
      text_column("label", false),
      text_column("source"),
  };
  const CheckedTable t = check_table(std::move(table), schema);
  const std::string& path = t.file();
  Circuit c;
  c.id = path;
  std::vector<Diagnostic> errors;
  for (const auto& row : t.rows()) {
    PipeSection s;
    const std::string kind = t.text(row, "kind");
    s.kind = kind == "bend"      ? SectionKind::Bend
             : kind == "hose"    ? SectionKind::Hose
             : kind == "reducer" ? SectionKind::Reducer
             : kind == "valve"   ? SectionKind::Valve
                                 : SectionKind::Straight;
    const auto length = t.number(row, "length_m");
    s.rise_m = t.required_number(row, "rise_m");
    s.diameter_m = units::mm_to_m(t.required_number(row, "diameter_mm"));
    s.label = t.text(row, "label");
    if (s.label.empty()) s.label = t.text(row, "kind");
    const auto cell = [&](const char* column) -> const CsvField& {
      return row.fields[static_cast<std::size_t>(t.index(column))];
    };
    const auto inlet = t.number(row, "diameter_in_mm");
    if (s.kind == SectionKind::Reducer) {
      if (!inlet) {
        errors.push_back({path, row.line, 0, "a reducer needs 'diameter_in_mm', its inlet (larger) diameter"});
        continue;
      }
      s.diameter_in_m = units::mm_to_m(*inlet);
      if (!(s.diameter_in_m > s.diameter_m))
        errors.push_back({path, cell("diameter_in_mm").line, cell("diameter_in_mm").column,
                          fmt::format("a reducer's inlet diameter_in_mm = {} must be larger than its outlet "
                                      "diameter_mm = {}", *inlet, units::m_to_mm(s.diameter_m))});
    } else if (inlet) {
      errors.push_back({path, cell("diameter_in_mm").line, cell("diameter_in_mm").column,
                        "diameter_in_mm is for reducers only: leave it blank"});
    }
    if (!length && !s.is_bend()) {
      errors.push_back({path, row.line, 0,
                        fmt::format("a {} needs 'length_m' (only a bend's may be left blank: radius x angle)", kind)});
      continue;
    }
    s.length_m = length.value_or(0.0);
    if (length && std::abs(s.rise_m) > s.length_m * (1 + 1e-9) + 1e-12)
      errors.push_back({path, cell("rise_m").line, cell("rise_m").column,
                        fmt::format("rise_m = {} is larger than the section's length {} m", s.rise_m,
                                    s.length_m)});
    if (s.is_bend()) {
      const auto angle = t.number(row, "bend_angle_deg");
      const auto radius = t.number(row, "bend_radius_m");
      if (!angle || !radius) {
        errors.push_back({path, row.line, 0,
                          "a bend needs 'bend_angle_deg' and 'bend_radius_m' values"});
        continue;
      }
      s.bend_angle_rad = units::deg_to_rad(*angle);
      s.bend_radius_m = *radius;
      const double arc = s.bend_angle_rad * s.bend_radius_m;
      if (!length) {
        s.length_m = arc;
        if (std::abs(s.rise_m) > s.length_m * (1 + 1e-9) + 1e-12)
          errors.push_back({path, cell("rise_m").line, cell("rise_m").column,
                            fmt::format("rise_m = {} is larger than the bend's arc {:.4f} m", s.rise_m, arc)});
      } else if (std::abs(arc - s.length_m) > 0.01 * arc)
        errors.push_back({path, cell("length_m").line, cell("length_m").column,
                          fmt::format("a bend's length_m must be its centreline arc, radius x angle "
                                      "= {:.4f} m; got {} m",
                                      arc, s.length_m)});
      if (s.bend_radius_m < s.radius_m())
        errors.push_back({path, cell("bend_radius_m").line, cell("bend_radius_m").column,
                          fmt::format("bend radius {} m is smaller than the pipe radius {} m",
                                      s.bend_radius_m, s.radius_m())});
    }
    c.sections.push_back(s);
  }
  if (!errors.empty()) throw InputError(errors);
  return c;
}

Circuit load_circuit(const std::string& path) { return circuit_from_table(read_csv(path)); }

Circuit load_circuit_from_text(std::string_view text, const std::string& name) {
  return circuit_from_table(parse_csv(text, name));
}

std::vector<ReferencePrediction> load_reference_predictions(const std::string& path) {
  TableSchema schema;
  schema.what = "reference prediction table";
  schema.key_columns = {"test_id", "reference"};
  schema.columns = {
      text_column("test_id"),
      text_column("mix_id"),
      number_column("flow_m3h", "pumping flow rate, m3/h", 0, true, 1000),
      text_column("reference"),
      number_column("predicted_MPa_per_m", "predicted pressure loss per metre, MPa/m", 0, false, 100),
      text_column("source"),
  };
  const CheckedTable t = load_table(path, schema);
  std::vector<ReferencePrediction> out;
  for (const auto& row : t.rows())
    out.push_back({t.text(row, "test_id"), t.text(row, "mix_id"),
                   units::m3h_to_m3s(t.required_number(row, "flow_m3h")), t.text(row, "reference"),
                   units::mpa_to_pa(t.required_number(row, "predicted_MPa_per_m")),
                   t.text(row, "source")});
  return out;
}

std::vector<SlumpReference> load_slump_references(const std::string& path) {
  TableSchema schema;
  schema.what = "slump reference table";
  schema.key_columns = {"mix_id", "reference"};
  schema.columns = {
      text_column("mix_id"),
      text_column("reference"),
      number_column("slump_mm", "slump, mm", 0, false, 350),
      number_column("slump_flow_mm", "slump-flow, mm", 0, false, 1500),
      text_column("source"),
  };
  const CheckedTable t = load_table(path, schema);
  std::vector<SlumpReference> out;
  for (const auto& row : t.rows())
    out.push_back({t.text(row, "mix_id"), t.text(row, "reference"),
                   units::mm_to_m(t.required_number(row, "slump_mm")),
                   units::mm_to_m(t.required_number(row, "slump_flow_mm")), t.text(row, "source")});
  return out;
}

const Mix& find_mix(const std::vector<Mix>& mixes, const std::string& id) {
  std::vector<std::string> ids;
  for (const auto& m : mixes) {
    if (m.id == id) return m;
    ids.push_back(m.id);
  }
  throw UsageError(fmt::format("unknown mix '{}'; the mix table has: {}", id, fmt::join(ids, ", ")));
}

const Material& find_material(const std::map<std::string, Material>& materials,
                              const std::string& name) {
  const auto it = materials.find(name);
  if (it == materials.end())
    throw InputError(data_path("materials.csv"), 0, 0,
                     fmt::format("no material '{}' in the material table", name));
  return it->second;
}

}  // namespace pumpsim
