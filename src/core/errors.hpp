// Error types. InputError carries where a bad input sits (file, line, column) and what was expected;
// the CLI prints it and exits with kExitInput, having written nothing.
#pragma once
#include <stdexcept>
#include <string>
#include <vector>

namespace pumpsim {

// Exit codes of the pumpsim executable (documented in --help).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;   // a run failed (unstable simulation, plot tool missing...)
inline constexpr int kExitUsage = 2;     // bad command line
inline constexpr int kExitInput = 3;     // bad input file
inline constexpr int kExitInfeasible = 4;  // the request was refused before running (limits)
inline constexpr int kExitInterrupted = 5;  // a DEM run stopped (SIGINT, SIGTERM): checkpoint written

struct Diagnostic {
  std::string file;
  int line = 0;    // 1-based; 0 when the whole file is meant
  int column = 0;  // 1-based character column; 0 when the whole line is meant
  std::string message;
  std::string str() const;
};

class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  InputError(std::string file, int line, int column, std::string message);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// A command-line value that is wrong (named flag, what was expected).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Library messages name the parameter a user can change, never a command-line flag: `param("mp_diameter_m")`
// writes `mp_diameter_m` (between backquotes), and the CLI shows its own flag in its place
// (src/cli/flag_names.hpp: --mp-diameter-mm). A caller of the library reads the parameter's name.
inline std::string param(const std::string& name) { return "`" + name + "`"; }

// A request that cannot be run (memory, stability, geometry), refused before starting.
class InfeasibleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A long run stopped on request (SIGINT, SIGTERM, --stop-at-step) after writing a checkpoint; the
// message says how to resume (models/dem/output/checkpoint.hpp).
class InterruptedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pumpsim
