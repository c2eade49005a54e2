// An effect: a small named physical term, with one or two parameters, that a pressure model
// lacks. `EffectModel(base, effect, values)` is itself a PressureModel, so any model can be
// corrected by any effect, and effects compose (an EffectModel can be the base of another).
//
// An effect acts in one or both of two places: on the Case before the base model sees it (a
// thinner layer, a stiffer bulk, a pulsed flow) and on the breakdown the base model returns (an
// extra wall-friction term per section); the breakdown is then re-finalized.
#pragma once
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/core/case.hpp"
#include "src/core/pressure_model.hpp"

namespace pumpsim {

// How a parameter is fitted: on its value, on log(value) (positive quantities) or on
// logit(value) (fractions in (0, 1)). `scale` is a typical magnitude: the fit works with
// value / scale, so every fitted number is of order one.
enum class ParameterTransform { Identity, Log, Logit };

// Every parameter declares its physical range [lo, hi] and why: a fit outside it is shown in the
// report and not kept; a fit at one of its ends is reported "at bound".
struct EffectParameter {
  std::string name;     // "c", "e_m"
  std::string unit;     // "1", "m", "Pa/m per kg_m3"
  std::string meaning;  // one line
  double initial = 0;   // where a fit starts (the "no effect" value where there is one)
  double scale = 1;
  ParameterTransform transform = ParameterTransform::Identity;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  std::string range_reason;  // why the range is what it is
};

// True when value lies in [p.lo, p.hi].
bool within_physical_range(const EffectParameter& p, double value);

// value <-> fitted coordinate (value / scale, log(value / scale) or logit(value)).
double to_fit_coordinate(const EffectParameter& p, double value);
double from_fit_coordinate(const EffectParameter& p, double coordinate);

class Effect {
 public:
  virtual ~Effect() = default;
  // Library name ("yield_wall_stress").
  virtual std::string kind() const = 0;
  // Name shown in reports: the kind, with its column and target where it has them.
  virtual std::string name() const { return kind(); }
  virtual std::string equation() const = 0;  // the term, in plain text
  virtual std::string meaning() const = 0;   // what it stands for physically
  virtual std::vector<EffectParameter> parameters() const = 0;
  // The covariate column it reads ("" for none), the model input it acts through ("" for none),
  // and the column's reference value x_ref (its mean in the data it was fitted on).
  // A grouping effect reads a text column (its name is covariate()) and has one parameter per
  // fitted level: levels() lists them (empty for every other effect).
  virtual std::vector<std::string> levels() const { return {}; }
  virtual std::string covariate() const { return ""; }
  virtual std::string target() const { return ""; }
  virtual double covariate_reference() const { return 0.0; }
  // Whether modify_case does anything (when not, the Case is not copied).
  virtual bool modifies_case() const = 0;
  virtual void modify_case(Case& c, const double* values) const;
  virtual void modify_result(const Case& c, PressureBreakdown& b, const double* values) const;
};

class EffectModel : public PressureModel {
 public:
  // Throws std::invalid_argument when `values` does not hold one value per parameter.
  EffectModel(std::shared_ptr<const PressureModel> base, std::shared_ptr<const Effect> effect,
              std::vector<double> values);
  std::string name() const override;
  std::string summary() const override;
  PressureBreakdown predict(const Case& c) const override;

  const PressureModel& base() const { return *base_; }
  const Effect& effect() const { return *effect_; }
  const std::vector<double>& values() const { return values_; }

 private:
  std::shared_ptr<const PressureModel> base_;
  std::shared_ptr<const Effect> effect_;
  std::vector<double> values_;
  std::string name_;  // base + "+" + effect, fixed at construction (both are immutable)
};

// The numeric columns of a measurement row as a Case carries them, in the units of their CSV
// headers: the model inputs flow_m3h, velocity_m_s (Q / pi R^2), diameter_mm (first section),
// tau0_Pa, mu_Pas, tau0_ll_Pa, mu_ll_Pas, slump_mm, density_kg_m3, e_ll_mm, then every covariate by
// its header. nullopt when the case has no such value.
std::optional<double> data_column_value(const Case& c, const std::string& column);
// The model-input names data_column_value knows, in that order.
const std::vector<std::string>& model_input_columns();

// The loss per metre a model predicts for a one-section case (the first section's).
double first_section_loss_Pa_per_m(const PressureModel& model, const Case& c);

}  // namespace pumpsim
