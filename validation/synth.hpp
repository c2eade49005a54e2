// Synthetic measurement tables (`pumpsim synth`): a model (a base model, or a base model plus an
// injected effect, see validation/effects) predicts the loss of every design point, and
// multiplicative Gaussian noise is added: measured = predicted (1 + sigma N(0, 1)). The table is
// written in the measurement schema (load_measurements reads it), with the mixes' own numbers as
// covariate columns and optional random covariates, so `pumpsim diagnose` can be tested on data
// whose missing effect is known.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <map>

#include "src/core/materials.hpp"
#include "src/core/mix.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim {

// A covariate the library knows nothing about: uniform in [low, high], drawn per row.
struct RandomCovariate {
  std::string name;
  double low = 0, high = 1;
};

// A text column the models know nothing about: one of `levels`, drawn per row.
struct RandomLabel {
  std::string name;
  std::vector<std::string> levels;
};

struct SynthDesign {
  std::vector<Mix> mixes;
  std::vector<double> flows_m3_s;
  std::vector<double> diameters_m;
  int replicates = 1;      // rows per design point
  std::size_t rows = 0;    // when > 0: cycle over the design points until this many rows
  std::vector<RandomCovariate> random_covariates;
  std::vector<RandomLabel> random_labels;
  // For each mix's fresh density (src/core/mix_density.hpp): the material table and its file name.
  std::map<std::string, Material> materials;
  std::string materials_file;
};

struct SynthOptions {
  double noise_relative = 0.02;  // sigma of the multiplicative noise
  std::uint64_t seed = 1;
  std::string description;       // what made the table, written in its header and source column
  // Blunders: this many rows (drawn from their own stream, seed + 7919) recorded wrongly, their
  // measured loss multiplied by blunder_factor; the header names them.
  int blunders = 0;
  double blunder_factor = 2.5;
};

// Covariate columns written for every row from the mix table: coarse_aggregate_kg_m3,
// binder_kg_m3 (cement + fly ash + slag + silica fume), water_kg_m3, sand_rate, w_c, and
// surface_energy_J_m2 when every mix has one. density_kg_m3 is concrete_density_kg_m3 (mix_density.hpp).
const std::vector<std::string>& synth_mix_covariates();

// The CSV text of the synthetic table. Throws UsageError on an empty design, InfeasibleError when
// the model gives a non-positive loss.
std::string synth_measurements_csv(const PressureModel& model, const SynthDesign& design,
                                   const SynthOptions& options);

}  // namespace pumpsim
