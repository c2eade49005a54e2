#include "models/dem/pump/pump_setup.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "models/dem/engine/limits.hpp"
#include "models/dem/mix/mix_inputs.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

LubricatingLayerLaw pipe_layer_law(const PipeLayerSpec& spec, const Rheology& rheology, bool coarse_aggregate) {
  if (!(spec.thickness_m > 0) || !(spec.patch_m > 0) || !(spec.regularisation_speed_m_s >= 0) ||
      !(spec.bulk_yield_factor >= 0) || !(spec.reach_through_gap_fraction >= 0) || !std::isfinite(spec.bulk_yield_factor))
    throw UsageError(fmt::format("the lubricating layer needs a thickness and a patch size > 0 m and a regularisation "
                                 "speed, a bulk-yield factor and a reach-through fraction >= 0 (got e = {:g} m, "
                                 "patch {:g} m, u_eps {:g} m/s, c = {:g}, fraction {:g})",
                                 spec.thickness_m, spec.patch_m, spec.regularisation_speed_m_s, spec.bulk_yield_factor,
                                 spec.reach_through_gap_fraction));
  if (!(rheology.tau0_ll_Pa >= 0) || !(rheology.mu_ll_Pas > 0))
    throw UsageError(fmt::format("the lubricating layer needs the mix's tribometer values (tau0_ll_Pa >= 0, mu_ll_Pas "
                                 "> 0; got {:g} Pa, {:g} Pa.s)",
                                 rheology.tau0_ll_Pa, rheology.mu_ll_Pas));
  LubricatingLayerLaw law =
      kaplan_layer(rheology.tau0_ll_Pa + spec.bulk_yield_factor * rheology.tau0_Pa, rheology.mu_ll_Pas, spec.thickness_m);
  law.regularisation_speed_m_s = spec.regularisation_speed_m_s;
  law.reach_through = coarse_aggregate && spec.cap_reach_through;
  law.reach_through_gap_fraction = spec.reach_through_gap_fraction;
  return law;
}

PumpSetup make_pump_setup(const PumpSetupSpec& spec) {
  if (!spec.tables) throw std::invalid_argument("make_pump_setup: the spec carries no data tables");
  PumpSetup s;
  s.spec = spec;
  s.path = spec.tables->pipe;
  if (!(spec.piston_speed_m_s > 0)) throw UsageError("the piston speed must be positive");
  if (spec.piston_start_m < 0 || spec.piston_start_m + spec.plug_length_m > s.path.horizontal_length_m + 1e-12)
    throw InfeasibleError(fmt::format(
        "the plug ({:.3f} m from a piston at {:.3f} m) must lie in the {:.2f} m horizontal pipe",
        spec.plug_length_m, spec.piston_start_m, s.path.horizontal_length_m));
  const MixInputs in = spec.tables->mix_inputs(spec.mix_id);
  // The contact table first: a bad one is refused before the packing, which can take minutes.
  s.contacts = spec.tables->contacts(spec.mix_id);
  for (PairType wall_pair : {PairType::MpWall, PairType::CapWall})
    s.contacts[wall_pair].surface_energy_J_m2 *= spec.wall_surface_energy_scale;
  s.rheology = in.mix.rheology;
  if (spec.layer.enabled) (void)pipe_layer_law(spec.layer, s.rheology, false);  // refuses bad values up front
  s.ept = excess_paste_of(in, spec.zeta);
  s.classes = particle_classes(s.ept, spec.reduction.mp_diameter_m);
  const double radius = 0.5 * s.path.diameter_m;
  const double solid = spec.solid_fraction * units::pi * radius * radius * spec.plug_length_m;
  const auto counts = particle_counts(s.classes, solid);
  std::size_t total = 0;
  for (long n : counts) total += static_cast<std::size_t>(n);
  // It must fit in memory (models/dem/engine/limits.hpp; 4 walls: two pipes, the bend, the piston).
  check_memory(total, 4, spec.reduction.threads, "the plug",
               "use a larger " + param("mp_diameter_m") + ", a shorter " + param("plug_length_m") + " or fewer " +
                   param("threads"));
  const double mean = number_mean_diameter_m(s.classes, counts);
  // Gu et al. (quoted in section 2.3): sample size / mean particle size > 11.5.
  if (s.path.diameter_m / mean <= 11.5)
    throw InfeasibleError(fmt::format(
        "pipe / mean particle diameter = {:.0f} mm / {:.2f} mm = {:.2f} is not above 11.5 (Gu et al., "
        "section 2.3); use a smaller {}",
        units::m_to_mm(s.path.diameter_m), units::m_to_mm(mean), s.path.diameter_m / mean, param("mp_diameter_m")));
  PlugSpec plug;
  plug.pipe_radius_m = radius;
  plug.length_m = spec.plug_length_m;
  plug.classes = s.classes;
  plug.counts = counts;
  plug.seed = spec.reduction.seed;
  s.plug = generate_plug(plug);
  for (auto& p : s.plug.particles) p.position.x += spec.piston_start_m;
  const double front = spec.piston_start_m + spec.plug_length_m;
  s.front_at_bend_s = (s.path.horizontal_length_m - front) / spec.piston_speed_m_s;
  s.tail_leaves_bend_s =
      (s.path.horizontal_length_m + s.path.bend_length_m() - spec.piston_start_m) / spec.piston_speed_m_s;
  return s;
}

}  // namespace pumpsim::dem
