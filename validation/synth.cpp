#include "validation/synth.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <random>

#include "src/core/case.hpp"
#include "src/core/errors.hpp"
#include "src/core/mix_density.hpp"
#include "src/core/units.hpp"
#include "validation/effects/effect.hpp"

namespace pumpsim {

const std::vector<std::string>& synth_mix_covariates() {
  static const std::vector<std::string> names = {"coarse_aggregate_kg_m3", "binder_kg_m3", "water_kg_m3",
                                                 "sand_rate", "w_c", "surface_energy_J_m2"};
  return names;
}

std::string synth_measurements_csv(const PressureModel& model, const SynthDesign& design,
                                   const SynthOptions& options) {
  if (design.mixes.empty() || design.flows_m3_s.empty() || design.diameters_m.empty())
    throw UsageError("the synthetic design needs at least one mix, one flow and one diameter");
  if (design.replicates < 1) throw UsageError("the synthetic design needs at least one replicate");
  bool surface_energy = true;
  for (const auto& m : design.mixes) surface_energy = surface_energy && m.surface_energy_J_m2.has_value();

  std::string csv = fmt::format(
      "# Synthetic measurement table made by `pumpsim synth`: {}.\n"
      "# measured = predicted x (1 + {:g} N(0,1)), seed {}. Mix columns come from the mix table; density_kg_m3 is\n"
      "# batch mass over absolute volume (no air assumed); random covariates are uniform per row.\n",
      options.description, options.noise_relative, options.seed);
  csv += "test_id,mix_id,section,diameter_mm,flow_m3h,tau0_Pa,mu_Pas,tau0_ll_Pa,mu_ll_Pas,measured_MPa_per_m,"
         "slump_mm,density_kg_m3";
  for (const auto& name : synth_mix_covariates())
    if (name != "surface_energy_J_m2" || surface_energy) csv += "," + name;
  for (const auto& rc : design.random_covariates) csv += "," + rc.name;
  for (const auto& rl : design.random_labels) csv += "," + rl.name;
  csv += ",source\n";

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const std::size_t points = design.mixes.size() * design.flows_m3_s.size() * design.diameters_m.size();
  const std::size_t total = design.rows > 0 ? design.rows : points * static_cast<std::size_t>(design.replicates);
  const std::string source = fmt::format("\"synthetic: {}\"", options.description);
  std::vector<bool> blunder(total, false);
  if (options.blunders > 0) {
    if (static_cast<std::size_t>(options.blunders) > total)
      throw UsageError(fmt::format("{} blunders asked for a table of {} rows", options.blunders, total));
    std::mt19937_64 pick(options.seed + 7919);
    std::vector<std::size_t> order(total);
    for (std::size_t i = 0; i < total; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), pick);
    std::string ids;
    for (int k = 0; k < options.blunders; ++k) {
      blunder[order[static_cast<std::size_t>(k)]] = true;
      ids += fmt::format("{}S{}", k ? ", " : "", order[static_cast<std::size_t>(k)] + 1);
    }
    csv.insert(csv.find("test_id,"), fmt::format("# Blunders: rows {} recorded x {:g} (measured = that x the noisy "
                                                 "value).\n", ids, options.blunder_factor));
  }
  for (std::size_t row = 0; row < total; ++row) {
    const std::size_t point = row % points;
    const Mix& mix = design.mixes[point / (design.flows_m3_s.size() * design.diameters_m.size())];
    const double flow = design.flows_m3_s[(point / design.diameters_m.size()) % design.flows_m3_s.size()];
    const double diameter = design.diameters_m[point % design.diameters_m.size()];
    MeasuredCase m;
    m.test_id = fmt::format("S{}", row + 1);
    m.mix_id = mix.id;
    m.diameter_m = diameter;
    m.flow_m3_s = flow;
    m.rheology = mix.rheology;
    m.slump_m = mix.slump_m;
    m.density_kg_m3 = concrete_density_kg_m3(mix, design.materials, design.materials_file);
    const MixProportions& p = mix.kg_per_m3;
    const std::vector<double> mix_values = {p.coarse_aggregate, p.cement + p.fly_ash + p.slag + p.silica_fume,
                                            p.water, mix.sand_rate, mix.water_cement_ratio,
                                            mix.surface_energy_J_m2.value_or(0.0)};
    for (std::size_t k = 0; k < mix_values.size(); ++k)
      if (synth_mix_covariates()[k] != "surface_energy_J_m2" || surface_energy)
        m.covariates[synth_mix_covariates()[k]] = mix_values[k];
    std::vector<double> random_values;
    for (const auto& rc : design.random_covariates) {
      std::uniform_real_distribution<double> u(rc.low, rc.high);
      random_values.push_back(u(rng));
      m.covariates[rc.name] = random_values.back();
    }
    std::vector<std::string> label_values;
    for (const auto& rl : design.random_labels) {
      if (rl.levels.empty()) throw UsageError(fmt::format("random label column '{}' has no levels", rl.name));
      std::uniform_int_distribution<std::size_t> u(0, rl.levels.size() - 1);
      label_values.push_back(rl.levels[u(rng)]);
      m.labels[rl.name] = label_values.back();
    }
    const double predicted = first_section_loss_Pa_per_m(model, m.to_case());
    const double measured =
        predicted * (1.0 + options.noise_relative * gauss(rng)) * (blunder[row] ? options.blunder_factor : 1.0);
    if (!(predicted > 0) || !(measured > 0))
      throw InfeasibleError(fmt::format("model '{}' gives a loss of {} Pa/m for mix {} at {} m3/h in {} mm pipe "
                                        "(with noise: {}); a measurement table needs positive losses",
                                        model.name(), predicted, mix.id, units::m3s_to_m3h(flow),
                                        units::m_to_mm(diameter), measured));
    csv += fmt::format("{},{},horizontal,{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.9g},{},{:.6g}", m.test_id,
                       mix.id, units::m_to_mm(diameter), units::m3s_to_m3h(flow), mix.rheology.tau0_Pa,
                       mix.rheology.mu_Pas, mix.rheology.tau0_ll_Pa, mix.rheology.mu_ll_Pas,
                       units::pa_to_mpa(measured),
                       mix.slump_m ? fmt::format("{:.6g}", units::m_to_mm(*mix.slump_m)) : std::string(),
                       *m.density_kg_m3);
    for (std::size_t k = 0; k < mix_values.size(); ++k)
      if (synth_mix_covariates()[k] != "surface_energy_J_m2" || surface_energy)
        csv += fmt::format(",{:.6g}", mix_values[k]);
    for (double v : random_values) csv += fmt::format(",{:.9g}", v);
    for (const auto& v : label_values) csv += "," + v;
    csv += "," + source + "\n";
  }
  return csv;
}

}  // namespace pumpsim
