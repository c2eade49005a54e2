#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <iostream>
#include <mutex>
#include <sstream>

#include "models/analytical/register.hpp"
#include "models/dem/register.hpp"
#include "validation/diagnose/corrected_model.hpp"
#include "src/cli/cli.hpp"
#include "src/core/errors.hpp"
#include "src/core/pressure_model.hpp"
#include "src/io/csv.hpp"
#include "src/io/number.hpp"

namespace pumpsim::cli {

int cmd_models(const Args& args);
int cmd_diagnose(const Args& args);
int cmd_synth(const Args& args);
int cmd_predict(const Args& args);
int cmd_validate(const Args& args);
int cmd_sweep(const Args& args);
int cmd_mix(const Args& args);
int cmd_export(const Args& args);
int cmd_dem(const Args& args);

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"models", "list the registered pressure models", cmd_models},
      {"predict", "pressure of a pipeline by one model or all", cmd_predict},
      {"validate", "every model against the measured data: report, metrics, plots", cmd_validate},
      {"sweep", "every model's loss per metre over a range of one input", cmd_sweep},
      {"mix", "Excess Paste Theory: a mix's DEM phases, paste layer and particles", cmd_mix},
      {"export", "the DEM pump case as a LIGGGHTS 3.8 input deck (full scale, for a cluster)", cmd_export},
      {"dem", "the DEM engine: impact and calibration tests, speed benchmark", cmd_dem},
      {"diagnose", "residual -> missing effect -> corrected model, before and after", cmd_diagnose},
      {"synth", "a synthetic measurement table with an injected effect and noise", cmd_synth},
  };
  return table;
}

void register_all_models() {
  static std::once_flag once;
  std::call_once(once, [] {
    register_analytical_models(ModelRegistry::global());
    register_dem_models(ModelRegistry::global());
    register_corrected_model_resolver(ModelRegistry::global());  // saved `diagnose` models by file name
  });
}

static void print_main_help() {
  std::string text =
      "pumpsim: the pressure needed to pump fresh concrete through a pipe, predicted by an\n"
      "analytical model (Kaplan's lubricating layer, eq. 13; the Chinese pumping code JGJ/T 10)\n"
      "and a reduced DEM, and checked against measured data.\n\n"
      "usage: pumpsim <command> [options]     pumpsim <command> --help\n\ncommands:\n";
  for (const auto& c : commands()) text += fmt::format("  {:<10} {}\n", c.name, c.summary);
  text +=
      "\nexamples:\n"
      "  pumpsim predict --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 50\n"
      "  pumpsim validate --out out/report\n"
      "\nUnits: SI inside; every flag and CSV column names its unit (--flow-m3h, diameter_mm).\n"
      "Exit codes: 0 success, 1 run failed, 2 bad command line, 3 bad input file,\n"
      "            4 request refused before running (limits), 5 DEM run stopped by a signal\n"
      "            (a checkpoint was written: `pumpsim dem resume DIR` continues it).\n";
  std::fputs(text.c_str(), stdout);
}

int run(const Args& words) {
  if (words.empty() || words[0] == "--help" || words[0] == "-h" || words[0] == "help") {
    print_main_help();
    return words.empty() ? kExitUsage : kExitOk;
  }
  if (words[0] == "--version") {
    std::puts("pumpsim 0.1.0");
    return kExitOk;
  }
  for (const auto& c : commands()) {
    if (c.name != words[0]) continue;
    // Every word goes into JSON outputs (the command line is their provenance): it must be UTF-8.
    for (std::size_t i = 1; i < words.size(); ++i)
      if (const std::size_t at = invalid_utf8_at(words[i]); at != std::string::npos) {
        std::fprintf(stderr, "pumpsim %s: argument %zu has byte 0x%02X at position %zu, which is not UTF-8 text\n",
                     c.name.c_str(), i, static_cast<unsigned>(static_cast<unsigned char>(words[i][at])), at + 1);
        return kExitUsage;
      }
    try {
      register_all_models();
      return c.run(Args(words.begin() + 1, words.end()));
    } catch (const InputError& e) {
      std::fprintf(stderr, "%s\npumpsim: input rejected; nothing was written.\n", e.what());
      return kExitInput;
    } catch (const UsageError& e) {
      std::fprintf(stderr, "pumpsim %s: %s\n(see `pumpsim %s --help`)\n", c.name.c_str(), e.what(),
                   c.name.c_str());
      return kExitUsage;
    } catch (const po::error& e) {
      std::fprintf(stderr, "pumpsim %s: %s\n(see `pumpsim %s --help`)\n", c.name.c_str(), e.what(),
                   c.name.c_str());
      return kExitUsage;
    } catch (const InfeasibleError& e) {
      std::fprintf(stderr, "pumpsim %s: refused: %s\n", c.name.c_str(), e.what());
      return kExitInfeasible;
    } catch (const InterruptedError& e) {
      std::fprintf(stderr, "\npumpsim %s: %s\n", c.name.c_str(), e.what());
      return kExitInterrupted;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pumpsim %s: error: %s\n", c.name.c_str(), e.what());
      return kExitFailure;
    }
  }
  std::fprintf(stderr, "pumpsim: unknown command '%s' (see `pumpsim --help`)\n", words[0].c_str());
  return kExitUsage;
}

int run(int argc, const char* const* argv) {
  Args words;
  for (int i = 1; i < argc; ++i) words.emplace_back(argv[i]);
  return run(words);
}

bool parse_args(const Args& args, const po::options_description& options, po::variables_map& vm,
                std::string_view usage, std::string_view description, std::string_view examples,
                const po::positional_options_description* positional) {
  po::options_description all(options);
  all.add_options()("help,h", "show this help");
  auto parser = po::command_line_parser(args).options(all);
  if (positional) parser.positional(*positional);
  const po::parsed_options parsed = parser.run();
  // Without a positional description Boost drops a stray word ("--flow-m3h 15 m3/h"): refuse it.
  for (const auto& o : parsed.options)
    if (!positional && o.position_key >= 0)
      throw UsageError(fmt::format("unexpected word '{}': every value follows its --flag",
                                   o.value.empty() ? std::string() : o.value.front()));
  po::store(parsed, vm);
  if (vm.count("help")) {
    std::ostringstream text;
    text << "usage: " << usage << "\n\n" << description << "\n\n" << all << "\n";
    if (!examples.empty()) text << "examples:\n" << examples << "\n";
    std::fputs(text.str().c_str(), stdout);
    return false;
  }
  po::notify(vm);
  return true;
}

std::optional<double> optional_quantity(const po::variables_map& vm, const std::string& flag,
                                        std::string_view unit, double min, double max) {
  if (!vm.count(flag)) return std::nullopt;
  return parse_flag_value(flag, vm[flag].as<std::string>(), unit, min, max);
}

double quantity(const po::variables_map& vm, const std::string& flag, std::string_view unit,
                double min, double max) {
  const auto v = optional_quantity(vm, flag, unit, min, max);
  if (!v) throw UsageError(fmt::format("--{} is required", flag));
  return *v;
}

std::vector<std::string> model_list(const std::string& text) {
  if (trim(text) == "all") return ModelRegistry::global().names_in_all();
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))  // a name given twice counts once
    if (const std::string name(trim(item)); !name.empty() && std::find(out.begin(), out.end(), name) == out.end())
      out.push_back(name);
  if (out.empty()) throw UsageError(fmt::format("no model named in '{}': give names (kaplan,jgj) or 'all'", text));
  for (const auto& name : out) ModelRegistry::global().make(name);  // unknown names fail here
  return out;
}

}  // namespace pumpsim::cli
