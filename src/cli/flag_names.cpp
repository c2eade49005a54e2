#include "src/cli/flag_names.hpp"

namespace pumpsim::cli {

namespace {
// Library parameter (SI, as the specs name their fields) -> the flag that sets it (units at the edge).
struct FlagName {
  const char* parameter;
  const char* flag;
};
constexpr FlagName kFlagNames[] = {
    {"mp_diameter_m", "--mp-diameter-mm"},
    {"shear_modulus_scale", "--shear-modulus-scale"},
    {"threads", "--threads"},
    {"seed", "--seed"},
    {"time_step_s", "--time-step-s"},
    {"rayleigh_safety", "--rayleigh-safety"},
    {"rayleigh_fraction", "--rayleigh-fraction"},
    {"max_overlap_fraction", "--max-overlap-fraction"},
    {"plug_length_m", "--plug-length-m"},
    {"solid_fraction", "--solid-fraction"},
    {"piston_ramp_s", "--piston-ramp-s"},
    {"startup_s", "--startup-s"},
    {"cap_reach_through", "--cap-reach-through"},
    {"cone_scale", "--cone-scale"},
    {"particles", "--particles"},
    {"provenance", "--source-note"},
    {"paste", "--paste"},
    {"paste_layer", "--layer"},
    {"slump_m", "--slump-mm"},
    {"out_dir", "--out"},
};
}  // namespace

std::string flag_of_parameter(const std::string& parameter) {
  for (const auto& f : kFlagNames)
    if (parameter == f.parameter) return f.flag;
  return "";
}

std::string with_flag_names(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find('`', i);
    if (open == std::string::npos) break;
    const std::size_t close = text.find('`', open + 1);
    if (close == std::string::npos) break;
    const std::string word = text.substr(open + 1, close - open - 1);
    const std::string flag = flag_of_parameter(word);
    out.append(text, i, open - i);
    if (flag.empty()) {
      out.append(text, open, close - open + 1);  // not a parameter: kept with its backquotes
    } else {
      out += flag;
    }
    i = close + 1;
  }
  out.append(text, i, std::string::npos);
  return out;
}

}  // namespace pumpsim::cli
