#include "validation/effects/effect.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

#include "src/core/units.hpp"

namespace pumpsim {

double to_fit_coordinate(const EffectParameter& p, double value) {
  switch (p.transform) {
    case ParameterTransform::Identity: return value / p.scale;
    case ParameterTransform::Log: return std::log(value / p.scale);
    case ParameterTransform::Logit: return std::log(value / (1.0 - value));
  }
  return value;
}

double from_fit_coordinate(const EffectParameter& p, double coordinate) {
  switch (p.transform) {
    case ParameterTransform::Identity: return coordinate * p.scale;
    case ParameterTransform::Log: return p.scale * std::exp(coordinate);
    case ParameterTransform::Logit: return 1.0 / (1.0 + std::exp(-coordinate));
  }
  return coordinate;
}

bool within_physical_range(const EffectParameter& p, double value) {
  return std::isfinite(value) && value >= p.lo && value <= p.hi;
}

void Effect::modify_case(Case& c, const double* values) const {
  (void)c;
  (void)values;
}

void Effect::modify_result(const Case& c, PressureBreakdown& b, const double* values) const {
  (void)c;
  (void)b;
  (void)values;
}

EffectModel::EffectModel(std::shared_ptr<const PressureModel> base,
                         std::shared_ptr<const Effect> effect, std::vector<double> values)
    : base_(std::move(base)), effect_(std::move(effect)), values_(std::move(values)) {
  if (!base_ || !effect_) throw std::invalid_argument("EffectModel needs a base model and an effect");
  if (values_.size() != effect_->parameters().size())
    throw std::invalid_argument(fmt::format("effect '{}' takes {} parameters, got {}",
                                            effect_->name(), effect_->parameters().size(),
                                            values_.size()));
  name_ = base_->name() + "+" + effect_->name();
}

// Built once: a fit evaluates predict() thousands of times, and each names its breakdown.
std::string EffectModel::name() const { return name_; }

std::string EffectModel::summary() const {
  std::string params;
  const auto specs = effect_->parameters();
  for (std::size_t i = 0; i < specs.size(); ++i)
    params += fmt::format("{}{} = {:.6g} {}", i ? ", " : "", specs[i].name, values_[i], specs[i].unit);
  return fmt::format("{} corrected by {} ({}): {}", base_->name(), effect_->name(), params,
                     effect_->equation());
}

PressureBreakdown EffectModel::predict(const Case& c) const {
  PressureBreakdown b;
  if (effect_->modifies_case()) {
    Case modified = c;
    effect_->modify_case(modified, values_.data());
    b = base_->predict(modified);
    effect_->modify_result(modified, b, values_.data());
  } else {
    b = base_->predict(c);
    effect_->modify_result(c, b, values_.data());
  }
  b.finalize();
  // Keep the wall-stress diagnostic consistent with the corrected friction: tau_w = (R / 2) dP/dL.
  if (b.sections.size() == c.circuit.sections.size())
    for (std::size_t i = 0; i < b.sections.size(); ++i)
      if (b.sections[i].length_m > 0)
        b.sections[i].wall_shear_stress_Pa =
            0.5 * c.circuit.sections[i].radius_m() * b.sections[i].friction_Pa / b.sections[i].length_m;
  b.model = name();
  return b;
}

const std::vector<std::string>& model_input_columns() {
  static const std::vector<std::string> names = {
      "flow_m3h", "velocity_m_s", "diameter_mm", "tau0_Pa", "mu_Pas",
      "tau0_ll_Pa", "mu_ll_Pas", "slump_mm", "density_kg_m3", "e_ll_mm"};
  return names;
}

std::optional<double> data_column_value(const Case& c, const std::string& column) {
  const Rheology& r = c.concrete.rheology;
  const double d = c.circuit.sections.empty() ? 0.0 : c.circuit.sections.front().diameter_m;
  if (column == "flow_m3h") return units::m3s_to_m3h(c.operating.flow_m3_s);
  if (column == "velocity_m_s") {
    if (!(d > 0)) return std::nullopt;
    return c.operating.flow_m3_s / (units::pi * 0.25 * d * d);  // Q / (pi R^2)
  }
  if (column == "diameter_mm") {
    if (!(d > 0)) return std::nullopt;
    return units::m_to_mm(d);
  }
  if (column == "tau0_Pa") return r.tau0_Pa;
  if (column == "mu_Pas") return r.mu_Pas;
  if (column == "tau0_ll_Pa") return r.tau0_ll_Pa;
  if (column == "mu_ll_Pas") return r.mu_ll_Pas;
  if (column == "slump_mm") {
    if (!c.concrete.slump_m) return std::nullopt;
    return units::m_to_mm(*c.concrete.slump_m);
  }
  if (column == "density_kg_m3") return c.concrete.density_kg_m3;
  if (column == "e_ll_mm") {
    if (!c.concrete.layer_thickness_m) return std::nullopt;
    return units::m_to_mm(*c.concrete.layer_thickness_m);
  }
  if (auto it = c.covariates.find(column); it != c.covariates.end()) return it->second;
  return std::nullopt;
}

double first_section_loss_Pa_per_m(const PressureModel& model, const Case& c) {
  // Same convention as predict_losses (validation/evaluate.hpp), for one case, without threads.
  const PressureBreakdown b = model.predict(c);
  return b.sections.empty() ? 0.0 : b.sections.front().pressure_loss_Pa_per_m;
}

}  // namespace pumpsim
