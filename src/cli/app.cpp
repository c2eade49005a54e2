#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <iostream>
#include <mutex>
#include <sstream>
#include <tuple>

#include "models/analytical/register.hpp"
#include "models/dem/register.hpp"
#include "validation/diagnose/corrected_model.hpp"
#include "src/cli/flag_names.hpp"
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
int cmd_import(const Args& args);
int cmd_dem(const Args& args);

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"models", "list the registered pressure models", cmd_models},
      {"predict", "pressure of a pipeline by one model or all", cmd_predict},
      {"validate", "every model against the measured data: report, metrics, plots", cmd_validate},
      {"sweep", "every model's loss per metre over a range of one input", cmd_sweep},
      {"mix", "Excess Paste Theory: a mix's DEM phases, paste layer and particles", cmd_mix},
      {"export", "the DEM pump case (liggghts) or slump test (liggghts-slump) as a LIGGGHTS 3.8 input deck (full scale, for a cluster)", cmd_export},
      {"import", "a LIGGGHTS run of an exported deck back into pumpsim's summary.json and plots (liggghts-slump: slump and slump-flow)", cmd_import},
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
      "usage: pumpsim <command> [options]     pumpsim <command> --help     pumpsim --version\n\ncommands:\n";
  for (const auto& c : commands()) text += fmt::format("  {:<10} {}\n", c.name, c.summary);
  text +=
      "\nexamples:\n"
      "  pumpsim predict --mix B1 --flow-m3h 15 --diameter-mm 100 --length-m 50\n"
      "  pumpsim validate --out out/report\n"
      "\n  --version  print the version\n  --help     this text\n"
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
      std::fprintf(stderr, "%s\npumpsim: input rejected; nothing was written.\n", with_flag_names(e.what()).c_str());
      return kExitInput;
    } catch (const UsageError& e) {
      std::fprintf(stderr, "pumpsim %s: %s\n(see `pumpsim %s --help`)\n", c.name.c_str(),
                   with_flag_names(e.what()).c_str(), c.name.c_str());
      return kExitUsage;
    } catch (const po::error& e) {
      std::fprintf(stderr, "pumpsim %s: %s\n(see `pumpsim %s --help`)\n", c.name.c_str(), e.what(),
                   c.name.c_str());
      return kExitUsage;
    } catch (const InfeasibleError& e) {
      std::fprintf(stderr, "pumpsim %s: refused: %s\n", c.name.c_str(), with_flag_names(e.what()).c_str());
      return kExitInfeasible;
    } catch (const InterruptedError& e) {
      std::fprintf(stderr, "\npumpsim %s: %s\n", c.name.c_str(), with_flag_names(e.what()).c_str());
      return kExitInterrupted;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pumpsim %s: error: %s\n", c.name.c_str(), with_flag_names(e.what()).c_str());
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

namespace {

// Levenshtein distance, for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// The flags of `options` closest to `word` (a prefix of a flag, or within a third of its length).
std::vector<std::string> similar_flags(const po::options_description& options, std::string word) {
  while (!word.empty() && word.front() == '-') word.erase(word.begin());
  if (const auto eq = word.find('='); eq != std::string::npos) word.resize(eq);
  // Ranked by distance, then by how close in length (--model: --models before --model-option).
  std::vector<std::tuple<std::size_t, std::size_t, std::string>> scored;
  for (const auto& o : options.options()) {
    const std::string name = o->long_name();
    if (name.empty()) continue;
    const std::size_t d = name.rfind(word, 0) == 0 || word.rfind(name, 0) == 0 ? 0 : edit_distance(word, name);
    const std::size_t length_gap = name.size() > word.size() ? name.size() - word.size() : word.size() - name.size();
    if (d <= std::max<std::size_t>(2, name.size() / 3)) scored.emplace_back(d, length_gap, name);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (const auto& entry : scored)
    if (out.size() < 3) out.push_back("--" + std::get<2>(entry));
  return out;
}

// The placeholder of a flag whose value has no name of its own ("arg"): the unit its name ends
// in (--radius-m -> m, --density-kg-m3 -> kg/m3), else VALUE.
std::string placeholder_for(const std::string& flag) {
  static const std::vector<std::pair<std::string, std::string>> suffixes = {
      {"-kg-m3", "kg/m3"}, {"-m-s", "m/s"}, {"-m3h", "m3/h"}, {"-mm", "mm"}, {"-mpa", "MPa"}, {"-pas", "Pa.s"},
      {"-pa", "Pa"},       {"-deg", "deg"}, {"-s", "s"},      {"-m", "m"},   {"-j-m2", "J/m2"}};
  for (const auto& [suffix, unit] : suffixes)
    if (flag.size() > suffix.size() && flag.compare(flag.size() - suffix.size(), suffix.size(), suffix) == 0)
      return unit;
  if (flag == "out") return "DIR";
  if (flag == "param") return "NAME=VALUE";
  if (flag == "random-covariate") return "NAME=LOW:HIGH";
  for (const char* word : {"data", "table", "summary", "file", "mixes", "materials", "grading"})
    if (flag.find(word) != std::string::npos) return "FILE";
  if (flag == "model" || flag == "mix") return "NAME";
  if (flag == "models" || flag == "effects") return "LIST";
  return "VALUE";
}

void name_placeholders(const po::options_description& options) {
  for (const auto& o : options.options()) {
    auto* semantic = const_cast<po::value_semantic*>(o->semantic().get());
    if (auto* typed = dynamic_cast<po::typed_value<std::string>*>(semantic);
        typed && typed->name().rfind("arg", 0) == 0)
      typed->value_name(placeholder_for(o->long_name()));
    if (auto* list = dynamic_cast<po::typed_value<std::vector<std::string>>*>(semantic);
        list && list->name().rfind("arg", 0) == 0)
      list->value_name(placeholder_for(o->long_name()));
  }
}

}  // namespace

bool parse_args(const Args& args, const po::options_description& options, po::variables_map& vm,
                std::string_view usage, std::string_view description, std::string_view examples,
                const po::positional_options_description* positional) {
  po::options_description all(options);
  all.add_options()("help,h", "show this help");
  name_placeholders(all);
  // No guessing: Boost would accept a prefix of a flag (--flow for --flow-m3h) without a word.
  auto parser = po::command_line_parser(args).options(all).style(po::command_line_style::default_style &
                                                                  ~po::command_line_style::allow_guessing);
  if (positional) parser.positional(*positional);
  po::parsed_options parsed(&all);
  try {
    parsed = parser.run();
  } catch (const po::unknown_option& e) {
    const auto similar = similar_flags(all, e.get_option_name());
    throw UsageError(fmt::format("unknown flag '{}'{}", e.get_option_name(),
                                 similar.empty() ? std::string()
                                                 : fmt::format("; did you mean {}?", fmt::join(similar, " or "))));
  }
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

long whole_number(const po::variables_map& vm, const std::string& flag, long fallback, long min, long max) {
  if (!vm.count(flag)) return fallback;
  const double v = parse_flag_value(flag, vm[flag].as<std::string>(), "", static_cast<double>(min),
                                    static_cast<double>(max));
  if (v != std::floor(v)) throw UsageError(fmt::format("--{} must be a whole number, got {}", flag, v));
  return static_cast<long>(v);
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
  // Unknown names fail here (a saved model's file is read and checked when it is made).
  for (const auto& name : out)
    if (!ModelRegistry::global().contains(name)) ModelRegistry::global().make(name);
  return out;
}

}  // namespace pumpsim::cli
