#include "validation/diagnose/corrected_model.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/core/errors.hpp"
#include "validation/effects/library.hpp"

namespace pumpsim {

namespace {

// The corrected model keeps the file's name as its own, so reports say where it came from.
class SavedCorrectedModel : public PressureModel {
 public:
  SavedCorrectedModel(std::string path, std::shared_ptr<const PressureModel> model)
      : path_(std::move(path)), model_(std::move(model)) {}
  std::string name() const override { return model_->name(); }
  std::string summary() const override { return fmt::format("{} (saved in {})", model_->summary(), path_); }
  // A saved file is data: its parameters may be anything (c = 1e308, c = -1000). A result that is
  // not finite or physically impossible is refused, naming the file.
  PressureBreakdown predict(const Case& c) const override {
    PressureBreakdown b = model_->predict(c);
    if (const std::string what = impossible_result(b); !what.empty())
      throw InputError(path_, 0, 0,
                       fmt::format("the corrected model gives an impossible result: {}; check its parameters", what));
    return b;
  }

 private:
  std::string path_;
  std::shared_ptr<const PressureModel> model_;
};

}  // namespace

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

std::unique_ptr<PressureModel> load_corrected_model(const std::string& path, const ModelRegistry& registry) {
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
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, 0, "cannot open the corrected-model file");
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, 0, 0, fmt::format("not valid JSON: {}", e.what()));
  }
  const auto fail = [&](const std::string& what) {
    throw InputError(path, 0, 0, fmt::format("not a pumpsim corrected model: {}", what));
  };
  if (!j.is_object() || !j.contains("pumpsim_corrected_model")) fail("key 'pumpsim_corrected_model' missing");
  if (j["pumpsim_corrected_model"] != 1) fail("unknown format version (expected 1)");
  if (!j.contains("base_model") || !j["base_model"].is_string()) fail("key 'base_model' (a model name) missing");
  if (!j.contains("effects") || !j["effects"].is_array()) fail("key 'effects' (a list) missing");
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
    model = registry.make(j["base_model"].get<std::string>(), options);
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
    std::shared_ptr<const Effect> effect;
    try {
      effect = make_effect(item["kind"].get<std::string>(), text_of("covariate"), text_of("target"), reference);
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
    model = std::make_shared<EffectModel>(model, effect, std::move(values));
  }
  return std::make_unique<SavedCorrectedModel>(path, model);
}

void register_corrected_model_resolver(ModelRegistry& registry) {
  registry.add_resolver([&registry](const std::string& name) -> std::unique_ptr<PressureModel> {
    const std::string suffix = ".json";
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      return nullptr;
    if (!std::filesystem::exists(name))
      throw UsageError(fmt::format("no corrected-model file '{}' (write one with `pumpsim diagnose --out DIR`)", name));
    return load_corrected_model(name, registry);
  });
}

}  // namespace pumpsim
