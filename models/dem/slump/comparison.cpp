#include "models/dem/slump/comparison.hpp"

#include <cmath>
#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/csv.hpp"

namespace pumpsim::dem {

std::optional<double> SlumpComparisonRow::paper_dem_error_percent() const {
  if (!paper_dem_m) return std::nullopt;
  return 100 * (*paper_dem_m - measured_m) / measured_m;
}

std::vector<SlumpComparisonRow> comparison_rows(const SlumpRunFigures& run, const Mix& mix,
                                                const std::vector<SlumpReference>& paper) {
  if (!mix.slump_m || !mix.slump_flow_m)
    throw InputError(data_path("mixes.csv"), 0, 0,
                     fmt::format("mix '{}' has no measured slump_mm and slump_flow_mm (Table 5)", mix.id));
  const SlumpReference* reference = nullptr;
  for (const auto& p : paper)
    if (p.mix_id == mix.id && p.reference == "paper_dem") reference = &p;
  const auto& k = mix.kg_per_m3;
  SlumpComparisonRow base;
  base.mix_id = mix.id;
  base.particles = run.particles;
  base.mp_diameter_m = run.mp_diameter_m;
  base.shear_modulus_scale = run.shear_modulus_scale;
  base.seed = run.seed;
  base.flow_stopped = run.flow_stopped;
  base.coarse_aggregate_kg_m3 = k.coarse_aggregate;
  base.binder_kg_m3 = k.cement + k.fly_ash + k.slag + k.silica_fume;
  base.water_kg_m3 = k.water;
  base.w_c = mix.water_cement_ratio;
  base.surface_energy_J_m2 = mix.surface_energy_J_m2;
  base.source = reference ? "measured: Table 5; paper_dem: Table 8; pumpsim_dem: pumpsim dem slump"
                          : "measured: Table 5; pumpsim_dem: pumpsim dem slump";
  SlumpComparisonRow slump = base, flow = base;
  slump.quantity = "slump";
  slump.measured_m = *mix.slump_m;
  slump.pumpsim_dem_m = run.slump_m;
  flow.quantity = "slump_flow";
  flow.measured_m = *mix.slump_flow_m;
  flow.pumpsim_dem_m = run.slump_flow_m;
  if (reference) {
    slump.paper_dem_m = reference->slump_m;
    flow.paper_dem_m = reference->slump_flow_m;
  }
  return {slump, flow};
}

namespace {
std::string optional_mm(const std::optional<double>& v, int decimals) {
  return v ? fmt::format("{:.{}f}", units::m_to_mm(*v), decimals) : std::string();
}
std::string optional_number(const std::optional<double>& v, int decimals) {
  return v ? fmt::format("{:.{}f}", *v, decimals) : std::string();
}
}  // namespace

std::string comparison_csv(const std::vector<SlumpComparisonRow>& rows) {
  std::string out =
      "# Slump test: measured (Table 5), the paper's DEM (Table 8) and pumpsim's DEM (pumpsim dem slump), one row per\n"
      "# mix and quantity; errors are (DEM - measured) / measured. Schema: README section dem-slump.\n"
      "mix_id,quantity,measured_mm,paper_dem_mm,pumpsim_dem_mm,pumpsim_error_percent,paper_dem_error_percent,"
      "particles,mp_diameter_mm,shear_modulus_scale,seed,flow_stopped,coarse_aggregate_kg_m3,binder_kg_m3,"
      "water_kg_m3,w_c,surface_energy_J_m2,source\n";
  for (const auto& r : rows)
    out += fmt::format("{},{},{:.1f},{},{:.1f},{:.2f},{},{},{:g},{:g},{},{},{:g},{:g},{:g},{:g},{},\"{}\"\n", r.mix_id,
                       r.quantity, units::m_to_mm(r.measured_m), optional_mm(r.paper_dem_m, 1),
                       units::m_to_mm(r.pumpsim_dem_m), r.pumpsim_error_percent(),
                       optional_number(r.paper_dem_error_percent(), 2), r.particles, units::m_to_mm(r.mp_diameter_m),
                       r.shear_modulus_scale, r.seed, r.flow_stopped ? 1 : 0, r.coarse_aggregate_kg_m3,
                       r.binder_kg_m3, r.water_kg_m3, r.w_c, optional_number(r.surface_energy_J_m2, 3), r.source);
  return out;
}

namespace {
ColumnSpec number_column(const std::string& name, const std::string& meaning, double min, double max,
                         bool blank_ok = false) {
  ColumnSpec c;
  c.name = name;
  c.meaning = meaning;
  c.min = min;
  c.max = max;
  c.blank_ok = blank_ok;
  return c;
}
}  // namespace

std::vector<SlumpComparisonRow> load_slump_comparison(const std::string& path) {
  TableSchema schema;
  schema.what = "slump comparison table";
  schema.key_columns = {"mix_id", "quantity"};
  ColumnSpec mix;
  mix.name = "mix_id";
  mix.type = ColumnType::Text;
  ColumnSpec quantity;
  quantity.name = "quantity";
  quantity.type = ColumnType::Choice;
  quantity.choices = {"slump", "slump_flow"};
  ColumnSpec source;
  source.name = "source";
  source.type = ColumnType::Text;
  schema.columns = {
      mix, quantity,
      number_column("measured_mm", "measured slump or slump-flow, mm", 0, 2000),
      number_column("paper_dem_mm", "the paper's DEM result, mm (blank if none)", 0, 2000, false),
      number_column("pumpsim_dem_mm", "pumpsim's DEM result, mm", 0, 2000),
      number_column("pumpsim_error_percent", "relative error of pumpsim's DEM, %", -1e4, 1e4),
      number_column("paper_dem_error_percent", "relative error of the paper's DEM, % (blank if none)", -1e4, 1e4, false),
      number_column("particles", "particles of the run", 0, 1e9),
      number_column("mp_diameter_mm", "mortar particle diameter, mm", 0, 100),
      number_column("shear_modulus_scale", "factor on the shear moduli", 0, 1),
      number_column("seed", "random seed", 0, 1e15),
      number_column("flow_stopped", "1 when the flow stopped before the time limit", 0, 1),
      number_column("coarse_aggregate_kg_m3", "coarse aggregate, kg/m3", 0, 5000),
      number_column("binder_kg_m3", "binder, kg/m3", 0, 5000),
      number_column("water_kg_m3", "water, kg/m3", 0, 5000),
      number_column("w_c", "water-cement ratio", 0, 10),
      number_column("surface_energy_J_m2", "surface energy, J/m2 (blank if none)", 0, 100, false),
      source,
  };
  const CheckedTable t = load_table(path, schema);
  std::vector<SlumpComparisonRow> rows;
  for (const auto& row : t.rows()) {
    SlumpComparisonRow r;
    r.mix_id = t.text(row, "mix_id");
    r.quantity = t.text(row, "quantity");
    r.measured_m = units::mm_to_m(t.required_number(row, "measured_mm"));
    if (auto v = t.number(row, "paper_dem_mm")) r.paper_dem_m = units::mm_to_m(*v);
    r.pumpsim_dem_m = units::mm_to_m(t.required_number(row, "pumpsim_dem_mm"));
    r.particles = std::lround(t.required_number(row, "particles"));
    r.mp_diameter_m = units::mm_to_m(t.required_number(row, "mp_diameter_mm"));
    r.shear_modulus_scale = t.required_number(row, "shear_modulus_scale");
    r.seed = std::lround(t.required_number(row, "seed"));
    r.flow_stopped = t.required_number(row, "flow_stopped") > 0.5;
    r.coarse_aggregate_kg_m3 = t.required_number(row, "coarse_aggregate_kg_m3");
    r.binder_kg_m3 = t.required_number(row, "binder_kg_m3");
    r.water_kg_m3 = t.required_number(row, "water_kg_m3");
    r.w_c = t.required_number(row, "w_c");
    r.surface_energy_J_m2 = t.number(row, "surface_energy_J_m2");
    r.source = t.text(row, "source");
    rows.push_back(r);
  }
  return rows;
}

std::vector<SlumpErrorSummary> summarize_errors(const std::vector<SlumpComparisonRow>& rows) {
  std::vector<SlumpErrorSummary> out;
  for (const char* q : {"slump", "slump_flow"}) {
    SlumpErrorSummary s;
    s.quantity = q;
    for (const auto& r : rows) {
      if (r.quantity != q) continue;
      ++s.n;
      s.pumpsim_mape_percent += std::fabs(r.pumpsim_error_percent());
      s.pumpsim_bias_percent += r.pumpsim_error_percent();
      if (auto e = r.paper_dem_error_percent()) {
        ++s.paper_n;
        s.paper_mape_percent += std::fabs(*e);
      }
    }
    if (s.n == 0) continue;
    s.pumpsim_mape_percent /= s.n;
    s.pumpsim_bias_percent /= s.n;
    if (s.paper_n > 0) s.paper_mape_percent /= s.paper_n;
    out.push_back(s);
  }
  return out;
}

}  // namespace pumpsim::dem
