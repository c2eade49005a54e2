#include "models/dem/slump/slump_outputs.hpp"
#include "models/dem/slump/yield_stress.hpp"

#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "src/core/units.hpp"
#include "src/io/output.hpp"
#include "src/io/plot.hpp"

namespace pumpsim::dem {

namespace {
double mm(double m) { return units::m_to_mm(m); }
}  // namespace

nlohmann::json slump_summary_json(const SlumpResult& r, const SlumpSpec& spec, const std::vector<SlumpComparisonRow>& rows) {
  nlohmann::json j;
  j["mix_id"] = r.mix_id;
  j["slump_mm"] = mm(r.slump_m);
  j["slump_flow_mm"] = mm(r.flow.mean_m);
  j["largest_diameter_mm"] = mm(r.flow.largest_m);
  j["perpendicular_diameter_mm"] = mm(r.flow.perpendicular_m);
  j["largest_diameter_angle_deg"] = units::rad_to_deg(r.flow.largest_angle_rad);
  j["diameters_within_50_mm"] = diameters_agree_gbt(r.flow.largest_m, r.flow.perpendicular_m);
  j["fill_height_mm"] = mm(r.fill_height_m);
  j["final_top_height_mm"] = mm(r.top_height_m);
  j["particles"] = r.particles;
  j["cap_particles"] = r.cap_particles;
  j["mp_particles"] = r.mp_particles;
  j["generated_particles"] = r.generated;
  j["struck_off_particles"] = r.struck_off;
  j["particles_at_end"] = r.particles_at_end;
  j["off_plate_particles"] = r.off_plate;
  j["below_plate_particles"] = r.below_plate;
  j["carried_by_cone_particles"] = r.carried_by_cone;
  j["particle_mass_kg"] = r.particle_mass_kg;
  j["mass_at_end_kg"] = r.mass_at_end_kg;
  j["fill_bulk_density_kg_m3"] = r.concrete_density_kg_m3;
  const auto bulk = [](const HeapBulk& b) {
    return nlohmann::json{{"solid_volume_L", b.solid_volume_m3 * 1e3},
                          {"envelope_volume_L", b.envelope_volume_m3 * 1e3},
                          {"core_solid_fraction", b.core_solid_fraction},
                          {"core_points", b.core_points}};
  };
  j["bulk"] = {{"fill", bulk(r.fill_bulk)},
               {"heap", bulk(r.heap_bulk)},
               {"envelope_volume_change_percent",
                r.fill_bulk.envelope_volume_m3 > 0
                    ? 100 * (r.heap_bulk.envelope_volume_m3 / r.fill_bulk.envelope_volume_m3 - 1)
                    : 0.0}};
  j["wall_time_s"] = r.wall_time_s;
  j["particle_steps_per_s"] = r.particle_steps_per_s;
  j["cpu_time_s"] = r.cpu_time_s;
  j["wall_time_by_stage_s"] = {{"packing", r.packing_wall_s}, {"settle", r.settle_wall_s}, {"lift_and_flow", r.flow_wall_s}};
  j["settle_steps"] = r.settle_steps;
  j["threads"] = r.reduction.threads;
  j["time_step_s"] = r.time_step_s;
  j["steps"] = r.steps;
  j["settled"] = r.settled;
  j["flow_stopped"] = r.flow_stopped;
  j["times_s"] = {{"settle_end", r.settle_end_s}, {"lift_start", r.lift_start_s},
                  {"cone_cleared", r.cone_cleared_s}, {"end", r.end_s}};
  if (r.stages.found)
    j["stages_s"] = {{"slow_start", {r.stages.lift_start_s, r.stages.rapid_start_s}},
                     {"rapid_flow", {r.stages.rapid_start_s, r.stages.rapid_end_s}},
                     {"slowing_down", {r.stages.rapid_end_s, r.stages.end_s}},
                     {"peak_kinetic_energy_J", r.stages.peak_kinetic_energy_J},
                     {"peak_time", r.stages.peak_time_s}};
  j["reduction"] = {{"mp_diameter_mm", mm(r.reduction.mp_diameter_m)},
                    {"shear_modulus_scale", r.reduction.shear_modulus_scale},
                    {"seed", r.reduction.seed},
                    {"threads", r.reduction.threads},
                    {"describe", r.reduction.describe()}};
  j["contact_model"] = r.contact_model;
  j["cone_mm"] = {{"bottom_diameter", mm(2 * r.cone.bottom_radius_m)},
                  {"top_diameter", mm(2 * r.cone.top_radius_m)},
                  {"height", mm(r.cone.height_m)}};
  j["lift_speed_m_s"] = spec.lift_speed_m_s;
  j["stop_criterion"] = {{"rms_speed_m_s", spec.flow_stop.speed_m_s}, {"hold_s", spec.flow_stop.hold_s},
                         {"max_flow_time_s", spec.max_flow_time_s}};
  j["fill"] = {{"solid_fraction_asked", spec.fill_solid_fraction},
               {"solid_fraction", r.fill_solid_fraction},
               {"height_factor", spec.fill_height_factor},
               {"dense", spec.dense_fill}};
  j["plate"] = {{"friction_scale", spec.plate.friction_scale},
                {"surface_energy_scale", spec.plate.surface_energy_scale},
                {"lubricating_layer", spec.plate.lubricating_layer}};
  j["rest_bonds"] = {{"surface_energy_scale", spec.rest_bond_scale}, {"bonded_pairs_at_end", r.bonded_pairs_at_end}};
  if (spec.plate.lubricating_layer)
    j["plate"]["layer"] = {{"thickness_mm", mm(spec.plate.layer_thickness_m)}, {"patch_mm", mm(spec.plate.layer_patch_m)}};
  for (const auto& row : rows) {
    nlohmann::json q = {{"measured_mm", mm(row.measured_m)},
                        {"pumpsim_dem_mm", mm(row.pumpsim_dem_m)},
                        {"pumpsim_error_percent", row.pumpsim_error_percent()}};
    if (row.paper_dem_m) {
      q["paper_dem_mm"] = mm(*row.paper_dem_m);
      q["paper_dem_error_percent"] = *row.paper_dem_error_percent();
    }
    j["comparison"][row.quantity] = q;
  }
  // The yield stress each number stands for (yield_stress.hpp): one from the slump (Bingham in the
  // cone), one from the slump-flow (Roussel & Coussot); a material with one yield stress gives one.
  const auto strengths = [&](double slump_m, double spread_m, double density) -> nlohmann::json {
    if (!(slump_m > 0 && slump_m < r.cone.height_m && spread_m > 0 && density > 0)) return nullptr;
    const TwoStrengths t = two_strengths(r.cone, slump_m, spread_m, density);
    return {{"from_slump_Pa", t.from_slump_Pa}, {"from_slump_flow_Pa", t.from_spread_Pa}, {"ratio", t.ratio()},
            {"density_kg_m3", density}};
  };
  j["two_strengths"]["dem"] = strengths(r.slump_m, r.flow.mean_m, r.concrete_density_kg_m3);
  const SlumpComparisonRow* measured_slump = nullptr;
  const SlumpComparisonRow* measured_spread = nullptr;
  for (const auto& row : rows) (row.quantity == "slump" ? measured_slump : measured_spread) = &row;
  if (measured_slump && measured_spread && measured_slump->cone_scale == 1)  // Table 5 is of the full cone
    j["two_strengths"]["measured"] =
        strengths(measured_slump->measured_m, measured_spread->measured_m, r.mix_density_kg_m3);
  j["notes"] = r.notes;
  return j;
}

std::string slump_profile_csv(const SlumpResult& r) {
  std::string out = "s_mm,fill_height_mm,final_largest_mm,final_perpendicular_mm\n";
  // The fill profile has its own bins; the two final ones share theirs.
  const auto& a = r.final_profile_largest;
  const auto& b = r.final_profile_perpendicular;
  auto cell = [](double v) { return std::isnan(v) ? std::string() : fmt::format("{:.2f}", mm(v)); };
  for (std::size_t i = 0; i < a.s_m.size(); ++i) {
    double fill = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < r.fill_profile.s_m.size(); ++k)
      if (std::fabs(r.fill_profile.s_m[k] - a.s_m[i]) < 1e-9) fill = r.fill_profile.height_m[k];
    out += fmt::format("{:.2f},{},{},{}\n", mm(a.s_m[i]), cell(fill), cell(a.height_m[i]), cell(b.height_m[i]));
  }
  return out;
}

// The spread's diameter along each direction scanned (the final heap).
std::string slump_spread_csv(const SlumpResult& r) {
  std::string out = "direction_deg,diameter_mm\n";
  const auto& d = r.flow.diameter_by_angle_m;
  for (std::size_t i = 0; i < d.size(); ++i)
    out += fmt::format("{:.2f},{:.2f}\n", 180.0 * static_cast<double>(i) / static_cast<double>(d.size()), mm(d[i]));
  return out;
}

PlotSeries profile_series(const std::string& title, const HeightProfile& p, int point_type) {
  PlotSeries s;
  s.title = title;
  s.style = "linespoints";
  s.point_type = point_type;
  for (std::size_t i = 0; i < p.s_m.size(); ++i)
    if (!std::isnan(p.height_m[i])) {
      s.x.push_back(mm(p.s_m[i]));
      s.y.push_back(mm(p.height_m[i]));
    }
  return s;
}

void write_slump_plots(const SlumpResult& r, const std::vector<SlumpComparisonRow>& rows, const std::string& folder) {
  PlotSpec profile;
  profile.title = fmt::format("Slump test {}: surface of the concrete, slump {:.0f} mm, slump-flow {:.0f} mm", r.mix_id,
                              mm(r.slump_m), mm(r.flow.mean_m));
  profile.x_label = "distance from the cone's axis along the diameter (mm)";
  profile.y_label = "height of the highest particle top (mm)";
  PlotSeries cone;
  cone.title = "cone before the lift";
  cone.style = "lines";
  const double rb = mm(r.cone.bottom_radius_m), rt = mm(r.cone.top_radius_m), h = mm(r.cone.height_m);
  cone.x = {-rb, -rt, rt, rb};
  cone.y = {0, h, h, 0};
  profile.series = {cone, profile_series("fill at the lift (along x)", r.fill_profile, 6),
                    profile_series(fmt::format("final, largest diameter {:.0f} mm", mm(r.flow.largest_m)),
                                   r.final_profile_largest, 7),
                    profile_series(fmt::format("final, perpendicular {:.0f} mm", mm(r.flow.perpendicular_m)),
                                   r.final_profile_perpendicular, 5)};
  profile.y_min = 0;
  profile.y_max = std::max(h, mm(r.fill_height_m)) * 1.15;
  profile.key_position = "top right";
  render_plot(profile, join_path(folder, "profile"));

  // How round the heap is: its diameter along every direction, beside the slump-flow (the mean
  // of the largest and the one perpendicular to it) and the measured one.
  PlotSpec spread;
  spread.title = fmt::format("Slump test {}: the spread's diameter by direction (largest {:.0f} mm at {:.0f} deg)",
                             r.mix_id, mm(r.flow.largest_m), units::rad_to_deg(r.flow.largest_angle_rad));
  spread.x_label = "direction in the plate's plane (degrees from x)";
  spread.y_label = "diameter of the continuous mass (mm)";
  PlotSeries by_angle;
  by_angle.title = "final heap";
  by_angle.style = "lines";
  const auto& d = r.flow.diameter_by_angle_m;
  for (std::size_t i = 0; i < d.size(); ++i) {
    by_angle.x.push_back(180.0 * static_cast<double>(i) / static_cast<double>(d.size()));
    by_angle.y.push_back(mm(d[i]));
  }
  spread.series = {by_angle};
  const auto level = [&](const std::string& title, double value_mm) {
    PlotSeries s;
    s.title = title;
    s.style = "lines";
    s.x = {0, 180};
    s.y = {value_mm, value_mm};
    spread.series.push_back(s);
  };
  level(fmt::format("slump-flow {:.0f} mm", mm(r.flow.mean_m)), mm(r.flow.mean_m));
  for (const auto& row : rows)  // a scaled cone's is not comparable with the measured
    if (row.quantity == "slump_flow" && row.is_standard_cone())
      level(fmt::format("measured {:.0f} mm", mm(row.measured_m)), mm(row.measured_m));
  spread.x_min = 0;
  spread.x_max = 180;
  spread.y_min = 0;
  spread.key_position = "bottom right";
  render_plot(spread, join_path(folder, "spread"));

  PlotSpec history;
  history.title = fmt::format("Slump test {}: time history (stages from the kinetic energy)", r.mix_id);
  history.x_label = "time (s)";
  history.y_label = "mm";
  PlotSeries slump, flow, lift;
  slump.title = "slump";
  flow.title = "slump-flow";
  lift.title = "cone rim above the plate";
  for (auto* s : {&slump, &flow, &lift}) s->style = "lines";
  for (const auto& s : r.history) {
    if (s.stage == SlumpStage::Settle) continue;
    slump.x.push_back(s.time_s);
    slump.y.push_back(mm(s.slump_m));
    flow.x.push_back(s.time_s);
    flow.y.push_back(mm(s.slump_flow_m));
    lift.x.push_back(s.time_s);
    lift.y.push_back(mm(s.cone_lift_m));
  }
  history.series = {slump, flow, lift};
  double top = 0;
  for (double v : flow.y) top = std::max(top, v);
  if (r.stages.found)
    for (const auto& [name, t] : {std::pair<const char*, double>{"rapid flow starts", r.stages.rapid_start_s},
                                  {"rapid flow ends", r.stages.rapid_end_s}}) {
      PlotSeries mark;
      mark.title = fmt::format("{} ({:.2f} s)", name, t);
      mark.style = "lines";
      mark.x = {t, t};
      mark.y = {0, top};
      history.series.push_back(mark);
    }
  history.y_min = 0;
  history.key_position = "top left";
  render_plot(history, join_path(folder, "history"));

  PlotSpec energy;
  energy.title = fmt::format("Slump test {}: kinetic energy of the particles", r.mix_id);
  energy.x_label = "time (s)";
  energy.y_label = "kinetic energy (J)";
  PlotSeries e;
  e.title = "translational + rotational";
  e.style = "lines";
  for (const auto& s : r.history) {
    e.x.push_back(s.time_s);
    e.y.push_back(s.kinetic_energy_J);
  }
  energy.series = {e};
  energy.key_position = "top right";
  render_plot(energy, join_path(folder, "energy"));
}

void write_slump_outputs(const SlumpResult& r, const SlumpSpec& spec, const std::vector<SlumpComparisonRow>& rows,
                         const std::string& folder) {
  ensure_directory(folder);
  write_file_atomic(join_path(folder, "summary.json"), slump_summary_json(r, spec, rows).dump(2) + "\n");
  write_file_atomic(join_path(folder, "history.csv"), slump_history_csv(r));
  write_file_atomic(join_path(folder, "profile.csv"), slump_profile_csv(r));
  write_file_atomic(join_path(folder, "spread.csv"), slump_spread_csv(r));
  write_slump_plots(r, rows, folder);
}

}  // namespace pumpsim::dem
