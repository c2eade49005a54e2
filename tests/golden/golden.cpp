#include "tests/golden/golden.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

#include "src/io/csv.hpp"

extern char** environ;

namespace pumpsim::golden {

using nlohmann::json;

const std::set<std::string>& ignored_keys() {
  // Timings and speeds of the machine (the run's outputs are the rest).
  static const std::set<std::string> keys = {"wall_time_s",   "cpu_time_s",     "wall_time_by_stage_s",
                                             "wall_seconds",  "cpu_seconds",    "settle_seconds",
                                             "particle_steps_per_s", "particle_steps_per_second"};
  return keys;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

namespace {

std::string number_text(double v) { return fmt::format("{:.17g}", v); }

// Whether two numbers agree; `extra` widens the allowed difference (a CSV cell's printed digit).
bool close(double stored, double now, const Tolerance& t, double extra = 0) {
  if (stored == now) return true;  // also equal infinities
  if (!std::isfinite(stored) || !std::isfinite(now)) return false;
  const double allowed = t.relative * std::max(std::fabs(stored), std::fabs(now)) + t.absolute + extra;
  return std::fabs(now - stored) <= allowed;
}

std::string number_difference(double stored, double now) {
  const double scale = std::max(std::fabs(stored), std::fabs(now));
  return fmt::format("stored {}, now {} (difference {:.3g}, relative {:.3g})", number_text(stored), number_text(now),
                     now - stored, scale > 0 ? std::fabs(now - stored) / scale : 0.0);
}

std::string short_dump(const json& j) {
  std::string s = j.dump();
  if (s.size() > 120) s.replace(117, std::string::npos, "...");
  return s;
}

// Two texts that differ, shown around where they first do.
std::string string_difference(const std::string& a, const std::string& b) {
  if (a.size() <= 80 && b.size() <= 80) return "stored \"" + a + "\", now \"" + b + "\"";
  std::size_t at = 0;
  while (at < a.size() && at < b.size() && a[at] == b[at]) ++at;
  const std::size_t from = at > 30 ? at - 30 : 0;
  const auto window = [&](const std::string& s) {
    return (from > 0 ? "..." : "") + s.substr(std::min(from, s.size()), 70) + (s.size() > from + 70 ? "..." : "");
  };
  return fmt::format("differs from character {}: stored \"{}\", now \"{}\"", at + 1, window(a), window(b));
}

void compare_json(const std::string& file, const std::string& path, const json& stored, const json& now,
                  const Tolerance& t, std::vector<std::string>& out) {
  const std::string where = file + ": " + (path.empty() ? "/" : path);
  if (stored.is_number() && now.is_number()) {
    const double a = stored.get<double>(), b = now.get<double>();
    if (!close(a, b, t)) out.push_back(where + ": " + number_difference(a, b));
    return;
  }
  if (stored.type() != now.type()) {
    out.push_back(where + ": stored " + short_dump(stored) + ", now " + short_dump(now));
    return;
  }
  if (stored.is_object()) {
    for (auto it = stored.begin(); it != stored.end(); ++it) {
      if (ignored_keys().count(it.key())) continue;
      if (!now.contains(it.key()))
        out.push_back(fmt::format("{}: {}/{}: stored {}, missing now", file, path, it.key(), short_dump(it.value())));
      else
        compare_json(file, path + "/" + it.key(), it.value(), now.at(it.key()), t, out);
    }
    for (auto it = now.begin(); it != now.end(); ++it)
      if (!ignored_keys().count(it.key()) && !stored.contains(it.key()))
        out.push_back(
            fmt::format("{}: {}/{}: not in the stored file, now {}", file, path, it.key(), short_dump(it.value())));
    return;
  }
  if (stored.is_array()) {
    if (stored.size() != now.size())
      out.push_back(fmt::format("{}: stored {} entries, now {}", where, stored.size(), now.size()));
    for (std::size_t i = 0; i < std::min(stored.size(), now.size()); ++i)
      compare_json(file, fmt::format("{}[{}]", path, i), stored[i], now[i], t, out);
    return;
  }
  if (stored.is_string()) {
    const auto& a = stored.get_ref<const std::string&>();
    const auto& b = now.get_ref<const std::string&>();
    if (a != b) out.push_back(where + ": " + string_difference(a, b));
    return;
  }
  if (stored != now) out.push_back(where + ": stored " + short_dump(stored) + ", now " + short_dump(now));
}

// The whole cell as a number, or nothing.
bool parse_number(const std::string& cell, double& value) {
  if (cell.empty()) return false;
  char* end = nullptr;
  errno = 0;
  value = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size() && errno != ERANGE;
}

}  // namespace

std::vector<std::string> compare_json_text(const std::string& file, const std::string& stored, const std::string& now,
                                           const Tolerance& tolerance) {
  std::vector<std::string> out;
  json a, b;
  try {
    a = json::parse(stored);
  } catch (const std::exception& e) {
    return {file + ": the stored file is not JSON: " + e.what()};
  }
  try {
    b = json::parse(now);
  } catch (const std::exception& e) {
    return {file + ": the new output is not JSON: " + e.what()};
  }
  compare_json(file, "", a, b, tolerance, out);
  return out;
}

double last_digit_unit(const std::string& cell) {
  double value = 0;
  if (!parse_number(cell, value)) return 0;
  std::string mantissa = cell;
  int exponent = 0;
  if (const auto e = cell.find_first_of("eE"); e != std::string::npos) {
    mantissa = cell.substr(0, e);
    exponent = std::atoi(cell.c_str() + e + 1);
  }
  const auto dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  return std::pow(10.0, exponent - decimals);
}

std::vector<std::string> compare_csv_text(const std::string& file, const std::string& stored, const std::string& now,
                                          const Tolerance& tolerance) {
  CsvTable a, b;
  try {
    a = parse_csv(stored, file + " (stored)");
    b = parse_csv(now, file + " (new)");
  } catch (const std::exception& e) {
    return {file + ": " + e.what()};
  }
  std::vector<std::string> out;
  auto names = [](const CsvTable& t) {
    std::vector<std::string> n;
    for (const auto& f : t.header) n.push_back(f.text);
    return n;
  };
  if (names(a) != names(b)) {
    out.push_back(fmt::format("{}: header: stored {}, now {}", file, fmt::join(names(a), ","), fmt::join(names(b), ",")));
    return out;
  }
  if (a.rows.size() != b.rows.size())
    out.push_back(fmt::format("{}: stored {} rows, now {}", file, a.rows.size(), b.rows.size()));
  for (std::size_t r = 0; r < std::min(a.rows.size(), b.rows.size()); ++r) {
    const auto& ra = a.rows[r].fields;
    const auto& rb = b.rows[r].fields;
    const std::string row = fmt::format("row {} ({} {})", r + 1, a.header[0].text, ra.empty() ? "" : ra[0].text);
    if (ra.size() != rb.size()) {
      out.push_back(fmt::format("{}: {}: stored {} cells, now {}", file, row, ra.size(), rb.size()));
      continue;
    }
    for (std::size_t c = 0; c < ra.size(); ++c) {
      const std::string& sa = ra[c].text;
      const std::string& sb = rb[c].text;
      if (sa == sb) continue;
      const std::string where = fmt::format("{}: {}, column {}", file, row, a.header[c].text);
      double va = 0, vb = 0;
      if (parse_number(sa, va) && parse_number(sb, vb)) {
        if (!close(va, vb, tolerance, last_digit_unit(sa) * (1 + 1e-9)))
          out.push_back(where + ": " + number_difference(va, vb) + " (printed " + sa + " and " + sb + ")");
      } else {
        out.push_back(where + ": " + string_difference(sa, sb));
      }
    }
  }
  return out;
}

std::vector<std::string> compare_text(const std::string& file, const std::string& stored, const std::string& now,
                                      const Tolerance& tolerance) {
  const auto ends_with = [&](const char* ext) {
    const std::string e(ext);
    return file.size() >= e.size() && file.compare(file.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".json")) return compare_json_text(file, stored, now, tolerance);
  if (ends_with(".csv")) return compare_csv_text(file, stored, now, tolerance);
  return {file + ": no comparison for this kind of file (.json and .csv are compared)"};
}

SpawnResult spawn(const std::string& program, const std::vector<std::string>& arguments,
                  const std::vector<std::string>& extra_environment, const std::string& stdout_path) {
  SpawnResult result;
  std::vector<std::string> argv_text{program};
  argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  // The environment, each name of extra_environment replaced.
  std::vector<std::string> env_text;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const bool replaced = std::any_of(extra_environment.begin(), extra_environment.end(), [&](const std::string& x) {
      return entry.compare(0, x.find('=') + 1, x, 0, x.find('=') + 1) == 0;
    });
    if (!replaced) env_text.push_back(entry);
  }
  env_text.insert(env_text.end(), extra_environment.begin(), extra_environment.end());
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);

  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) {
    result.output = std::string("pipe: ") + std::strerror(errno);
    return result;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDERR_FILENO);
  if (stdout_path.empty())
    posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDOUT_FILENO);
  else
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[1]);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fd[1]);
  if (rc != 0) {
    ::close(pipe_fd[0]);
    result.output = "cannot start " + program + ": " + std::strerror(rc);
    return result;
  }
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fd[0], buffer, sizeof buffer);
    if (n > 0) result.output.append(buffer, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  ::close(pipe_fd[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace pumpsim::golden
