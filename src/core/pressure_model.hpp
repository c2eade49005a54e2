// The one interface every pressure model implements, and the registry that picks them by name.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "src/core/breakdown.hpp"
#include "src/core/case.hpp"
#include "src/core/data_tables.hpp"

namespace pumpsim {

class PressureModel {
 public:
  virtual ~PressureModel() = default;
  virtual std::string name() const = 0;
  // One line for `pumpsim models`.
  virtual std::string summary() const = 0;
  // const and free of side effects: validation runs cases in parallel, and "model plus effect"
  // wraps a model as a model.
  virtual PressureBreakdown predict(const Case& c) const = 0;
};

// Options a model is built with, by name (e.g. "layer_thickness_m" -> 0.003). Models reject
// names they do not know.
using ModelOptions = std::map<std::string, double>;

class ModelRegistry {
 public:
  // A model is built from its options and the data tables it takes (Entry::tables), read by the caller.
  using Factory = std::function<std::unique_ptr<PressureModel>(const ModelOptions&, const DataTables&)>;
  // Makes a model from a name the table does not hold (e.g. a saved corrected model's file), or
  // returns nullptr.
  using Resolver = std::function<std::unique_ptr<PressureModel>(const std::string&, const DataTables&)>;

  struct Entry {
    std::string name;
    std::string summary;
    Factory factory;
    bool in_all = true;  // false: only by name, not in "all" (a model that runs for minutes per case)
    std::vector<std::string> tables;  // the data tables it is built from, by their name in data/
  };

  // The registry with every model of the program (filled by register_all_models()).
  static ModelRegistry& global();

  void add(std::string name, std::string summary, Factory factory, bool in_all = true,
           std::vector<std::string> tables = {});
  void add_resolver(Resolver resolver);
  bool contains(const std::string& name) const;
  // Throws UsageError naming the known models when the name is unknown.
  std::unique_ptr<PressureModel> make(const std::string& name, const ModelOptions& options = {},
                                      const DataTables& tables = {}) const;
  // The data tables the named models are built from (Entry::tables); a name the table does not
  // hold (a resolver's file) may stand for any model, so it takes every model's tables.
  std::vector<std::string> tables_for(const std::vector<std::string>& names) const;
  std::vector<std::string> names() const;
  // The models "all" stands for (every entry with in_all).
  std::vector<std::string> names_in_all() const;
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
  std::vector<Resolver> resolvers_;
};

// Rejects options the model does not know (called by factories).
void require_known_options(const std::string& model, const ModelOptions& options,
                           const std::vector<std::string>& known);
// The value of option `key`, or `fallback` when it is not given.
double option_or(const ModelOptions& options, const std::string& key, double fallback);

}  // namespace pumpsim
