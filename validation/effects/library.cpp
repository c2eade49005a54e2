#include "validation/effects/library.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <limits>
#include <stdexcept>

#include "models/analytical/circuit_terms.hpp"
#include "models/analytical/kaplan_model.hpp"
#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim {

namespace {

// Adds a wall-friction loss per metre, loss(section), to each section of a breakdown.
template <typename LossPerMetre>
void add_friction_per_metre(const Case& c, PressureBreakdown& b, LossPerMetre loss) {
  if (b.sections.size() != c.circuit.sections.size())
    throw std::logic_error(fmt::format("model '{}' returned {} sections for a circuit of {}", b.model,
                                       b.sections.size(), c.circuit.sections.size()));
  for (std::size_t i = 0; i < b.sections.size(); ++i)
    b.sections[i].friction_Pa += loss(c.circuit.sections[i]) * b.sections[i].length_m;
}

double covariate_of(const Case& c, const std::string& column, const std::string& effect) {
  const auto v = data_column_value(c, column);
  if (!v)
    throw UsageError(fmt::format("effect '{}' reads column '{}', which case '{}' does not have", effect,
                                 column, c.id));
  return *v;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// A parameter with its physical range [lo, hi] and the reason for it (assumptions, labelled as such).
EffectParameter parameter(std::string name, std::string unit, std::string meaning, double initial,
                          double scale, ParameterTransform transform, double lo, double hi,
                          std::string reason) {
  return {std::move(name), std::move(unit), std::move(meaning), initial, scale, transform, lo, hi,
          std::move(reason)};
}

// Assumed physical ranges, shared where two effects have the same kind of parameter.
const char* const kLayerRange =
    "assumed: a lubricating layer of paste is 0.1 to 20 mm thick (from about a sand grain to a few "
    "mm; thicker is no longer a layer)";
const char* const kEmpiricalRange = "an empirical term: no physical range";

// --- the lubricating layer's real thickness --------------------------------------------------
class LayerThickness : public Effect {
 public:
  std::string kind() const override { return "layer_thickness"; }
  std::string equation() const override { return "e = e_m in eq. (13): eta = mu_LL / e"; }
  std::string meaning() const override {
    return "the lubricating layer is thinner (or thicker) than the model assumes, so the layer's "
           "viscous resistance eta U = mu_LL U / e changes";
  }
  std::vector<EffectParameter> parameters() const override {
    return {parameter("e_m", "m", "lubricating-layer thickness", KaplanModel::kDefaultLayerThickness_m,
                      1e-3, ParameterTransform::Log, 1e-4, 0.02, kLayerRange)};
  }
  bool modifies_case() const override { return true; }
  void modify_case(Case& c, const double* v) const override { c.concrete.layer_thickness_m = v[0]; }
};

// --- the pipe-filling coefficient ------------------------------------------------------------
class FillingCoefficient : public Effect {
 public:
  std::string kind() const override { return "filling_coefficient"; }
  std::string equation() const override { return "k in eq. (13): U = Q / (pi R^2 k), 0 < k <= 1"; }
  std::string meaning() const override {
    return "the pipe is not full (air, segregated water), so the concrete moves faster than Q / "
           "(pi R^2)";
  }
  std::vector<EffectParameter> parameters() const override {
    return {parameter("k", "1", "pipe-filling coefficient", 0.9, 1.0, ParameterTransform::Logit, 0.5, 1.0,
                      "assumed: a pipe less than half full is not pumped as a plug (k <= 1 by definition)")};
  }
  bool modifies_case() const override { return true; }
  void modify_case(Case& c, const double* v) const override { c.concrete.filling_coefficient = v[0]; }
};

// --- a rate-independent wall stress scaling with the bulk yield stress -------------------------
class YieldWallStress : public Effect {
 public:
  std::string kind() const override { return "yield_wall_stress"; }
  std::string equation() const override { return "dP/dL += (2 / R) c tau0 (force balance on the plug)"; }
  std::string meaning() const override {
    return "aggregate rubbing on the wall through the layer: a wall stress c tau0 that does not "
           "depend on the flow rate and scales with the bulk's yield stress (a Coulomb-like "
           "contact stress the Bingham layer law lacks)";
  }
  std::vector<EffectParameter> parameters() const override {
    return {parameter("c", "1", "wall stress per unit of bulk yield stress", 0.0, 1.0, ParameterTransform::Identity,
                      0.0, 200.0,
                      "c >= 0: a friction opposes the flow; the upper end (assumed) only excludes runaway fits: "
                      "200 tau0 is about 5 x the pumping test's whole wall stress")};
  }
  bool modifies_case() const override { return false; }
  void modify_result(const Case& c, PressureBreakdown& b, const double* v) const override {
    const double tau0 = c.concrete.rheology.tau0_Pa;
    add_friction_per_metre(c, b, [&](const PipeSection& s) { return 2.0 / s.radius_m() * v[0] * tau0; });
  }
};

// --- gravity pressing the aggregate onto the bottom of a horizontal pipe -----------------------
class GravityBottomFriction : public Effect {
 public:
  std::string kind() const override { return "gravity_bottom_friction"; }
  std::string equation() const override {
    return "dP/dL += mu_f rho g cos(theta), cos(theta) = sqrt(1 - (rise / length)^2)";
  }
  std::string meaning() const override {
    return "the weight of the concrete (its aggregate settled on the bottom of a horizontal pipe) "
           "presses it onto the wall, adding Coulomb friction mu_f times the weight per metre; rho "
           "is the row's density, else an assumed 2400 kg/m3";
  }
  std::vector<EffectParameter> parameters() const override {
    return {parameter("mu_f", "1", "friction coefficient of the settled concrete on the pipe bottom",
                      0.0, 0.1, ParameterTransform::Identity, 0.0, 1.0,
                      "a Coulomb friction coefficient of concrete on steel lies between 0 and 1")};
  }
  bool modifies_case() const override { return false; }
  void modify_result(const Case& c, PressureBreakdown& b, const double* v) const override {
    const double rho = c.concrete.density_kg_m3.value_or(circuit_terms::kAssumedDensity_kg_m3);
    add_friction_per_metre(c, b, [&](const PipeSection& s) {
      const double sine = s.length_m > 0 ? std::clamp(s.rise_m / s.length_m, -1.0, 1.0) : 0.0;
      return v[0] * rho * units::gravity_m_s2 * std::sqrt(1.0 - sine * sine);
    });
  }
};

// --- the pulsation of a piston pump ----------------------------------------------------------
class PumpPulsation : public Effect {
 public:
  std::string kind() const override { return "pump_pulsation"; }
  std::string equation() const override {
    return "Q -> Q (1 + t2 / t1): the stroke's flow (JGJ/T 10 appendix B's factor)";
  }
  std::string meaning() const override {
    return "a piston pump pushes only during the stroke t1 and stops during the valve switch t2, "
           "so the concrete moves at (1 + t2/t1) times the mean velocity while the pressure is read";
  }
  std::vector<EffectParameter> parameters() const override {
    return {parameter("t2_over_t1", "1", "valve-switch time over stroke time", 0.3, 1.0,
                      ParameterTransform::Log, 0.0, 1.0,
                      "the valve switch does not last longer than the stroke (JGJ/T 10 takes 0.3)")};
  }
  bool modifies_case() const override { return true; }
  void modify_case(Case& c, const double* v) const override { c.operating.flow_m3_s *= 1.0 + v[0]; }
};

// --- a plug regime forced where the bulk does not shear -----------------------------------------
class ForcedPlug : public Effect {
 public:
  // A bulk yield stress no wall stress reaches: the bulk moves as a plug (eq. 13's plug branch).
  static constexpr double kUnreachableYieldStress_Pa = 1e12;
  std::string kind() const override { return "forced_plug"; }
  std::string equation() const override {
    return "plug regime of eq. (13) whatever the stress: dP/dL = (2 / R)(tau0_LL + mu_LL U / e)";
  }
  std::string meaning() const override {
    return "the bulk is not sheared (all the flow slips in the layer), with a layer of thickness e; "
           "the paper's own 'calculated' row fits this with e ~ 0.5 mm";
  }
  std::vector<EffectParameter> parameters() const override {
    return {parameter("e_m", "m", "lubricating-layer thickness", KaplanModel::kDefaultLayerThickness_m,
                      1e-3, ParameterTransform::Log, 1e-4, 0.02, kLayerRange)};
  }
  bool modifies_case() const override { return true; }
  void modify_case(Case& c, const double* v) const override {
    c.concrete.layer_thickness_m = v[0];
    c.concrete.rheology.tau0_Pa = std::max(c.concrete.rheology.tau0_Pa, kUnreachableYieldStress_Pa);
  }
};

// --- a term linear in a column ----------------------------------------------------------------
class CovariateLinear : public Effect {
 public:
  CovariateLinear(std::string column, double reference, double spread)
      : column_(std::move(column)), reference_(reference), spread_(spread > 0 ? spread : 1.0) {}
  std::string kind() const override { return "covariate_linear"; }
  std::string name() const override { return fmt::format("covariate_linear[{}]", column_); }
  std::string equation() const override {
    return fmt::format("dP/dL += a + b ({} - {:.6g})", column_, reference_);
  }
  std::string meaning() const override {
    return fmt::format("a loss per metre that grows linearly with '{}', acting on the pressure "
                       "directly (an effect the library has no physics for, named by its column)",
                       column_);
  }
  std::vector<EffectParameter> parameters() const override {
    return {parameter("a", "Pa/m", fmt::format("extra loss at {} = {:.6g}", column_, reference_), 0.0,
                      1e3, ParameterTransform::Identity, -kInf, kInf, kEmpiricalRange),
            parameter("b", fmt::format("Pa/m per unit of {}", column_),
                      fmt::format("extra loss per unit of {}", column_), 0.0, 1e3 / spread_,
                      ParameterTransform::Identity, -kInf, kInf, kEmpiricalRange)};
  }
  std::string covariate() const override { return column_; }
  double covariate_reference() const override { return reference_; }
  bool modifies_case() const override { return false; }
  void modify_result(const Case& c, PressureBreakdown& b, const double* v) const override {
    const double x = covariate_of(c, column_, name());
    const double extra = v[0] + v[1] * (x - reference_);
    add_friction_per_metre(c, b, [&](const PipeSection&) { return extra; });
  }

 private:
  std::string column_;
  double reference_, spread_;
};

// --- a column acting through one of the model's inputs ------------------------------------------
class CovariateVia : public Effect {
 public:
  CovariateVia(std::string column, std::string target, double reference, double spread)
      : column_(std::move(column)), target_(std::move(target)), reference_(reference),
        spread_(spread > 0 ? spread : 1.0) {}
  std::string kind() const override { return "covariate_via"; }
  std::string name() const override { return fmt::format("covariate_via[{}:{}]", column_, target_); }
  std::string equation() const override {
    if (target_ == "layer_thickness")
      return fmt::format("e = e0 exp(b ({} - {:.6g}))", column_, reference_);
    return fmt::format("{0} -> {0} s exp(b ({1} - {2:.6g}))", target_, column_, reference_);
  }
  std::string meaning() const override {
    return fmt::format("'{}' changes the model's own input '{}' (exponentially, so it stays "
                       "positive) instead of adding to the pressure",
                       column_, target_);
  }
  std::vector<EffectParameter> parameters() const override {
    const EffectParameter slope = parameter("b", fmt::format("1 per unit of {}", column_),
                                            fmt::format("log-change of {} per unit of {}", target_, column_),
                                            0.0, 0.3 / spread_, ParameterTransform::Identity, -kInf, kInf,
                                            kEmpiricalRange);
    if (target_ == "layer_thickness")
      return {parameter("e0_m", "m", fmt::format("layer thickness at {} = {:.6g}", column_, reference_),
                        KaplanModel::kDefaultLayerThickness_m, 1e-3, ParameterTransform::Log, 1e-4, 0.02,
                        kLayerRange),
              slope};
    return {parameter("s", "1", fmt::format("factor on {} at {} = {:.6g}", target_, column_, reference_),
                      1.0, 1.0, ParameterTransform::Log, 0.01, 100.0,
                      "assumed: a column changing a model input more than 100-fold at its mean is not a "
                      "correction of that input"),
            slope};
  }
  std::string covariate() const override { return column_; }
  std::string target() const override { return target_; }
  double covariate_reference() const override { return reference_; }
  bool modifies_case() const override { return true; }
  void modify_case(Case& c, const double* v) const override {
    const double x = covariate_of(c, column_, name());
    const double factor = std::exp(v[1] * (x - reference_));
    Rheology& r = c.concrete.rheology;
    if (target_ == "layer_thickness") c.concrete.layer_thickness_m = v[0] * factor;
    else if (target_ == "tau0") r.tau0_Pa *= v[0] * factor;
    else if (target_ == "mu") r.mu_Pas *= v[0] * factor;
    else if (target_ == "tau0_ll") r.tau0_ll_Pa *= v[0] * factor;
    else if (target_ == "mu_ll") r.mu_ll_Pas *= v[0] * factor;
    else if (target_ == "slump") {
      if (!c.concrete.slump_m)
        throw UsageError(fmt::format("effect '{}' acts through the slump, which case '{}' does not have",
                                     name(), c.id));
      *c.concrete.slump_m *= v[0] * factor;
    }
  }

 private:
  std::string column_, target_;
  double reference_, spread_;
};

// --- a factor per level of a text column on the model's wall friction ---------------------------
class GroupFactor : public Effect {
 public:
  GroupFactor(std::string column, std::vector<std::string> levels)
      : column_(std::move(column)), levels_(std::move(levels)) {}
  std::string kind() const override { return "group_factor"; }
  std::string name() const override { return fmt::format("group_factor[{}]", column_); }
  std::string equation() const override {
    return fmt::format("each section's wall friction x f[{}] (the lift is not scaled); a level without a "
                       "fitted factor: f = 1", column_);
  }
  std::string meaning() const override {
    return fmt::format("the rows grouped by '{}' (a pipe line, a pump, an operator) differ by a factor on the "
                       "wall stress the model predicts: a rougher or worn line, another layer, another "
                       "gauge; the weight of a rising column (rho g h) is not theirs to change",
                       column_);
  }
  std::vector<EffectParameter> parameters() const override {
    std::vector<EffectParameter> out;
    for (const auto& level : levels_)
      out.push_back(parameter(fmt::format("f[{}]", level), "1",
                              fmt::format("factor on the wall stress of the rows with {} = {}", column_, level), 1.0,
                              1.0, ParameterTransform::Log, 0.2, 5.0,
                              "assumed: a line, pump or operator changing the wall stress more than 5-fold is "
                              "another kind of flow, not a grouping"));
    return out;
  }
  std::vector<std::string> levels() const override { return levels_; }
  std::string covariate() const override { return column_; }
  bool modifies_case() const override { return false; }
  void modify_result(const Case& c, PressureBreakdown& b, const double* v) const override {
    double factor = 1.0;
    if (auto it = c.labels.find(column_); it != c.labels.end())
      for (std::size_t i = 0; i < levels_.size(); ++i)
        if (levels_[i] == it->second) factor = v[i];
    if (b.sections.size() != c.circuit.sections.size())
      throw std::logic_error(fmt::format("model '{}' returned {} sections for a circuit of {}", b.model,
                                         b.sections.size(), c.circuit.sections.size()));
    for (auto& section : b.sections) section.friction_Pa *= factor;
  }

 private:
  std::string column_;
  std::vector<std::string> levels_;
};

// --- a shear-thinning (Herschel-Bulkley) lubricating layer --------------------------------------
class HerschelBulkleyLayer : public Effect {
 public:
  explicit HerschelBulkleyLayer(double u0) : u0_(u0 > 0 ? u0 : kDefaultU0_m_s) {}
  static constexpr double kDefaultU0_m_s = 1.0;
  std::string kind() const override { return "herschel_bulkley_layer"; }
  std::string equation() const override {
    return fmt::format("eta U -> s eta U0 (U / U0)^n, U0 = {:.4g} m/s (the layer's rate term; as a secant "
                       "mu_LL -> s mu_LL (U / U0)^(n - 1))",
                       u0_);
  }
  std::string meaning() const override {
    return "the lubricating layer is shear-thinning (n < 1): its stress grows like U^n, not U; s is the "
           "layer's viscous stress at U0 over the Bingham layer's (exact in the plug regime, where the "
           "layer carries all the flow; the secant viscosity in eq. (13)'s sheared form)";
  }
  std::vector<EffectParameter> parameters() const override {
    return {parameter("s", "1", fmt::format("layer rate term at U0 = {:.4g} m/s over eta U0", u0_), 1.0, 1.0,
                      ParameterTransform::Log, 0.01, 100.0,
                      "assumed: a layer 100 x stiffer or softer than the measured mu_LL at U0 is not that layer"),
            parameter("n", "1", "flow index of the layer (1: Bingham)", 1.0, 1.0, ParameterTransform::Identity,
                      0.1, 1.5,
                      "assumed: pastes are shear-thinning (n < 1) or mildly thickening; outside 0.1-1.5 no paste "
                      "layer")};
  }
  double covariate_reference() const override { return u0_; }
  bool modifies_case() const override { return true; }
  void modify_case(Case& c, const double* v) const override {
    if (c.circuit.sections.empty()) return;
    const double d = c.circuit.sections.front().diameter_m;
    for (const auto& s : c.circuit.sections)
      if (std::fabs(s.diameter_m - d) > 1e-9 * d)
        throw UsageError(fmt::format("effect '{}' needs one pipe diameter in case '{}' (the layer's velocity "
                                     "U = Q / (pi R^2 k) is taken once)",
                                     kind(), c.id));
    const double k = c.concrete.filling_coefficient.value_or(1.0);
    const double u = c.operating.flow_m3_s / (units::pi * 0.25 * d * d * k);
    if (!(u > 0)) return;
    c.concrete.rheology.mu_ll_Pas *= v[0] * std::pow(u / u0_, v[1] - 1.0);
  }

 private:
  double u0_;
};

}  // namespace

const std::vector<std::string>& covariate_via_targets() {
  static const std::vector<std::string> targets = {"layer_thickness", "tau0", "mu",
                                                   "tau0_ll", "mu_ll", "slump"};
  return targets;
}

const std::vector<EffectInfo>& effect_catalogue() {
  static const std::vector<EffectInfo> catalogue = [] {
    std::vector<EffectInfo> out;
    const auto add = [&](const Effect& e, bool covariate, bool target) {
      out.push_back({e.kind(), covariate, target, e.equation(), e.meaning(), e.parameters(),
                     !e.levels().empty()});
    };
    add(LayerThickness(), false, false);
    add(FillingCoefficient(), false, false);
    add(YieldWallStress(), false, false);
    add(GravityBottomFriction(), false, false);
    add(PumpPulsation(), false, false);
    add(ForcedPlug(), false, false);
    add(CovariateLinear("x", 0.0, 1.0), true, false);
    add(CovariateVia("x", "mu_ll", 0.0, 1.0), true, true);
    add(GroupFactor("x", {"L"}), true, false);
    add(HerschelBulkleyLayer(HerschelBulkleyLayer::kDefaultU0_m_s), false, false);
    return out;
  }();
  return catalogue;
}

std::shared_ptr<const Effect> make_effect(const std::string& kind, const std::string& covariate,
                                          const std::string& target, double covariate_reference,
                                          double covariate_spread, const std::vector<std::string>& levels) {
  const auto& catalogue = effect_catalogue();
  const auto info = std::find_if(catalogue.begin(), catalogue.end(),
                                 [&](const EffectInfo& e) { return e.kind == kind; });
  if (info == catalogue.end()) {
    std::vector<std::string> kinds;
    for (const auto& e : catalogue) kinds.push_back(e.kind);
    throw UsageError(fmt::format("unknown effect '{}'; the library has: {}", kind, fmt::join(kinds, ", ")));
  }
  if (info->needs_covariate && covariate.empty())
    throw UsageError(fmt::format("effect '{}' needs a covariate column", kind));
  if (!info->needs_covariate && !covariate.empty())
    throw UsageError(fmt::format("effect '{}' reads no covariate column (got '{}')", kind, covariate));
  if (info->needs_target) {
    const auto& targets = covariate_via_targets();
    if (std::find(targets.begin(), targets.end(), target) == targets.end())
      throw UsageError(fmt::format("effect '{}' needs a target among {}; got '{}'", kind,
                                   fmt::join(targets, ", "), target));
  } else if (!target.empty()) {
    throw UsageError(fmt::format("effect '{}' acts through no target (got '{}')", kind, target));
  }
  if (info->needs_levels && levels.empty())
    throw UsageError(fmt::format("effect '{}' needs the levels of column '{}' (one factor each)", kind, covariate));
  if (!info->needs_levels && !levels.empty())
    throw UsageError(fmt::format("effect '{}' takes no levels", kind));
  if (kind == "layer_thickness") return std::make_shared<LayerThickness>();
  if (kind == "group_factor") return std::make_shared<GroupFactor>(covariate, levels);
  if (kind == "herschel_bulkley_layer") return std::make_shared<HerschelBulkleyLayer>(covariate_reference);
  if (kind == "filling_coefficient") return std::make_shared<FillingCoefficient>();
  if (kind == "yield_wall_stress") return std::make_shared<YieldWallStress>();
  if (kind == "gravity_bottom_friction") return std::make_shared<GravityBottomFriction>();
  if (kind == "pump_pulsation") return std::make_shared<PumpPulsation>();
  if (kind == "forced_plug") return std::make_shared<ForcedPlug>();
  if (kind == "covariate_linear")
    return std::make_shared<CovariateLinear>(covariate, covariate_reference, covariate_spread);
  return std::make_shared<CovariateVia>(covariate, target, covariate_reference, covariate_spread);
}

}  // namespace pumpsim
