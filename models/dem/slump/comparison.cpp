#include "models/dem/slump/comparison.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/csv.hpp"

namespace pumpsim::dem {

double SlumpComparisonRow::pumpsim_error_percent() const {
  if (stored_pumpsim_error_percent) return *stored_pumpsim_error_percent;
  return 100 * (pumpsim_dem_m - measured_m) / measured_m;
}

std::optional<double> SlumpComparisonRow::paper_dem_error_percent() const {
  if (!paper_dem_m) return std::nullopt;
  if (stored_paper_dem_error_percent) return stored_paper_dem_error_percent;
  return 100 * (*paper_dem_m - measured_m) / measured_m;
}

SlumpRunFigures figures_over_fills(const std::vector<SlumpFill>& fills, SlumpRunFigures base) {
  if (fills.empty()) throw UsageError("the figures over fills need at least one fill");
  double slump_sum = 0, flow_sum = 0, particle_sum = 0;
  double slump_lo = fills[0].slump_m, slump_hi = slump_lo, flow_lo = fills[0].slump_flow_m, flow_hi = flow_lo;
  bool stopped = true;
  for (std::size_t k = 0; k < fills.size(); ++k) {
    const SlumpFill& f = fills[k];
    if (f.seed != fills[0].seed + static_cast<long>(k))
      throw UsageError(fmt::format("fill {} has seed {}, expected {} (the fills' seeds follow on from the first)",
                                   k + 1, f.seed, fills[0].seed + static_cast<long>(k)));
    slump_sum += f.slump_m;
    flow_sum += f.slump_flow_m;
    particle_sum += static_cast<double>(f.particles);
    slump_lo = std::min(slump_lo, f.slump_m);
    slump_hi = std::max(slump_hi, f.slump_m);
    flow_lo = std::min(flow_lo, f.slump_flow_m);
    flow_hi = std::max(flow_hi, f.slump_flow_m);
    stopped = stopped && f.flow_stopped;
  }
  const double n = static_cast<double>(fills.size());
  base.slump_m = slump_sum / n;
  base.slump_flow_m = flow_sum / n;
  base.particles = std::lround(particle_sum / n);
  base.seed = fills[0].seed;
  base.fills = static_cast<int>(fills.size());
  base.slump_range_m = slump_hi - slump_lo;
  base.slump_flow_range_m = flow_hi - flow_lo;
  base.flow_stopped = stopped;
  return base;
}

std::vector<SlumpComparisonRow> comparison_rows(const SlumpRunFigures& run, const Mix& mix, const std::string& mixes_file,
                                                const std::vector<SlumpReference>& paper) {
  if (!mix.slump_m || !mix.slump_flow_m)
    throw InputError(mixes_file, 0, 0,
                     fmt::format("mix '{}' has no measured slump_mm and slump_flow_mm (Table 5)", mix.id));
  if (run.provenance.find('"') != std::string::npos)
    throw UsageError("the " + param("provenance") + " of a slump run must not hold a double quote");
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
  base.fills = run.fills;
  base.cone_scale = run.cone_scale;
  base.flow_stopped = run.flow_stopped;
  base.coarse_aggregate_kg_m3 = k.coarse_aggregate;
  base.binder_kg_m3 = k.cement + k.fly_ash + k.slag + k.silica_fume;
  base.water_kg_m3 = k.water;
  base.w_c = mix.water_cement_ratio;
  base.surface_energy_J_m2 = mix.surface_energy_J_m2;
  const std::string computed =
      run.provenance.empty() ? "computed by pumpsim dem slump" : "computed by pumpsim: " + run.provenance;
  base.source = reference ? "measured: Table 5; paper_dem: Table 8; pumpsim_dem: " + computed
                          : "measured: Table 5; pumpsim_dem: " + computed;
  SlumpComparisonRow slump = base, flow = base;
  slump.quantity = "slump";
  slump.measured_m = *mix.slump_m;
  slump.pumpsim_dem_m = run.slump_m;
  slump.fill_range_m = run.slump_range_m;
  flow.quantity = "slump_flow";
  flow.measured_m = *mix.slump_flow_m;
  flow.pumpsim_dem_m = run.slump_flow_m;
  flow.fill_range_m = run.slump_flow_range_m;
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
      "# mix and quantity; errors are (DEM - measured) / measured. Schema: docs/dem-slump.md.\n"
      "mix_id,quantity,measured_mm,paper_dem_mm,pumpsim_dem_mm,pumpsim_error_percent,paper_dem_error_percent,"
      "particles,mp_diameter_mm,shear_modulus_scale,seed,fills,fill_range_mm,cone_scale,flow_stopped,"
      "coarse_aggregate_kg_m3,binder_kg_m3,water_kg_m3,w_c,surface_energy_J_m2,source\n";
  for (const auto& r : rows)
    out += fmt::format("{},{},{:.1f},{},{:.1f},{:.2f},{},{},{:g},{:g},{},{},{:.1f},{:g},{},{:g},{:g},{:g},{:g},{},\"{}\"\n",
                       r.mix_id, r.quantity, units::m_to_mm(r.measured_m), optional_mm(r.paper_dem_m, 1),
                       units::m_to_mm(r.pumpsim_dem_m), r.pumpsim_error_percent(),
                       optional_number(r.paper_dem_error_percent(), 2), r.particles, units::m_to_mm(r.mp_diameter_m),
                       r.shear_modulus_scale, r.seed, r.fills, units::m_to_mm(r.fill_range_m), r.cone_scale,
                       r.flow_stopped ? 1 : 0, r.coarse_aggregate_kg_m3, r.binder_kg_m3, r.water_kg_m3, r.w_c,
                       optional_number(r.surface_energy_J_m2, 3), r.source);
  return out;
}

namespace {
ColumnSpec blank_allowed(ColumnSpec c) {
  c.blank_ok = true;
  return c;
}
ColumnSpec absent_allowed(ColumnSpec c) {
  c.required = false;
  return c;
}

// A stored error must be the one the row's rounded values give: (DEM - measured) / measured, within
// the rounding of the file (values to 0.1 mm, errors to 0.01 %).
void check_stored_error(const CheckedTable& t, const CsvRow& row, const std::string& column, double dem_mm,
                        double measured_mm) {
  const auto stored = t.number(row, column);
  if (!stored) return;
  const double computed = 100 * (dem_mm - measured_mm) / measured_mm;
  const double tolerance = 100 * 0.1 / measured_mm + 0.01;
  if (std::fabs(*stored - computed) <= tolerance) return;
  throw InputError(t.file(), row.line, t.column_of(row, column),
                   fmt::format("{} is {:.2f} but the row's values give {:.2f} (DEM - measured) / measured; "
                               "the table was edited by hand or is not a pumpsim slump table",
                               column, *stored, computed));
}
}  // namespace

std::vector<SlumpComparisonRow> load_slump_comparison(const std::string& path) {
  TableSchema schema;
  schema.what = "slump comparison table";
  schema.key_columns = {"mix_id", "quantity"};
  schema.columns = {
      text_column("mix_id"),
      choice_column("quantity", {"slump", "slump_flow"}),
      number_column("measured_mm", "measured slump or slump-flow, mm", 0, true, 2000),
      blank_allowed(number_column("paper_dem_mm", "the paper's DEM result, mm (blank if none)", 0, true, 2000)),
      number_column("pumpsim_dem_mm", "pumpsim's DEM result, mm", 0, false, 2000),
      number_column("pumpsim_error_percent", "relative error of pumpsim's DEM, %", -100, false, 1e4),
      blank_allowed(number_column("paper_dem_error_percent", "relative error of the paper's DEM, % (blank if none)",
                                  -100, false, 1e4)),
      number_column("particles", "particles of the run", 1, false, 1e9),
      number_column("mp_diameter_mm", "mortar particle diameter, mm", 0, true, 100),
      number_column("shear_modulus_scale", "factor on the shear moduli", 0, true, 1),
      number_column("seed", "random seed (of the first fill)", 0, false, 1e15),
      // Absent in a table written before fills (one fill each); present, never blank.
      absent_allowed(number_column("fills", "fills of the cone averaged (a whole number)", 1, false, 1000)),
      absent_allowed(
          number_column("fill_range_mm", "largest - smallest of the fills' values, mm (0 for one fill)", 0, false, 2000)),
      number_column("cone_scale", "geometric scale of the cone (1 = GB/T 50080)", 0, true, 3),
      number_column("flow_stopped", "1 when the flow stopped before the time limit, else 0", 0, false, 1),
      number_column("coarse_aggregate_kg_m3", "coarse aggregate, kg/m3", 0, false, 5000),
      number_column("binder_kg_m3", "binder, kg/m3", 0, false, 5000),
      number_column("water_kg_m3", "water, kg/m3", 0, false, 5000),
      number_column("w_c", "water-cement ratio", 0, true, 10),
      blank_allowed(number_column("surface_energy_J_m2", "surface energy, J/m2 (blank if none)", 0, false, 100)),
      text_column("source"),
  };
  const CheckedTable t = load_table(path, schema);
  std::vector<SlumpComparisonRow> rows;
  for (const auto& row : t.rows()) {
    SlumpComparisonRow r;
    r.mix_id = t.text(row, "mix_id");
    r.quantity = t.text(row, "quantity");
    const double measured_mm = t.required_number(row, "measured_mm");
    const double pumpsim_mm = t.required_number(row, "pumpsim_dem_mm");
    const auto paper_mm = t.number(row, "paper_dem_mm");
    check_stored_error(t, row, "pumpsim_error_percent", pumpsim_mm, measured_mm);
    if (paper_mm) check_stored_error(t, row, "paper_dem_error_percent", *paper_mm, measured_mm);
    r.measured_m = units::mm_to_m(measured_mm);
    if (paper_mm) r.paper_dem_m = units::mm_to_m(*paper_mm);
    r.pumpsim_dem_m = units::mm_to_m(pumpsim_mm);
    r.particles = std::lround(t.required_number(row, "particles"));
    r.mp_diameter_m = units::mm_to_m(t.required_number(row, "mp_diameter_mm"));
    r.shear_modulus_scale = t.required_number(row, "shear_modulus_scale");
    r.seed = std::lround(t.required_number(row, "seed"));
    const double fills = t.number(row, "fills").value_or(1);
    if (fills != std::floor(fills))
      throw InputError(t.file(), row.line, t.column_of(row, "fills"),
                       fmt::format("fills must be a whole number of fills, got {:g}", fills));
    r.fills = static_cast<int>(fills);
    r.fill_range_m = units::mm_to_m(t.number(row, "fill_range_mm").value_or(0));
    if (r.fills == 1 && r.fill_range_m != 0)
      throw InputError(t.file(), row.line, t.column_of(row, "fill_range_mm"),
                       "fill_range_mm must be 0 for a row of one fill");
    r.cone_scale = t.required_number(row, "cone_scale");
    r.flow_stopped = t.required_number(row, "flow_stopped") > 0.5;
    r.coarse_aggregate_kg_m3 = t.required_number(row, "coarse_aggregate_kg_m3");
    r.binder_kg_m3 = t.required_number(row, "binder_kg_m3");
    r.water_kg_m3 = t.required_number(row, "water_kg_m3");
    r.w_c = t.required_number(row, "w_c");
    r.surface_energy_J_m2 = t.number(row, "surface_energy_J_m2");
    r.source = t.text(row, "source");
    r.stored_pumpsim_error_percent = t.number(row, "pumpsim_error_percent");
    if (paper_mm) r.stored_paper_dem_error_percent = t.number(row, "paper_dem_error_percent");
    rows.push_back(r);
  }
  return rows;
}

std::vector<SlumpComparisonRow> merge_comparison_rows(const std::vector<SlumpComparisonRow>& existing,
                                                      const std::vector<SlumpComparisonRow>& fresh) {
  std::vector<SlumpComparisonRow> out;
  std::vector<bool> used(fresh.size(), false);
  auto fresh_has_mix = [&](const std::string& id) {
    return std::any_of(fresh.begin(), fresh.end(), [&](const SlumpComparisonRow& f) { return f.mix_id == id; });
  };
  for (const auto& e : existing) {
    if (!fresh_has_mix(e.mix_id)) {
      out.push_back(e);
      continue;
    }
    // The first existing row of a fresh mix takes all of that mix's fresh rows; later ones are dropped.
    for (std::size_t i = 0; i < fresh.size(); ++i)
      if (!used[i] && fresh[i].mix_id == e.mix_id) {
        out.push_back(fresh[i]);
        used[i] = true;
      }
  }
  for (std::size_t i = 0; i < fresh.size(); ++i)
    if (!used[i]) out.push_back(fresh[i]);
  return out;
}

std::vector<SlumpErrorSummary> summarize_errors(const std::vector<SlumpComparisonRow>& rows) {
  std::vector<SlumpErrorSummary> out;
  for (const char* q : {"slump", "slump_flow"}) {
    SlumpErrorSummary s;
    s.quantity = q;
    for (const auto& r : rows) {
      if (r.quantity != q || !r.is_standard_cone()) continue;
      ++s.n;
      const double e = r.pumpsim_error_percent();
      s.pumpsim_mape_percent += std::fabs(e);
      s.pumpsim_bias_percent += e;
      if (std::fabs(e) >= s.pumpsim_max_abs_percent) {
        s.pumpsim_max_abs_percent = std::fabs(e);
        s.pumpsim_max_mix = r.mix_id;
      }
      if (auto p = r.paper_dem_error_percent()) {
        ++s.paper_n;
        s.paper_mape_percent += std::fabs(*p);
        s.paper_bias_percent += *p;
        if (std::fabs(*p) >= s.paper_max_abs_percent) {
          s.paper_max_abs_percent = std::fabs(*p);
          s.paper_max_mix = r.mix_id;
        }
      }
    }
    if (s.n == 0) continue;
    s.pumpsim_mape_percent /= s.n;
    s.pumpsim_bias_percent /= s.n;
    if (s.paper_n > 0) {
      s.paper_mape_percent /= s.paper_n;
      s.paper_bias_percent /= s.paper_n;
    }
    out.push_back(s);
  }
  return out;
}

std::string comparison_markdown(const std::vector<SlumpComparisonRow>& rows) {
  // One line per mix, in order of first appearance; a mix may lack one of the quantities.
  std::vector<std::string> order;
  std::map<std::string, std::pair<const SlumpComparisonRow*, const SlumpComparisonRow*>> by_mix;
  for (const auto& r : rows) {
    auto [it, fresh] = by_mix.try_emplace(r.mix_id, nullptr, nullptr);
    if (fresh) order.push_back(r.mix_id);
    (r.quantity == "slump" ? it->second.first : it->second.second) = &r;
  }
  auto mm = [](double m) { return units::m_to_mm(m); };
  auto cells = [&](const SlumpComparisonRow* r) -> std::string {
    if (!r) return "- | - | - | - | - |";
    const std::string paper = r->paper_dem_m ? fmt::format("{:.0f} | {:+.1f} %", mm(*r->paper_dem_m),
                                                           *r->paper_dem_error_percent())
                                             : std::string("- | -");
    const std::string range = r->fills > 1 ? fmt::format(" (range {:.0f})", mm(r->fill_range_m)) : std::string();
    return fmt::format("{:.0f} | {} | {:.0f}{} | {:+.1f} % |", mm(r->measured_m), paper, mm(r->pumpsim_dem_m), range,
                       r->pumpsim_error_percent());
  };
  std::string out =
      "| mix | slump measured | paper DEM | error | pumpsim DEM | error | slump-flow measured | paper DEM | error | "
      "pumpsim DEM | error | particles | note |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& id : order) {
    const auto [slump, flow] = by_mix.at(id);
    const SlumpComparisonRow& any = slump ? *slump : *flow;
    std::string note;
    if (!any.is_standard_cone()) note = fmt::format("cone x {:g}: not comparable, left out of the metrics", any.cone_scale);
    if (any.fills > 1)
      note += std::string(note.empty() ? "" : "; ") +
              fmt::format("mean of {} fills (seeds {}-{})", any.fills, any.seed, any.seed + any.fills - 1);
    if (!any.flow_stopped) note += std::string(note.empty() ? "" : "; ") + "flow not stopped at the time limit";
    out += fmt::format("| {} | {} {} {} | {} |\n", id, cells(slump), cells(flow), any.particles, note);
  }
  const auto summary = summarize_errors(rows);
  if (!summary.empty())
    out += "\n| quantity | pumpsim DEM: n | MAPE % | bias % | largest % (mix) | paper DEM: n | MAPE % | bias % | "
           "largest % (mix) |\n|---|---:|---:|---:|---|---:|---:|---:|---|\n";
  for (const auto& e : summary)
    out += fmt::format("| {} | {} | {:.2f} | {:+.2f} | {:.1f} ({}) | {} | {} | {} | {} |\n", e.quantity, e.n,
                       e.pumpsim_mape_percent, e.pumpsim_bias_percent, e.pumpsim_max_abs_percent, e.pumpsim_max_mix,
                       e.paper_n, e.paper_n ? fmt::format("{:.2f}", e.paper_mape_percent) : "-",
                       e.paper_n ? fmt::format("{:+.2f}", e.paper_bias_percent) : "-",
                       e.paper_n ? fmt::format("{:.1f} ({})", e.paper_max_abs_percent, e.paper_max_mix) : "-");
  return out;
}

}  // namespace pumpsim::dem
