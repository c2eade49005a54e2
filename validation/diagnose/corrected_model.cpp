#include "validation/diagnose/corrected_model.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "src/core/errors.hpp"
#include "src/io/csv.hpp"
#include "validation/effects/library.hpp"

namespace pumpsim {

namespace {

// The corrected model keeps the file's name as its own, so reports say where it came from. Every
// prediction outside the recorded domain carries a warning naming the input and its range.
class SavedCorrectedModel : public PressureModel {
 public:
  SavedCorrectedModel(CorrectedModelInfo info, nlohmann::json json, std::shared_ptr<const PressureModel> model)
      : info_(std::move(info)), json_(std::move(json)), model_(std::move(model)) {}
  std::string name() const override { return model_->name(); }
  std::string summary() const override {
    return fmt::format("{} (saved in {})", model_->summary(), info_.path);
  }
  // A saved file is data: its parameters may be anything (c = 1e308, c = -1000). A result that is
  // not finite or physically impossible is refused, naming the file.
  PressureBreakdown predict(const Case& c) const override {
    PressureBreakdown b = model_->predict(c);
    if (const std::string what = impossible_result(b); !what.empty())
      throw InputError(info_.path, 0, 0,
                       fmt::format("the corrected model gives an impossible result: {}; check its parameters", what));
    if (!info_.domain) {
      b.warnings.push_back(fmt::format("{} records no domain (the inputs it was fitted on): how far it "
                                       "extrapolates is unknown; rewrite it with `pumpsim diagnose`", info_.path));
    } else {
      for (const auto& v : domain_violations(*info_.domain, c))
        b.warnings.push_back("outside the domain: " + v.message);
    }
    return b;
  }
  const CorrectedModelInfo& info() const { return info_; }
  const nlohmann::json& json() const { return json_; }
  const DataTables& tables() const { return tables_; }
  void set_tables(DataTables tables) { tables_ = std::move(tables); }

 private:
  DataTables tables_;  // what the base model was built from: a band's draw rebuilds it from them
  CorrectedModelInfo info_;
  nlohmann::json json_;
  std::shared_ptr<const PressureModel> model_;
};

// A parameter outside its effect's declared physical range [lo, hi]: in a file, the file is refused
// (InputError naming it); in a band's draw, the draw is (UsageError: the band leaves it out, so the
// drawn parameters keep to their physical range).
enum class OutOfRange { refuse_file, refuse_draw };

std::unique_ptr<PressureModel> build(const std::string& path, const nlohmann::json& j, const ModelRegistry& registry,
                                     const DataTables& tables, OutOfRange out_of_range);

}  // namespace

nlohmann::ordered_json domain_json(const Domain& domain) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [name, r] : domain) j[name] = {{"min", r.min}, {"max", r.max}, {"unit", r.unit}};
  return j;
}

nlohmann::ordered_json parameter_covariance_json(const std::vector<EffectParameter>& parameters,
                                                 const FitResult& fit, int rows) {
  nlohmann::ordered_json j;
  const std::size_t p = parameters.size();
  j["parameters"] = nlohmann::ordered_json::array();
  for (const auto& spec : parameters) j["parameters"].push_back(spec.name);
  j["space"] = "fit coordinates: value / scale, log(value / scale) or logit(value), by each parameter's transform";
  j["coordinates"] = fit.coordinates;
  nlohmann::ordered_json m = nlohmann::ordered_json::array();
  for (std::size_t a = 0; a < p; ++a) {
    nlohmann::ordered_json row = nlohmann::ordered_json::array();
    for (std::size_t b = 0; b < p; ++b)
      row.push_back(a * p + b < fit.coordinate_covariance.size() ? fit.coordinate_covariance[a * p + b] : 0.0);
    m.push_back(row);
  }
  j["matrix"] = m;
  j["dof"] = rows - static_cast<int>(p);
  return j;
}

const CorrectedModelInfo* corrected_model_info(const PressureModel& model) {
  const auto* saved = dynamic_cast<const SavedCorrectedModel*>(&model);
  return saved ? &saved->info() : nullptr;
}

std::unique_ptr<PressureModel> with_parameter_values(const PressureModel& model, const std::vector<double>& values,
                                                     const ModelRegistry& registry) {
  const auto* saved = dynamic_cast<const SavedCorrectedModel*>(&model);
  if (!saved || values.size() != saved->info().parameters.size())
    throw std::invalid_argument("with_parameter_values: not a corrected model, or the wrong number of values");
  nlohmann::json j = saved->json();
  const CorrectedModelInfo& info = saved->info();
  for (std::size_t k = 0; k < values.size(); ++k)
    j["effects"][info.parameter_effect[k]]["parameters"][info.parameters[k].name] = values[k];
  return build(saved->info().path, j, registry, saved->tables(), OutOfRange::refuse_draw);
}

std::string corrected_model_json(const std::string& base_model, const std::vector<SavedEffect>& effects,
                                 const std::string& extra_json_object) {
  nlohmann::ordered_json j;
  j["pumpsim_corrected_model"] = 1;
  j["base_model"] = base_model;
  j["base_options"] = nlohmann::json::object();
  j["effects"] = nlohmann::json::array();
  for (const auto& e : effects) {
    nlohmann::ordered_json item;
    item["kind"] = e.effect->kind();
    item["name"] = e.effect->name();
    item["covariate"] = e.effect->covariate();
    item["target"] = e.effect->target();
    item["covariate_reference"] = e.effect->covariate_reference();
    if (!e.effect->levels().empty()) item["levels"] = e.effect->levels();
    item["equation"] = e.effect->equation();
    nlohmann::ordered_json params = nlohmann::ordered_json::object();
    const auto specs = e.effect->parameters();
    for (std::size_t i = 0; i < specs.size(); ++i) params[specs[i].name] = e.values[i];
    item["parameters"] = params;
    j["effects"].push_back(item);
  }
  const auto extra = nlohmann::ordered_json::parse(extra_json_object);
  for (auto it = extra.begin(); it != extra.end(); ++it) j[it.key()] = it.value();
  return j.dump(2) + "\n";
}

namespace {
// The files being loaded on this thread, outermost first: a base_model naming one of them is a cycle.
thread_local std::vector<std::string> t_loading;
// Assumption (not from the paper): a chain of corrected models deeper than this is a mistake, not
// a model; the bound keeps a long chain from exhausting the stack.
constexpr std::size_t kMaxCorrectedModelDepth = 16;

struct LoadingGuard {
  explicit LoadingGuard(std::string key) { t_loading.push_back(std::move(key)); }
  ~LoadingGuard() { t_loading.pop_back(); }
  LoadingGuard(const LoadingGuard&) = delete;
  LoadingGuard& operator=(const LoadingGuard&) = delete;
};
}  // namespace

std::unique_ptr<PressureModel> load_corrected_model(const std::string& path, const ModelRegistry& registry,
                                                    const DataTables& tables) {
  std::error_code ec;
  std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
  if (ec || canonical.empty()) canonical = path;
  for (std::size_t k = 0; k < t_loading.size(); ++k)
    if (t_loading[k] == canonical) {
      std::string chain;
      for (std::size_t m = k; m < t_loading.size(); ++m) chain += t_loading[m] + " -> ";
      throw InputError(path, 0, 0, fmt::format("'base_model' refers back to this file: the corrected models form a "
                                               "cycle ({}{}); a base model must be a model, not itself", chain, canonical));
    }
  if (t_loading.size() >= kMaxCorrectedModelDepth)
    throw InputError(path, 0, 0, fmt::format("more than {} corrected models built on each other (base_model chain "
                                             "starting at {}); refused", kMaxCorrectedModelDepth, t_loading.front()));
  const LoadingGuard guard(canonical);
  // A regular file of bounded size (a FIFO or /dev/zero named *.json is refused, never read).
  const std::string text = read_input_file(path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, 0, fmt::format("not valid JSON: {}", e.what()));
  }
  return build(path, j, registry, tables, OutOfRange::refuse_file);
}

namespace {

std::unique_ptr<PressureModel> build(const std::string& path, const nlohmann::json& j, const ModelRegistry& registry,
                                     const DataTables& tables, OutOfRange out_of_range) {
  const auto fail = [&](const std::string& what) {
    throw InputError(path, 0, 0, fmt::format("not a pumpsim corrected model: {}", what));
  };
  if (!j.is_object() || !j.contains("pumpsim_corrected_model")) fail("key 'pumpsim_corrected_model' missing");
  if (j["pumpsim_corrected_model"] != 1) fail("unknown format version (expected 1)");
  if (!j.contains("base_model") || !j["base_model"].is_string()) fail("key 'base_model' (a model name) missing");
  if (!j.contains("effects") || !j["effects"].is_array()) fail("key 'effects' (a list) missing");
  CorrectedModelInfo info;
  info.path = path;
  ModelOptions options;
  if (j.contains("base_options")) {
    if (!j["base_options"].is_object()) fail("'base_options' must be an object of numbers");
    for (auto it = j["base_options"].begin(); it != j["base_options"].end(); ++it) {
      if (!it.value().is_number()) fail(fmt::format("base option '{}' must be a number", it.key()));
      options[it.key()] = it.value().get<double>();
    }
  }
  std::shared_ptr<const PressureModel> model;
  try {
    model = registry.make(j["base_model"].get<std::string>(), options, tables);
  } catch (const UsageError& e) {
    fail(e.what());
  }
  int index = 0;
  for (const auto& item : j["effects"]) {
    ++index;
    const auto where = [&](const std::string& what) { fail(fmt::format("effect {}: {}", index, what)); };
    if (!item.is_object() || !item.contains("kind") || !item["kind"].is_string()) where("'kind' missing");
    const auto text_of = [&](const char* key) {
      return item.contains(key) && item[key].is_string() ? item[key].get<std::string>() : std::string();
    };
    const double reference = item.contains("covariate_reference") && item["covariate_reference"].is_number()
                                 ? item["covariate_reference"].get<double>()
                                 : 0.0;
    std::vector<std::string> levels;
    if (item.contains("levels")) {
      if (!item["levels"].is_array()) where("'levels' must be a list of texts");
      for (const auto& level : item["levels"]) {
        if (!level.is_string()) where("'levels' must be a list of texts");
        levels.push_back(level.get<std::string>());
      }
    }
    std::shared_ptr<const Effect> effect;
    try {
      effect = make_effect(item["kind"].get<std::string>(), text_of("covariate"), text_of("target"), reference, 1.0,
                           levels);
    } catch (const UsageError& e) {
      where(e.what());
    }
    if (!item.contains("parameters") || !item["parameters"].is_object()) where("'parameters' missing");
    std::vector<double> values;
    for (const auto& spec : effect->parameters()) {
      if (!item["parameters"].contains(spec.name) || !item["parameters"][spec.name].is_number())
        where(fmt::format("parameter '{}' ({}) missing or not a number", spec.name, spec.meaning));
      values.push_back(item["parameters"][spec.name].get<double>());
    }
    if (item["parameters"].size() != values.size())
      where(fmt::format("{} parameters given, effect '{}' takes {}", item["parameters"].size(), effect->kind(),
                        values.size()));
    const auto specs = effect->parameters();
    for (std::size_t k = 0; k < specs.size(); ++k) {
      if (within_physical_range(specs[k], values[k])) continue;
      const std::string what =
          fmt::format("effect {} ({}): parameter '{}' = {:g} lies outside its declared physical range [{:g}, {:g}] "
                      "({})", index, effect->name(), specs[k].name, values[k], specs[k].lo, specs[k].hi,
                      specs[k].range_reason);
      if (out_of_range == OutOfRange::refuse_draw) throw UsageError("a drawn " + what);
      throw InputError(path, 0, 0, what + "; refused");
    }
    for (const auto& spec : effect->parameters()) {
      info.parameters.push_back(spec);
      info.parameter_effect.push_back(static_cast<std::size_t>(index - 1));
    }
    info.values.insert(info.values.end(), values.begin(), values.end());
    model = std::make_shared<EffectModel>(model, effect, std::move(values));
  }
  if (j.contains("domain")) {
    if (!j["domain"].is_object()) fail("'domain' must be an object of {min, max, unit}");
    Domain domain;
    for (auto it = j["domain"].begin(); it != j["domain"].end(); ++it) {
      const auto& r = it.value();
      if (!r.is_object() || !r.contains("min") || !r.contains("max") || !r["min"].is_number() || !r["max"].is_number())
        fail(fmt::format("domain '{}' needs numbers 'min' and 'max'", it.key()));
      domain[it.key()] = {r["min"].get<double>(), r["max"].get<double>(),
                          r.contains("unit") && r["unit"].is_string() ? r["unit"].get<std::string>() : ""};
    }
    info.domain = domain;
  }
  if (j.contains("parameter_covariance")) {
    const auto& pc = j["parameter_covariance"];
    const std::size_t p = info.parameters.size();
    const bool ok = pc.is_object() && pc.contains("coordinates") && pc["coordinates"].is_array() &&
                    pc["coordinates"].size() == p && pc.contains("matrix") && pc["matrix"].is_array() &&
                    pc["matrix"].size() == p;
    if (!ok) fail(fmt::format("'parameter_covariance' needs 'coordinates' ({} numbers) and a {} x {} 'matrix'", p, p, p));
    for (const auto& v : pc["coordinates"]) {
      if (!v.is_number()) fail("'parameter_covariance': coordinates must be numbers");
      info.coordinates.push_back(v.get<double>());
    }
    for (const auto& row : pc["matrix"]) {
      if (!row.is_array() || row.size() != p) fail("'parameter_covariance': each matrix row needs one number per parameter");
      for (const auto& v : row) {
        if (!v.is_number()) fail("'parameter_covariance': matrix entries must be numbers");
        info.covariance.push_back(v.get<double>());
      }
    }
    info.dof = pc.contains("dof") && pc["dof"].is_number() ? pc["dof"].get<int>() : 0;
  }
  const auto number = [&](const char* key) -> std::optional<double> {
    if (j.contains(key) && j[key].is_number()) return j[key].get<double>();
    return std::nullopt;
  };
  info.mape_percent = number("mape_percent_after");
  info.cv_mape_percent = number("cv_mape_percent_after");
  if (j.contains("fitted_on") && j["fitted_on"].is_string()) info.fitted_on = j["fitted_on"].get<std::string>();
  auto saved = std::make_unique<SavedCorrectedModel>(std::move(info), j, model);
  saved->set_tables(tables);
  return saved;
}

}  // namespace



void register_corrected_model_resolver(ModelRegistry& registry) {
  registry.add_resolver([&registry](const std::string& name, const DataTables& tables) -> std::unique_ptr<PressureModel> {
    const std::string suffix = ".json";
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      return nullptr;
    if (!std::filesystem::exists(name))
      throw UsageError(fmt::format("no corrected-model file '{}' (write one with `pumpsim diagnose --out DIR`)", name));
    return load_corrected_model(name, registry, tables);
  });
}

}  // namespace pumpsim
