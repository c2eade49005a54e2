#include "validation/diagnose/dem_evidence.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim {

namespace {

using nlohmann::json;

const json& member(const json& j, const std::string& key, const std::string& file, const std::string& where) {
  if (!j.is_object() || !j.contains(key))
    throw InputError(file, 0, 0, fmt::format("expected a pump summary JSON with {}\"{}\"", where, key));
  return j[key];
}

double number(const json& j, const std::string& key, const std::string& file, const std::string& where = "") {
  const json& v = member(j, key, file, where);
  if (!v.is_number()) throw InputError(file, 0, 0, fmt::format("{}\"{}\" must be a number, got {}", where, key, v.dump()));
  return v.get<double>();
}

bool names_effect(const std::vector<std::string>& names, const std::string& kind) {
  for (const auto& n : names)
    if (n.find(kind) != std::string::npos) return true;
  return false;
}

}  // namespace

DemEvidence load_dem_evidence(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the DEM summary");
  std::ostringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw InputError(path, 0, 0, fmt::format("not valid JSON: {}", e.what()));
  }
  DemEvidence e;
  e.file = path;
  const json& mix = member(j, "mix", path, "");
  if (!mix.is_string()) throw InputError(path, 0, 0, "\"mix\" must be a text");
  e.mix_id = mix.get<std::string>();
  if (j.contains("reduction") && j["reduction"].is_string()) e.reduction = j["reduction"].get<std::string>();
  e.piston_speed_m_s = number(j, "piston_speed_m_s", path);
  e.plug_length_m = number(j, "plug_length_m", path);
  e.horizontal_loss_MPa_per_m = number(j, "horizontal_loss_MPa_per_m", path);
  const json& profile = member(member(j, "velocity_profile_axial_over_piston_speed", path, ""), "by_stage", path,
                               "velocity_profile_axial_over_piston_speed.");
  const json& share = member(j, "wall_normal_force_share_CAP", path, "");
  const json& samples = member(j, "stage_samples", path, "");
  const json& contacts = member(j, "contacts", path, "");
  for (const char* stage : {"horizontal", "bend", "vertical"}) {
    DemStageView v;
    v.stage = stage;
    v.samples = number(samples, stage, path, "stage_samples.");
    if (!(v.samples > 0)) continue;
    const json& bins = member(profile, stage, path, "velocity_profile_axial_over_piston_speed.by_stage.");
    if (!bins.is_array() || bins.size() != 5)
      throw InputError(path, 0, 0, fmt::format("the {} velocity profile must hold 5 radial bins", stage));
    for (int b = 0; b < 5; ++b) {
      if (bins[b].is_null()) {  // no particle in a straight part of the pipe in this stage
        v.profile_sampled = false;
        continue;
      }
      if (!bins[b].is_number()) throw InputError(path, 0, 0, fmt::format("the {} velocity profile holds a non-number", stage));
      v.velocity_over_piston[b] = bins[b].get<double>();
    }
    v.cap_wall_force_share = number(share, stage, path, "wall_normal_force_share_CAP.");
    const json& c = member(contacts, stage, path, "contacts.");
    // The inputs' pair names; a summary written before the outputs took them says "-pipe".
    const bool old_names = !c.contains("CAP-wall") && c.contains("CAP-pipe");
    const double cap = number(c, old_names ? "CAP-pipe" : "CAP-wall", path, fmt::format("contacts.{}.", stage));
    const double mp = number(c, old_names ? "MP-pipe" : "MP-wall", path, fmt::format("contacts.{}.", stage));
    v.cap_wall_contact_share = cap + mp > 0 ? cap / (cap + mp) : 0.0;
    e.stages.push_back(v);
  }
  if (e.stages.empty()) throw InputError(path, 0, 0, "the DEM summary has no stage with samples");
  return e;
}

void match_measured_row(DemEvidence& e, const std::vector<MeasuredCase>& rows) {
  for (const auto& r : rows) {
    if (r.mix_id != e.mix_id || r.section != MeasuredSection::Horizontal) continue;
    if (std::fabs(r.mean_velocity_m_s() - e.piston_speed_m_s) > 0.01 * e.piston_speed_m_s) continue;
    e.measured_MPa_per_m = units::pa_to_mpa(r.measured_Pa_per_m);
    e.measured_row = r.test_id;
    return;
  }
}

double velocity_profile_shear_index(const std::array<double, 5>& u) {
  if (!(u.front() > 0)) return std::nan("");
  return 1.0 - u.back() / u.front();
}

std::string profile_reading(double shear_index) {
  if (!std::isfinite(shear_index)) return "no forward flow at the centre";
  if (shear_index < kPlugShearIndex) return "plug flow";
  if (shear_index > kShearedShearIndex) return "sheared bulk";
  return "partly sheared";
}

std::string dem_evidence_markdown(const DemEvidence& e, const std::vector<std::string>& effect_names) {
  std::string s = "## What the DEM sees\n\n";
  s += fmt::format("From `{}`: the reduced DEM of mix {} at a piston speed of {:.3f} m/s ({}; a {:g} m plug). ",
                   e.file, e.mix_id, e.piston_speed_m_s, e.reduction.empty() ? "reduction not stated" : e.reduction,
                   e.plug_length_m);
  s += fmt::format("Its horizontal loss is {:.4f} MPa/m", e.horizontal_loss_MPa_per_m);
  if (e.measured_MPa_per_m)
    s += fmt::format(" against {:.4f} MPa/m measured (row {}, {:+.0f} %)", *e.measured_MPa_per_m, e.measured_row,
                     100 * (e.horizontal_loss_MPa_per_m - *e.measured_MPa_per_m) / *e.measured_MPa_per_m);
  s += ". What follows is what that model does, not a measurement.\n\n";
  s += "| stage | samples | u/U at r/R = 0.1, 0.3, 0.5, 0.7, 0.9 | shear index | reading | CAP share of wall force | "
       "CAP share of wall contacts |\n|---|---|---|---|---|---|---|\n";
  for (const auto& v : e.stages) {
    if (!v.profile_sampled) {
      s += fmt::format("| {} | {:g} | not sampled (no particle in a straight part) | | | {:.2f} | {:.2f} |\n", v.stage,
                       v.samples, v.cap_wall_force_share, v.cap_wall_contact_share);
      continue;
    }
    const double index = velocity_profile_shear_index(v.velocity_over_piston);
    const auto& u = v.velocity_over_piston;
    s += fmt::format("| {} | {:g} | {:.2f}, {:.2f}, {:.2f}, {:.2f}, {:.2f} | {:.2f} | {} | {:.2f} | {:.2f} |\n", v.stage,
                     v.samples, u[0], u[1], u[2], u[3], u[4], index, profile_reading(index), v.cap_wall_force_share,
                     v.cap_wall_contact_share);
  }
  s += fmt::format("\nShear index = 1 - u(r/R = 0.9) / u(r/R = 0.1): 0 for a plug, 0.81 for a no-slip parabola; plug "
                   "flow below {:.2f}, a sheared bulk above {:.2f} (assumed thresholds).\n\n",
                   kPlugShearIndex, kShearedShearIndex);

  const DemStageView& h = e.stages.front();  // the horizontal stage when it was sampled
  const double index = velocity_profile_shear_index(h.velocity_over_piston);
  const std::string reading = profile_reading(index);
  const bool plug = reading == "plug flow", sheared = reading == "sheared bulk";
  const bool cap_heavy = h.cap_wall_force_share > h.cap_wall_contact_share;
  const std::string profile = fmt::format("the {} profile is {} (shear index {:.2f})", h.stage, reading, index);
  const std::string cap =
      fmt::format("CAP contacts carry {:.0f} % of the wall normal force with {:.0f} % of the wall contacts",
                  100 * h.cap_wall_force_share, 100 * h.cap_wall_contact_share);
  std::vector<std::string> lines;
  if (names_effect(effect_names, "yield_wall_stress")) {
    std::string verdict = plug ? "**supports** it: the bulk moves as one and the stress is carried at the wall, as a "
                                 "rate-independent wall stress c tau0 assumes"
                          : sheared ? "**contradicts** it: the bulk shears, so the loss is not carried by a wall layer "
                                      "alone"
                                    : "neither supports nor contradicts it (the bulk is partly sheared)";
    verdict += fmt::format("; {} ({} the reading as aggregate rubbing on the wall)", cap,
                           cap_heavy ? "more per contact than the mortar's: supports" : "no more per contact than the "
                                                                                     "mortar's: does not support");
    lines.push_back(fmt::format("- `yield_wall_stress` (a wall stress c tau0 from aggregate rubbing on the wall): {}, "
                                "which {}.", profile, verdict));
  }
  if (names_effect(effect_names, "forced_plug"))
    lines.push_back(fmt::format("- `forced_plug` (the bulk not sheared): {}, which {}.", profile,
                                plug ? "**supports** it" : sheared ? "**contradicts** it" : "neither supports nor "
                                                                                            "contradicts it"));
  if (names_effect(effect_names, "layer_thickness"))
    lines.push_back("- `layer_thickness`: the DEM has no lubricating layer (the mortar is particles), so it cannot "
                    "say how thick one is.");
  if (names_effect(effect_names, "gravity_bottom_friction"))
    lines.push_back(fmt::format("- `gravity_bottom_friction`: the summary does not split the wall force by the "
                                "pipe's top and bottom, so the DEM cannot say; {}.", cap));
  if (names_effect(effect_names, "pump_pulsation"))
    lines.push_back("- `pump_pulsation`: the DEM's piston moves at a steady speed after its start-up, so it cannot "
                    "test a pulsation.");
  if (names_effect(effect_names, "filling_coefficient"))
    lines.push_back("- `filling_coefficient`: the DEM plug fills the pipe's section by construction, so it cannot "
                    "test a partly filled pipe.");
  if (names_effect(effect_names, "covariate_"))
    lines.push_back("- a term in a data column: the DEM has no such column to compare; it is not tested here.");
  if (effect_names.empty())
    lines.push_back(fmt::format("- No effect is kept. For the record, {}; {}.", profile, cap));
  else if (lines.empty())
    lines.push_back(fmt::format("- The effects named ({}) are not ones the DEM's profile or wall forces test; {}; {}.",
                                fmt::format("`{}`", effect_names.front()), profile, cap));
  s += "For the effects this diagnosis names:\n\n";
  for (const auto& l : lines) s += l + "\n";
  s += "\n";
  return s;
}

}  // namespace pumpsim
