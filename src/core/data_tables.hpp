// The data tables a model is built from, each the name and text of its file. They are read at the
// edge (the CLI: the user's files where a flag gives them, else the bundled data/) and passed in:
// a model parses what it needs and opens no data file itself, so `--mixes FILE` reaches every model.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace pumpsim {

struct DataTable {
  std::string file;  // where the text came from, for messages
  std::string text;
};

class DataTables {
 public:
  // Keyed by the table's name in data/ ("mixes.csv", "circuits/dem_pipe.csv").
  void set(const std::string& name, DataTable table) { tables_[name] = std::move(table); }
  bool contains(const std::string& name) const { return tables_.count(name) > 0; }
  // Throws std::invalid_argument naming the table when it was not given (a caller's mistake: the
  // registry says which tables each model takes).
  const DataTable& at(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  std::map<std::string, DataTable> tables_;
};

}  // namespace pumpsim
