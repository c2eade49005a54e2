// What a model is asked to predict (Case) and what was measured (MeasuredCase).
#pragma once
#include <map>
#include <optional>
#include <string>

#include "src/core/circuit.hpp"
#include "src/core/mix.hpp"

namespace pumpsim {

struct OperatingPoint {
  double flow_m3_s = 0.0;  // volumetric flow rate
};

// The concrete as a model sees it. Optional fields let a measurement row or an effect override a
// model's own default (Kaplan's e = 3 mm, k = 1).
struct Concrete {
  std::string mix_id;
  Rheology rheology;
  std::optional<double> slump_m;
  std::optional<double> density_kg_m3;
  std::optional<double> layer_thickness_m;    // e of eq. (13)
  std::optional<double> filling_coefficient;  // k of eq. (13)
};

// A prediction request: the concrete, the pipeline, the operating point, and any extra numeric
// covariates and text labels of the data row (models ignore them; effects of validation/ may read
// them).
struct Case {
  std::string id;
  Concrete concrete;
  Circuit circuit;
  OperatingPoint operating;
  std::map<std::string, double> covariates;
  std::map<std::string, std::string> labels;  // text columns of the data row (groupings)
};

// Which kind of pipe a measured loss per metre belongs to.
enum class MeasuredSection { Horizontal, Vertical, Bend };
const char* to_string(MeasuredSection section);

// One row of a measurement table: a measured pressure loss per metre of one kind of section.
struct MeasuredCase {
  std::string test_id;
  std::string mix_id;
  MeasuredSection section = MeasuredSection::Horizontal;
  double diameter_m = 0.0;
  double flow_m3_s = 0.0;
  Rheology rheology;
  double measured_Pa_per_m = 0.0;
  std::optional<double> slump_m;
  std::optional<double> density_kg_m3;
  std::optional<double> layer_thickness_m;
  std::optional<double> bend_radius_m;   // bend rows: centreline radius
  std::string source;
  std::map<std::string, double> covariates;  // every other numeric column, by its header name
  std::map<std::string, std::string> labels; // every other text column (a grouping), by its header name
  std::string file;  // where the row came from, for messages
  int line = 0;

  // Mean velocity over the full pipe section, Q / (pi R^2).
  double mean_velocity_m_s() const;
  // The case a model predicts for this row: one metre of the measured kind of section (a vertical
  // metre rises 1 m; a bend metre follows the row's radius).
  Case to_case() const;
};

}  // namespace pumpsim
