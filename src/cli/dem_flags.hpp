// The flags of a reduced DEM case, shared by `pumpsim dem pump` and `pumpsim dem slump`.
#pragma once
#include "models/dem/cases/reduction.hpp"
#include "src/cli/cli.hpp"

namespace pumpsim::cli {

// Adds --mp-diameter-mm, --shear-modulus-scale, --seed, --threads with the defaults of
// DemReduction.
void add_reduction_options(po::options_description& options);
// Reads and checks them (mp diameter 1..50 mm, modulus scale 1e-6..1, threads 1..256).
dem::DemReduction read_reduction(const po::variables_map& vm);

}  // namespace pumpsim::cli
