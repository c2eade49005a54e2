// "What the DEM sees": the reduced DEM's velocity profile across the pipe and its share of the
// wall force carried by aggregate (CAP) contacts, read from a pump summary JSON (`pumpsim dem
// pump` summary.json, or a file of the DEM result cache, which holds the same keys), quoted by the
// diagnose report where they support or contradict an effect it names.
//
// Measures (pure functions below):
//  - shear index of a profile u(r)/U in radial bins: 1 - u_wall / u_centre (outermost bin over
//    innermost); 0 for a plug (the bulk moves as one on a thin wall layer), 1 - 0.38 / 1.98 = 0.81 for a
//    no-slip parabola u/U = 2 (1 - (r/R)^2) sampled at r/R = 0.9 and 0.1.
//    Read as plug flow below 0.10, a sheared bulk above 0.30, partly sheared between (assumed
//    thresholds: a 10 % drop towards the wall is within the scatter of 5 bins of a small plug).
//  - CAP share of the wall normal force against the CAP share of the wall contacts: above it,
//    each aggregate contact carries more than a mortar contact (aggregate pressed on the wall).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "src/core/case.hpp"

namespace pumpsim {

inline constexpr double kPlugShearIndex = 0.10;     // below: plug flow (assumed, above)
inline constexpr double kShearedShearIndex = 0.30;  // above: a sheared bulk (assumed, above)

struct DemStageView {
  std::string stage;                    // "horizontal", "bend", "vertical"
  double samples = 0;
  std::array<double, 5> velocity_over_piston{};  // radial bins r/R = 0.1, 0.3, 0.5, 0.7, 0.9
  bool profile_sampled = true;          // false: no particle in a straight part in this stage
  double cap_wall_force_share = 0;      // of the wall normal force
  double cap_wall_contact_share = 0;    // CAP-wall / (CAP-wall + MP-wall) contacts (the pipe)
};

struct DemEvidence {
  std::string file;
  std::string mix_id, reduction;
  double piston_speed_m_s = 0, plug_length_m = 0, horizontal_loss_MPa_per_m = 0;
  std::vector<DemStageView> stages;     // the stages with samples, in pipe order
  // The measured row of the same mix at that speed (mean velocity within 1 %), when there is one.
  std::optional<double> measured_MPa_per_m;
  std::string measured_row;
};

// Reads a pump summary JSON. InputError naming the file and the key missing or mistyped.
DemEvidence load_dem_evidence(const std::string& path);
// Fills measured_MPa_per_m / measured_row from the rows (same mix, mean velocity within 1 %).
void match_measured_row(DemEvidence& e, const std::vector<MeasuredCase>& rows);

// 1 - u(outermost bin) / u(innermost bin); NaN when the centre does not move forward.
double velocity_profile_shear_index(const std::array<double, 5>& velocity_over_piston);
// "plug flow", "partly sheared", "sheared bulk" by the thresholds above.
std::string profile_reading(double shear_index);

// The report's "What the DEM sees" section (markdown, from "## "): the profile and the CAP share
// per stage, then, for each effect the diagnosis names (`effect_names`: the chosen one first, then
// its ties), whether the DEM supports it, contradicts it, or cannot say.
std::string dem_evidence_markdown(const DemEvidence& e, const std::vector<std::string>& effect_names);

}  // namespace pumpsim
