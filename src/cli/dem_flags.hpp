// The flags of a reduced DEM case, shared by `pumpsim dem pump` and `pumpsim dem slump`: the
// reduction (models/dem/cases/reduction.hpp) and the run control of long runs (checkpoints,
// models/dem/output/checkpoint.hpp).
#pragma once
#include "models/dem/cases/reduction.hpp"
#include "models/dem/output/checkpoint.hpp"
#include "models/dem/pump/pump_setup.hpp"
#include "src/cli/cli.hpp"

namespace pumpsim::cli {

// Adds --mp-diameter-mm, --shear-modulus-scale, --seed, --threads, --time-step-s with the
// given defaults (the case's own; DemReduction's shared ones when omitted), and the run-control
// flags --checkpoint-minutes, --stop-at-step and --resume.
void add_reduction_options(po::options_description& options, const dem::DemReduction& defaults = {});
// Reads and checks them (mp diameter 1..50 mm, modulus scale 1e-6..1, threads 1..256, time step
// 1e-9..1e-2 s when given).
dem::DemReduction read_reduction(const po::variables_map& vm);

// The pipe wall's law of the pumping case (models/dem/pump/pump_setup.hpp, PipeLayerSpec):
// --wall-law coulomb|layer, --layer-thickness-mm, --layer-patch-mm, --layer-regularisation-m-s,
// --cap-reach-through, --reach-through-gap-fraction, --bulk-yield-factor.
void add_wall_law_options(po::options_description& options, const dem::PipeLayerSpec& defaults);
dem::PipeLayerSpec read_wall_law(const po::variables_map& vm);

// The run control of `pumpsim dem <subcommand>` writing into out_dir: the checkpoint interval,
// the stop step, resume or not, and the command words to save (`args` minus --resume and
// --stop-at-step, which belong to one session).
dem::CheckpointOptions checkpoint_options(const po::variables_map& vm, const std::string& subcommand,
                                          const Args& args, const std::string& out_dir);

// The words without the given flags ("--name value" and "--name=value"; `valued`: whether the
// flag takes a value).
Args without_flag(const Args& args, const std::string& name, bool valued);
// The words with --name's value replaced (appended when absent).
Args with_flag_value(const Args& args, const std::string& name, const std::string& value);

}  // namespace pumpsim::cli
