// A model of the straight-pipe loss per metre, turned into a circuit prediction the same way for
// every model: friction along each section at its own diameter, plus the shared bend and lift
// terms of circuit_terms.hpp. A subclass supplies only straight_loss().
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "models/analytical/circuit_terms.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim {

// How circuits are built up; set by the ModelOptions "bend_equivalent_length" (1 = equivalent
// length, 0 = the conversion table, the default) and "density_kg_m3" (used when the case gives none).
struct CircuitOptions {
  circuit_terms::BendMethod bend_method = circuit_terms::BendMethod::ConversionTable;
  std::optional<double> density_kg_m3;
};

// Checks the options of a FrictionModel: `own` (the model's) and the circuit options, nothing else
// (UsageError naming them all), and reads the circuit options.
CircuitOptions circuit_options_from(const std::string& model, const ModelOptions& options,
                                    std::vector<std::string> own);

// The loss per metre of straight horizontal pipe and its diagnostics.
struct StraightLoss {
  double loss_Pa_per_m = 0;
  double velocity_m_s = 0;
  std::string regime;               // "" when the model has no regimes
  std::vector<std::string> notes;   // per-section notes (also copied into the warnings)
};

class FrictionModel : public PressureModel {
 public:
  explicit FrictionModel(CircuitOptions circuit) : circuit_(circuit) {}
  // Checks the case (flow, diameters), then sums friction, bend and lift per section.
  PressureBreakdown predict(const Case& c) const final;
  const CircuitOptions& circuit_options() const { return circuit_; }

 protected:
  virtual StraightLoss straight_loss(const Concrete& concrete, double diameter_m,
                                     double flow_m3_s) const = 0;

 private:
  CircuitOptions circuit_;
};

}  // namespace pumpsim
