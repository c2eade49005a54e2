#include "src/cli/dem_flags.hpp"

#include <fmt/format.h>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::cli {

void add_reduction_options(po::options_description& options, const dem::DemReduction& d) {
  const dem::CheckpointOptions c;
  options.add_options()
      ("mp-diameter-mm", po::value<std::string>()->default_value(fmt::format("{:g}", d.mp_diameter_m * 1e3)),
       "mortar particle diameter, mm (the paper: 4; larger is faster, see docs/dem-pump.md)")
      ("shear-modulus-scale", po::value<std::string>()->default_value(fmt::format("{:g}", d.shear_modulus_scale)),
       "factor on the glass and steel shear moduli (1 = the paper's; smaller allows a larger time step)")
      ("seed", po::value<std::string>()->default_value(std::to_string(d.seed)), "random seed of the particle generator")
      ("threads", po::value<std::string>()->default_value(std::to_string(d.threads)), "OpenMP threads")
      ("time-step-s", po::value<std::string>(),
       "fixed time step, s (default: automatic); refused above 0.4 x the Rayleigh time step")
      ("checkpoint-minutes", po::value<std::string>()->default_value(fmt::format("{:g}", c.interval_s / 60)),
       "write OUT/checkpoint every this many minutes of wall time and on SIGINT/SIGTERM (0: off); "
       "`pumpsim dem resume OUT` continues a stopped run")
      ("stop-at-step", po::value<std::string>(), "write a checkpoint at this step and stop (exit 5), as on SIGINT")
      ("resume", po::bool_switch(), "continue from OUT/checkpoint (what `pumpsim dem resume OUT` runs)")
      ("replace", po::bool_switch(), "start afresh in OUT even when it holds the checkpoint of a stopped run "
       "(which is deleted); without it such a run is refused");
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
  r.time_step_s = optional_quantity(vm, "time-step-s", "s", 1e-9, 1e-2).value_or(0.0);
  return r;
}

void add_wall_law_options(po::options_description& options, const dem::PipeLayerSpec& d) {
  options.add_options()
      ("wall-law", po::value<std::string>()->default_value(d.enabled ? "layer" : "coulomb")->value_name("LAW"),
       "the pipe wall's law: 'layer' (the lubricating layer of the mix's tribometer values, tau_w = tau0_LL + "
       "(mu_LL / e) u, carried by the particles in a band e at the wall) or 'coulomb' (Coulomb friction, the paper's)")
      ("layer-thickness-mm", po::value<std::string>()->default_value(fmt::format("{:g}", units::m_to_mm(d.thickness_m)))->value_name("MM"),
       "the layer's thickness e (the same default as the kaplan model; an assumption)")
      ("layer-patch-mm", po::value<std::string>()->default_value(fmt::format("{:g}", units::m_to_mm(d.patch_m)))->value_name("MM"),
       "size of the wall patches that share the layer's force (an assumption: about a coarse-aggregate particle)")
      ("layer-regularisation-m-s",
       po::value<std::string>()->default_value(fmt::format("{:g}", d.regularisation_speed_m_s))->value_name("M/S"),
       "slip speed below which the layer's yield term fades to zero (smooth; an assumption)")
      ("cap-reach-through", po::bool_switch()->default_value(d.cap_reach_through),
       "coarse aggregate touching the wall keeps Coulomb friction there and takes no share of the layer")
      ("reach-through-gap-fraction",
       po::value<std::string>()->default_value(fmt::format("{:g}", d.reach_through_gap_fraction))->value_name("NUM"),
       "with --cap-reach-through: the gap (as a fraction of e) below which a CAP reaches through the layer")
      ("bulk-yield-factor", po::value<std::string>()->default_value(fmt::format("{:g}", d.bulk_yield_factor))->value_name("C"),
       "adds C x the bulk's yield stress tau0 to the layer's yield stress (the closed loop's second effect, C fitted "
       "once to the pumping test; 0: the layer alone, the tribometer's values)");
}

dem::PipeLayerSpec read_wall_law(const po::variables_map& vm) {
  dem::PipeLayerSpec s;
  const std::string law = vm["wall-law"].as<std::string>();
  if (law != "layer" && law != "coulomb")
    throw UsageError(fmt::format("--wall-law: expected 'layer' or 'coulomb', got '{}'", law));
  s.enabled = law == "layer";
  s.thickness_m = units::mm_to_m(quantity(vm, "layer-thickness-mm", "mm", 0.01, 50));
  s.patch_m = units::mm_to_m(quantity(vm, "layer-patch-mm", "mm", 1, 200));
  s.regularisation_speed_m_s = quantity(vm, "layer-regularisation-m-s", "m/s", 0, 10);
  s.cap_reach_through = vm["cap-reach-through"].as<bool>();
  s.reach_through_gap_fraction = quantity(vm, "reach-through-gap-fraction", "", 0, 1);
  s.bulk_yield_factor = quantity(vm, "bulk-yield-factor", "", 0, 1000);
  return s;
}

Args without_flag(const Args& args, const std::string& name, bool valued) {
  Args out;
  const std::string flag = "--" + name;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == flag) {
      if (valued) ++i;  // and its value
      continue;
    }
    if (args[i].rfind(flag + "=", 0) == 0) continue;
    out.push_back(args[i]);
  }
  return out;
}

Args with_flag_value(const Args& args, const std::string& name, const std::string& value) {
  Args out = without_flag(args, name, true);
  out.push_back("--" + name);
  out.push_back(value);
  return out;
}

dem::CheckpointOptions checkpoint_options(const po::variables_map& vm, const std::string& subcommand,
                                          const Args& args, const std::string& out_dir) {
  dem::CheckpointOptions c;
  c.out_dir = out_dir;
  c.interval_s = 60 * quantity(vm, "checkpoint-minutes", "min", 0, 1e6);
  if (const auto step = optional_quantity(vm, "stop-at-step", "", 0, 1e15)) {
    if (*step != static_cast<double>(static_cast<std::int64_t>(*step)))
      throw UsageError(fmt::format("--stop-at-step: expected a whole number, got {}", *step));
    c.stop_at_step = static_cast<std::int64_t>(*step);
  }
  c.resume = vm["resume"].as<bool>();
  c.replace = vm["replace"].as<bool>();
  c.lock_folder = true;  // one run at a time in OUT
  if (c.resume && c.replace) throw UsageError("--resume continues the checkpoint, --replace deletes it: give one");
  c.command = {"dem", subcommand};
  for (const auto& word :
       without_flag(without_flag(without_flag(args, "resume", false), "stop-at-step", true), "replace", false))
    c.command.push_back(word);
  return c;
}

}  // namespace pumpsim::cli
