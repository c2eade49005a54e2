// The contact coefficients of a mix by pair type (data/contact_parameters.csv; data/README.md).
#pragma once
#include <array>
#include <string>
#include <string_view>

#include "models/dem/contact/mixing.hpp"

namespace pumpsim::dem {

// The paper's five groups (section 2.3): "wall" is its "geometry" (the steel pipe, the piston).
enum class PairType { MpMp, MpCap, CapCap, MpWall, CapWall };
inline constexpr std::array<PairType, 5> kPairTypes = {PairType::MpMp, PairType::MpCap,
                                                        PairType::CapCap, PairType::MpWall,
                                                        PairType::CapWall};
const char* to_string(PairType p);  // "MP-MP", "MP-CAP", "CAP-CAP", "MP-wall", "CAP-wall"

struct MixContactParameters {
  std::string mix_id;
  std::array<InteractionCoefficients, 5> by_pair;  // index = PairType
  const InteractionCoefficients& operator[](PairType p) const { return by_pair[static_cast<int>(p)]; }
  InteractionCoefficients& operator[](PairType p) { return by_pair[static_cast<int>(p)]; }
};

// Loads the five rows of one mix; InputError (file, line, column) for a bad table, or naming the
// file when a pair of the mix is missing; UsageError when the mix has no rows.
MixContactParameters load_contact_parameters(const std::string& path, const std::string& mix_id);
// The same for a table already in memory; `name` stands for its file in messages.
MixContactParameters load_contact_parameters_from_text(std::string_view text, const std::string& name,
                                                       const std::string& mix_id);

}  // namespace pumpsim::dem
