// `pumpsim import liggghts DIR`: an exported deck's run (DIR/pumpsim_case.json, DIR/post/pump.txt)
// back into pumpsim's summary.json, pressure.csv and plots (liggghts.hpp).
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/dem/export/deck_parts.hpp"
#include "models/dem/export/liggghts.hpp"
#include "models/dem/pump/pump_case.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {


LiggghtsImportResult import_liggghts(const std::string& run_dir, const std::string& out_dir) {
  const std::string case_path = join_path(run_dir, "pumpsim_case.json");
  const nlohmann::json cj = read_case_file(case_path, "pumpsim liggghts export 1", "pumpsim export liggghts");

  PumpCaseSpec spec = default_pump_case();
  spec.setup.mix_id = field<std::string>(cj, case_path, "mix");
  spec.setup.piston_speed_m_s = field<double>(cj, case_path, "piston_speed_m_s");
  spec.setup.piston_start_m = field<double>(cj, case_path, "piston_start_m");
  spec.setup.plug_length_m = field<double>(cj, case_path, "plug_length_m");
  spec.setup.wall_surface_energy_scale = field<double>(cj, case_path, "wall_surface_energy_scale");
  spec.piston_ramp_s = field<double>(cj, case_path, "piston_ramp_s");
  spec.rayleigh_safety = field<double>(cj, case_path, "rayleigh_fraction");
  spec.setup.layer.enabled = field<bool>(cj, case_path, "wall_law.enabled");
  spec.setup.layer.thickness_m = field<double>(cj, case_path, "wall_law.thickness_m");
  spec.setup.layer.patch_m = field<double>(cj, case_path, "wall_law.patch_m");
  spec.setup.layer.regularisation_speed_m_s = field<double>(cj, case_path, "wall_law.regularisation_speed_m_s");
  spec.setup.layer.bulk_yield_factor = field<double>(cj, case_path, "wall_law.bulk_yield_factor");
  spec.setup.layer.at_centre = true;  // fix addforce: the deck's layer acts at the centres (docs/liggghts.md)
  spec.out_dir = out_dir;
  PipePath path;  // the deck's own pipe, every field from case.json
  path.diameter_m = field<double>(cj, case_path, "pipe.diameter_m");
  path.horizontal_length_m = field<double>(cj, case_path, "pipe.horizontal_length_m");
  path.bend_radius_m = field<double>(cj, case_path, "pipe.bend_radius_m");
  path.vertical_length_m = field<double>(cj, case_path, "pipe.vertical_length_m");
  const auto columns = field<std::vector<std::string>>(cj, case_path, "record_columns");
  const auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    return -1;
  };
  for (const char* need : {"time_s", "piston_fx_N", "piston_fy_N", "piston_fz_N", "front_arc_m", "minus_tail_arc_m",
                           "contacts_per_atom_sum", "pipe_fx_N"})
    if (col(need) < 0) throw InputError(case_path, 1, 0, fmt::format("expected the record column '{}'", need));

  PumpResult r;
  r.particles = field<std::size_t>(cj, case_path, "particles");
  r.particles_final = r.particles;
  r.time_step_s = field<double>(cj, case_path, "time_step_s");
  r.reduction = field<std::string>(cj, case_path, "reduction") + ", LIGGGHTS 3.8";
  const double v = spec.setup.piston_speed_m_s;
  r.front_at_bend_s =
      time_to_travel_s(path.horizontal_length_m - spec.setup.piston_start_m - spec.setup.plug_length_m, v, spec.piston_ramp_s);
  r.tail_leaves_bend_s = time_to_travel_s(path.horizontal_length_m + path.bend_length_m() - spec.setup.piston_start_m, v,
                                          spec.piston_ramp_s);

  // post/pump.txt: fix ave/time's file: '#' lines, then "TimeStep value..." rows.
  const std::string rec_path = join_path(run_dir, field<std::string>(cj, case_path, "record"));
  const std::string rec = read_run_file(rec_path);
  if (!rec.empty() && rec.back() != '\n')
    throw InputError(rec_path, line_of_offset(rec, rec.size()), 0,
                     "the last line is cut (no newline): the run is still writing or was stopped mid-line");
  std::istringstream in(rec);
  std::string line;
  int lineno = 0;
  const double area = units::pi * 0.25 * path.diameter_m * path.diameter_m;
  const double bend_end = path.horizontal_length_m + path.bend_length_m();
  std::vector<double> sums_pp(3, 0.0);
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<double> x = numbers_of_line(line, rec_path, lineno);
    if (x.size() != columns.size() + 1)
      throw InputError(rec_path, lineno, 0,
                       fmt::format("expected {} numbers (the step and {} record columns of pumpsim_case.json), got {}",
                                   columns.size() + 1, columns.size(), x.size()));
    const auto at = [&](const char* name) { return col(name) >= 0 ? x[1 + col(name)] : 0.0; };
    PumpSample s;
    s.time_s = at("time_s");
    s.piston_travel_m = spec.setup.piston_start_m + ramped_piston_travel_m(s.time_s, v, spec.piston_ramp_s);
    const Vec3 piston_force{at("piston_fx_N"), at("piston_fy_N"), at("piston_fz_N")};  // on the piston
    s.piston_pressure_Pa = -dot(piston_force, path.tangent(s.piston_travel_m)) / area;
    s.piston_axial_force_N = -piston_force.x;
    s.layer_axial_force_N = -at("layer_fx_N");  // the wall's share: minus the particles'
    s.pipe_axial_force_N = at("pipe_fx_N") + s.layer_axial_force_N;
    s.front_m = at("front_arc_m");
    s.tail_m = -at("minus_tail_arc_m");
    s.layer_yield_force_N = at("layer_yield_force_N");
    s.layer_viscous_force_N = at("layer_viscous_force_N");
    s.layer_band_particles = std::lround(at("band_particles"));
    s.layer_wetted_area_m2 = at("wetted_area_m2");
    if (s.front_m < path.horizontal_length_m) s.stage = s.time_s < spec.startup_s ? -1 : 0;
    else if (s.tail_m < bend_end) s.stage = 1;
    else s.stage = 2;
    r.steps = static_cast<std::int64_t>(x[0]);
    if (s.piston_pressure_Pa > r.peak_pressure_Pa) r.peak_pressure_Pa = s.piston_pressure_Pa, r.peak_time_s = s.time_s;
    if (s.stage >= 0) {
      auto& st = r.stages;
      const int k = s.stage;
      st.pressure_Pa[k] += s.piston_pressure_Pa;
      st.samples[k] += 1;
      sums_pp[k] += 0.5 * at("contacts_per_atom_sum");  // each particle-particle contact counted at both atoms
      if (std::abs(s.pipe_axial_force_N) > 0)
        st.layer_share_of_wall_axial_force[k] += s.layer_axial_force_N / s.pipe_axial_force_N;
      st.layer_yield_force_N[k] += s.layer_yield_force_N;
      st.layer_viscous_force_N[k] += s.layer_viscous_force_N;
      st.layer_band_particles[k] += static_cast<double>(s.layer_band_particles);
      st.layer_wetted_area_m2[k] += s.layer_wetted_area_m2;
    }
    r.samples.push_back(s);
  }
  if (r.samples.empty())
    throw InputError(rec_path, lineno, 0, "expected at least one record row (the run wrote none yet)");
  auto& st = r.stages;
  for (int k = 0; k < 3; ++k) {
    st.velocity_profile[k].fill(std::numeric_limits<double>::quiet_NaN());
    if (st.samples[k] <= 0) continue;
    st.pressure_Pa[k] /= st.samples[k];
    sums_pp[k] /= st.samples[k];
    for (auto* a : {&st.layer_share_of_wall_axial_force, &st.layer_yield_force_N, &st.layer_viscous_force_N,
                    &st.layer_band_particles, &st.layer_wetted_area_m2})
      (*a)[k] /= st.samples[k];
  }
  r.horizontal_loss_Pa_per_m = st.pressure_Pa[0] / spec.setup.plug_length_m;
  r.bend_rise_percent.fill(std::numeric_limits<double>::quiet_NaN());
  r.wall_time_s = r.cpu_time_s = r.particle_steps_per_s = std::numeric_limits<double>::quiet_NaN();
  r.max_overlap_fraction = std::numeric_limits<double>::quiet_NaN();

  write_pump_outputs(spec, r);
  // What the LIGGGHTS record does not hold: null, and what it holds in place of it.
  nlohmann::json j = nlohmann::json::parse(pump_summary_json(spec, r));
  const char* names[] = {"horizontal", "bend", "vertical"};
  nlohmann::json pp;
  for (int k = 0; k < 3; ++k) {
    pp[names[k]] = st.samples[k] > 0 ? nlohmann::json(sums_pp[k]) : nlohmann::json(nullptr);
    j["wall_normal_force_share_CAP"][names[k]] = nullptr;
    for (auto& [pair, value] : j["contacts"][names[k]].items()) value = nullptr;
    if (j["wall_law"].contains("by_stage") && j["wall_law"]["by_stage"][names[k]].is_object())
      j["wall_law"]["by_stage"][names[k]]["reach_through_particles"] = nullptr;
  }
  j["contacts_particle_particle"] = pp;
  j["particles_final"] = nullptr;
  j["source"] = {{"engine", "LIGGGHTS 3.8"},
                 {"run_dir", run_dir},
                 {"record", rec_path},
                 {"rows", r.samples.size()},
                 {"stage_rule", "front = the farthest particle's arc length (pumpsim: its 99.5 % quantile)"},
                 {"wall_law_in_deck", spec.setup.layer.enabled ? "lubricating layer by fix addforce (docs/liggghts.md)"
                                                               : "Coulomb friction"}};
  LiggghtsImportResult out;
  out.summary_path = join_path(out_dir, "summary.json");
  write_file_atomic(out.summary_path, j.dump(2) + "\n");
  out.rows = r.samples.size();
  out.horizontal_mean_pressure_Pa = st.pressure_Pa[0];
  out.horizontal_loss_Pa_per_m = r.horizontal_loss_Pa_per_m;
  out.last_time_s = r.samples.back().time_s;
  return out;
}

}  // namespace pumpsim::dem
