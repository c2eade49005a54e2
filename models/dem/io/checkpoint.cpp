#include "models/dem/io/checkpoint.hpp"

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/core/errors.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

namespace {

constexpr const char* kFormat = "pumpsim-dem-checkpoint-1";
constexpr const char* kManifest = "checkpoint.json";

// Set by the handler, read between steps. Only a sig_atomic_t store happens in the handler
// (async-signal-safe); SA_RESETHAND makes a second Ctrl-C stop the program at once (the previous
// checkpoint stays whole: every file is renamed into place).
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int signal_number) { g_stop_signal = signal_number; }

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string read_whole_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the checkpoint file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string signal_name(int s) { return s == SIGINT ? "SIGINT" : (s == SIGTERM ? "SIGTERM" : fmt::format("signal {}", s)); }

// A word as the shell reads it back (quoted when it holds anything but plain characters).
std::string shell_word(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789/._-+=:,") ==
                        std::string::npos)
    return w;
  std::string out = "'";
  for (char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

int pending_stop_signal() { return g_stop_signal; }

void StateWriter::str(const std::string& s) {
  pod<std::uint64_t>(s.size());
  bytes_ += s;
}

void StateWriter::strings(const std::vector<std::string>& v) {
  pod<std::uint64_t>(v.size());
  for (const auto& s : v) str(s);
}

std::string StateReader::str() {
  const auto n = pod<std::uint64_t>();
  need(n);
  std::string s = bytes_.substr(at_, n);
  at_ += n;
  return s;
}

std::vector<std::string> StateReader::strings() {
  const auto n = pod<std::uint64_t>();
  if (n > bytes_.size()) fail("impossible number of strings");
  std::vector<std::string> v;
  for (std::uint64_t k = 0; k < n; ++k) v.push_back(str());
  return v;
}

void StateReader::expect_end() const {
  if (at_ != bytes_.size())
    fail(fmt::format("{} bytes left unread at the end (written by another version?)", bytes_.size() - at_));
}

void StateReader::need(std::size_t n) const {
  if (n > bytes_.size() || at_ > bytes_.size() - n)
    fail(fmt::format("truncated: needed {} more bytes at offset {} of {}", n, at_, bytes_.size()));
}

void StateReader::fail(const std::string& what) const {
  throw InputError(path_, 0, 0, "damaged " + what_ + ": " + what);
}

std::string checkpoint_folder(const std::string& out_dir) { return join_path(out_dir, "checkpoint"); }

CheckpointManifest read_checkpoint_manifest(const std::string& folder) {
  const std::string path = join_path(folder, kManifest);
  if (!std::filesystem::exists(path))
    throw InputError(path, 0, 0, "no checkpoint here: nothing to resume (a run writes it every --checkpoint-minutes "
                                 "and when it is stopped by SIGINT or SIGTERM; a finished run removes it)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_whole_file(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, 0, 0, fmt::format("not valid JSON: {}", e.what()));
  }
  CheckpointManifest m;
  try {
    if (j.at("format").get<std::string>() != kFormat)
      throw InputError(path, 0, 0, fmt::format("expected \"format\": \"{}\"", kFormat));
    m.command = j.at("command").get<std::vector<std::string>>();
    m.working_directory = j.at("working_directory").get<std::string>();
    m.step = j.at("step").get<std::int64_t>();
    m.time_s = j.at("time_s").get<double>();
    m.wall_seconds = j.at("wall_seconds").get<double>();
    m.reason = j.at("reason").get<std::string>();
    m.simulation_file = j.at("simulation_file").get<std::string>();
    m.case_file = j.at("case_file").get<std::string>();
    m.label = j.value("label", std::string());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, 0, fmt::format("expected the fields of a pumpsim checkpoint: {}", e.what()));
  }
  if (m.command.size() < 2)
    throw InputError(path, 0, 0, "\"command\" must hold the words of the run, e.g. [\"dem\", \"pump\", ...]");
  for (const auto* name : {&m.simulation_file, &m.case_file})
    if (name->empty() || name->find('/') != std::string::npos || !std::filesystem::exists(join_path(folder, *name)))
      throw InputError(path, 0, 0, fmt::format("names '{}', which is not a file of the checkpoint folder", *name));
  return m;
}

RunControl::RunControl(CheckpointOptions options) : options_(std::move(options)) {
  start_clock_s_ = steady_seconds();
  last_checkpoint_s_ = start_clock_s_;
  if (options_.resume) manifest_ = read_checkpoint_manifest(checkpoint_folder(options_.out_dir));
  if (options_.interval_s > 0 || options_.stop_at_step >= 0) {
    g_stop_signal = 0;
    struct sigaction action {};
    action.sa_handler = on_stop_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;  // a second signal acts as if there were no handler
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
    handlers_installed_ = true;
  }
}

RunControl::~RunControl() {
  if (!handlers_installed_) return;
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

void RunControl::between_steps(const Simulation& sim, const std::function<void(StateWriter&)>& save_case) {
  if (!handlers_installed_) return;
  const int signal_number = g_stop_signal;
  const bool at_stop_step = options_.stop_at_step >= 0 && sim.step_count() == options_.stop_at_step;
  if (signal_number != 0 || at_stop_step) {
    const std::string reason = signal_number != 0 ? signal_name(signal_number) : "stop-at-step";
    write_checkpoint(sim, save_case, reason);
    throw InterruptedError(fmt::format(
        "stopped by {} at step {} (t = {:.6g} s); checkpoint written to {}\nresume with: pumpsim dem resume {}",
        signal_number != 0 ? reason : "--stop-at-step", sim.step_count(), sim.time_s(),
        checkpoint_folder(options_.out_dir), shell_word(options_.out_dir)));
  }
  if (options_.interval_s > 0 && steady_seconds() - last_checkpoint_s_ >= options_.interval_s) {
    write_checkpoint(sim, save_case, "interval");
    last_checkpoint_s_ = steady_seconds();
  }
}

void RunControl::write_checkpoint(const Simulation& sim, const std::function<void(StateWriter&)>& save_case,
                                  const std::string& reason) {
  if (options_.out_dir.empty()) throw std::logic_error("RunControl: a checkpoint needs an output folder");
  const std::string folder = checkpoint_folder(options_.out_dir);
  ensure_directory(folder);
  sync_to_disk(folder);  // its entry in the output folder, should the folder be new
  const std::string simulation_file = fmt::format("simulation-{:012d}.bin", sim.step_count());
  const std::string case_file = fmt::format("case-{:012d}.bin", sim.step_count());
  // Durable before the commit names them: a power loss then keeps either this checkpoint or the last.
  sim.save(join_path(folder, simulation_file));
  sync_to_disk(join_path(folder, simulation_file));
  StateWriter writer;
  if (save_case) save_case(writer);
  write_file_atomic(join_path(folder, case_file), writer.bytes(), Durability::power_loss);
  std::error_code ec;
  const std::string cwd = std::filesystem::current_path(ec).string();
  const nlohmann::json manifest = {
      {"format", kFormat},
      {"command", options_.command},
      {"working_directory", cwd},
      {"step", sim.step_count()},
      {"time_s", sim.time_s()},
      {"particles", sim.particles().size()},
      {"threads", sim.config().threads},
      {"wall_seconds", wall_seconds_before() + steady_seconds() - start_clock_s_},
      {"reason", reason},
      {"label", label_},
      {"simulation_file", simulation_file},
      {"case_file", case_file},
      {"resume", "pumpsim dem resume " + shell_word(options_.out_dir)},
  };
  write_file_atomic(join_path(folder, kManifest), manifest.dump(2) + "\n", Durability::power_loss);  // the commit
  // Now the older checkpoint (and temporaries of an interrupted write) can go.
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name != kManifest && name != simulation_file && name != case_file) std::filesystem::remove(entry.path(), ec);
  }
}

Simulation RunControl::load_simulation() const {
  if (!options_.resume) throw std::logic_error("RunControl::load_simulation: not resuming");
  return Simulation::load(join_path(checkpoint_folder(options_.out_dir), manifest_.simulation_file));
}

StateReader RunControl::case_state() const {
  if (!options_.resume) throw std::logic_error("RunControl::case_state: not resuming");
  const std::string path = join_path(checkpoint_folder(options_.out_dir), manifest_.case_file);
  return StateReader(read_whole_file(path), path);
}

void RunControl::finished() {
  if (options_.out_dir.empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(checkpoint_folder(options_.out_dir), ec);
}

double run_steps(Simulation& sim, std::int64_t total_steps, const std::vector<Observer*>& observers,
                 RunControl& control, const std::function<void(StateWriter&)>& save_case) {
  const auto t0 = std::chrono::steady_clock::now();
  while (sim.step_count() < total_steps) {
    control.between_steps(sim, save_case);
    sim.step();
    for (auto* o : observers) o->on_step(sim);
  }
  for (auto* o : observers) o->on_finish(sim);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() + control.wall_seconds_before();
}

}  // namespace pumpsim::dem
