#include "src/core/pressure_model.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "src/core/errors.hpp"

namespace pumpsim {

ModelRegistry& ModelRegistry::global() {
  static ModelRegistry registry;
  return registry;
}

void ModelRegistry::add(std::string name, std::string summary, Factory factory, bool in_all,
                        std::vector<std::string> tables) {
  if (contains(name)) throw std::logic_error("model registered twice: " + name);
  entries_.push_back({std::move(name), std::move(summary), std::move(factory), in_all, std::move(tables)});
}

std::vector<std::string> ModelRegistry::tables_for(const std::vector<std::string>& names) const {
  std::vector<std::string> out;
  const auto take = [&out](const Entry& e) {
    for (const auto& t : e.tables)
      if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  };
  for (const auto& name : names) {
    bool found = false;
    for (const auto& e : entries_)
      if (e.name == name) take(e), found = true;
    if (!found)
      for (const auto& e : entries_) take(e);
  }
  return out;
}

void ModelRegistry::add_resolver(Resolver resolver) { resolvers_.push_back(std::move(resolver)); }

bool ModelRegistry::contains(const std::string& name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.name == name; });
}

std::unique_ptr<PressureModel> ModelRegistry::make(const std::string& name, const ModelOptions& options,
                                                   const DataTables& tables) const {
  for (const auto& e : entries_)
    if (e.name == name) return e.factory(options, tables);
  for (const auto& resolve : resolvers_)
    if (auto model = resolve(name, tables)) return model;
  throw UsageError(fmt::format("unknown model '{}'; known models: {} (see `pumpsim models`)", name,
                               fmt::join(names(), ", ")));
}

std::vector<std::string> ModelRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.name);
  return out;
}

std::vector<std::string> ModelRegistry::names_in_all() const {
  std::vector<std::string> out;
  for (const auto& e : entries_)
    if (e.in_all) out.push_back(e.name);
  return out;
}

void require_known_options(const std::string& model, const ModelOptions& options,
                           const std::vector<std::string>& known) {
  for (const auto& [key, value] : options) {
    (void)value;
    if (std::find(known.begin(), known.end(), key) == known.end())
      throw UsageError(fmt::format("model '{}' has no option '{}'; it takes: {}", model, key,
                                   known.empty() ? std::string("none") : fmt::format("{}", fmt::join(known, ", "))));
  }
}

double option_or(const ModelOptions& options, const std::string& key, double fallback) {
  const auto it = options.find(key);
  return it == options.end() ? fallback : it->second;
}

}  // namespace pumpsim
