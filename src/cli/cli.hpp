// The command-line front end: a table of subcommands and the helpers they share.
// Boost.Program_options lives only in src/cli.
#pragma once
#include <boost/program_options.hpp>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pumpsim::cli {

namespace po = boost::program_options;
using Args = std::vector<std::string>;  // the words after the subcommand's name

struct Command {
  std::string name;
  std::string summary;
  std::function<int(const Args&)> run;
};

// Every subcommand, in the order `pumpsim --help` lists them.
const std::vector<Command>& commands();

// Runs the program (what main() calls); returns the exit code. Errors are printed here.
int run(int argc, const char* const* argv);
int run(const Args& words);  // words[0] is the subcommand

// Fills the model registry once (analytical, DEM, saved corrected models).
void register_all_models();

// Parses a subcommand's words. Returns false when --help was asked (help already printed).
// `usage` is "pumpsim predict [options]", `examples` a few lines of real commands.
bool parse_args(const Args& args, const po::options_description& options, po::variables_map& vm,
                std::string_view usage, std::string_view description, std::string_view examples,
                const po::positional_options_description* positional = nullptr);

// The value of a string flag holding a number with a unit (e.g. --flow-m3h 15), checked.
double quantity(const po::variables_map& vm, const std::string& flag, std::string_view unit,
                double min, double max);
// Same, or nullopt when the flag is absent.
std::optional<double> optional_quantity(const po::variables_map& vm, const std::string& flag,
                                        std::string_view unit, double min, double max);
// The value of a flag holding a whole number (a count), checked: `fallback` when the flag is
// absent; UsageError outside [min, max] or when not whole.
long whole_number(const po::variables_map& vm, const std::string& flag, long fallback, long min, long max);

// Splits "a,b,c" (a name given twice counts once); "all" expands to every registered model.
// UsageError for an unknown model or when no name is given.
std::vector<std::string> model_list(const std::string& text);

}  // namespace pumpsim::cli
