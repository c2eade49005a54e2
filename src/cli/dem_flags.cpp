#include "src/cli/dem_flags.hpp"

#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::cli {

void add_reduction_options(po::options_description& options) {
  const dem::DemReduction d;
  options.add_options()
      ("mp-diameter-mm", po::value<std::string>()->default_value(fmt::format("{:g}", d.mp_diameter_m * 1e3)),
       "mortar particle diameter, mm (the paper: 4; larger is faster, see README)")
      ("shear-modulus-scale", po::value<std::string>()->default_value(fmt::format("{:g}", d.shear_modulus_scale)),
       "factor on the glass and steel shear moduli (1 = the paper's; smaller allows a larger time step)")
      ("seed", po::value<std::string>()->default_value(std::to_string(d.seed)), "random seed of the particle generator")
      ("threads", po::value<std::string>()->default_value(std::to_string(d.threads)), "OpenMP threads");
}

dem::DemReduction read_reduction(const po::variables_map& vm) {
  dem::DemReduction r;
  r.mp_diameter_m = units::mm_to_m(quantity(vm, "mp-diameter-mm", "mm", 1, 50));
  r.shear_modulus_scale = quantity(vm, "shear-modulus-scale", "", 1e-6, 1);
  const double seed = quantity(vm, "seed", "", 0, 1e15);
  if (seed != static_cast<double>(static_cast<std::uint64_t>(seed)))
    throw UsageError(fmt::format("--seed: expected a whole number, got {}", seed));
  r.seed = static_cast<std::uint64_t>(seed);
  const double threads = quantity(vm, "threads", "", 1, 256);
  if (threads != static_cast<int>(threads))
    throw UsageError(fmt::format("--threads: expected a whole number, got {}", threads));
  r.threads = static_cast<int>(threads);
  return r;
}

}  // namespace pumpsim::cli
