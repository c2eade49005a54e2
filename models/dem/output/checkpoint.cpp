#include "models/dem/output/checkpoint.hpp"

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <cstdio>
#include <sstream>
#include <unistd.h>

#include "src/core/errors.hpp"
#include "src/io/csv.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

namespace {

constexpr const char* kFormat = "pumpsim-dem-checkpoint-2";  // 2: checksums and identity
constexpr const char* kRunFile = "run.json";
constexpr const char* kManifest = "checkpoint.json";

// Set by the handler, read between steps. Only a sig_atomic_t store happens in the handler
// (async-signal-safe); SA_RESETHAND makes a second Ctrl-C stop the program at once (the previous
// checkpoint stays whole: every file is renamed into place).
volatile std::sig_atomic_t g_stop_signal = 0;
// 1 while a case is set up (before its first step): there is nothing to save, so a signal ends the
// program at once (SA_RESETHAND has restored the default action; the signal is raised again).
volatile std::sig_atomic_t g_in_setup = 0;

extern "C" void on_stop_signal(int signal_number) {
  g_stop_signal = signal_number;
  if (g_in_setup) {
    static const char message[] = "\npumpsim: stopped by a signal during the set-up (no checkpoint yet: nothing to resume)\n";
    (void)!::write(STDERR_FILENO, message, sizeof message - 1);
    ::raise(signal_number);  // delivered when the handler returns: the default action, the program ends
  }
}

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string read_whole_file(const std::string& path) {
  // A checkpoint file is a regular file of bounded size (not a FIFO, not /dev/zero). Assumption:
  // 16 GiB, far above a full-scale case's state (about 100 bytes x 10 fields per particle).
  return read_input_file(path, std::size_t(16) << 30);
}

// The words of a command that define the case: without the flags that only steer the run.
std::vector<std::string> case_words(const std::vector<std::string>& command) {
  static const std::vector<std::pair<std::string, bool>> run_flags = {
      {"--out", true}, {"--resume", false}, {"--replace", false}, {"--stop-at-step", true},
      {"--checkpoint-minutes", true}, {"--quiet", false}};
  std::vector<std::string> out;
  for (std::size_t i = 0; i < command.size(); ++i) {
    bool skip = false;
    for (const auto& [flag, valued] : run_flags) {
      if (command[i] == flag) {
        skip = true;
        if (valued) ++i;
        break;
      }
      if (command[i].rfind(flag + "=", 0) == 0) {
        skip = true;
        break;
      }
    }
    if (!skip) out.push_back(command[i]);
  }
  return out;
}

std::string flag_value(const std::vector<std::string>& command, const std::string& flag) {
  for (std::size_t i = 0; i + 1 < command.size(); ++i)
    if (command[i] == flag) return command[i + 1];
  for (const auto& w : command)
    if (w.rfind(flag + "=", 0) == 0) return w.substr(flag.size() + 1);
  return {};
}

nlohmann::json identity_json(const CheckpointIdentity& id, bool with_particles) {
  nlohmann::json j = {{"case", id.case_name}, {"mix", id.mix}, {"case_key", id.case_key}};
  if (with_particles) j["particles"] = id.particles;
  return j;
}

CheckpointIdentity identity_of(const std::vector<std::string>& command) {
  CheckpointIdentity id;
  id.case_name = command.size() >= 2 ? command[0] + " " + command[1] : std::string();
  id.mix = flag_value(command, "--mix");
  id.case_key = case_key(command);
  return id;
}

// What differs between two identities, "" when nothing does (particles not compared).
std::string identity_difference(const CheckpointIdentity& a, const CheckpointIdentity& b) {
  std::string d;
  if (a.case_name != b.case_name) d += fmt::format("case '{}' against '{}'; ", a.case_name, b.case_name);
  if (a.mix != b.mix) d += fmt::format("mix '{}' against '{}'; ", a.mix, b.mix);
  if (a.case_key != b.case_key) d += fmt::format("case spec key {} against {}; ", a.case_key, b.case_key);
  if (!d.empty()) d.resize(d.size() - 2);
  return d;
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

void announce_setup(const std::string& what) { std::fprintf(stderr, "%s\n", what.c_str()); }

std::string checksum_hex(std::string_view bytes) {
  // FNV-1a over 8-byte words (then the tail byte by byte): fast on the tens of MB of a state file.
  std::uint64_t h = 1469598103934665603ull;
  constexpr std::uint64_t prime = 1099511628211ull;
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t w;
    std::memcpy(&w, bytes.data() + i, 8);
    h = (h ^ w) * prime;
    h ^= h >> 29;
  }
  for (; i < bytes.size(); ++i) h = (h ^ static_cast<unsigned char>(bytes[i])) * prime;
  h ^= bytes.size();
  h *= prime;
  h ^= h >> 32;
  return fmt::format("{:016x}", h);
}

std::string case_key(const std::vector<std::string>& command) {
  std::string joined;
  for (const auto& w : case_words(command)) joined += w + '\x1f';
  return checksum_hex(joined);
}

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
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, 0, 0, fmt::format("not valid JSON: {}", e.what()));
  }
  CheckpointManifest m;
  try {
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string())
      throw InputError(path, 0, 0, fmt::format("expected the fields of a pumpsim checkpoint: \"format\": \"{}\" missing",
                                               kFormat));
    if (j.at("format").get<std::string>() != kFormat)
      throw InputError(path, 0, 0, fmt::format("expected \"format\": \"{}\", found \"{}\" (a checkpoint of another "
                                               "pumpsim version: start the run again)", kFormat,
                                               j.at("format").get<std::string>()));
    const std::string stored = j.at("manifest_checksum").get<std::string>();
    nlohmann::json rest = j;
    rest.erase("manifest_checksum");
    if (checksum_hex(rest.dump()) != stored)
      throw InputError(path, 0, 0, fmt::format("checksum {} of the manifest differs from the one it carries ({}): the "
                                               "file was changed or damaged; refused", checksum_hex(rest.dump()), stored));
    m.simulation_checksum = j.at("simulation_checksum").get<std::string>();
    m.case_checksum = j.at("case_checksum").get<std::string>();
    const auto& id = j.at("identity");
    m.identity.case_name = id.at("case").get<std::string>();
    m.identity.mix = id.at("mix").get<std::string>();
    m.identity.case_key = id.at("case_key").get<std::string>();
    m.identity.particles = id.at("particles").get<std::uint64_t>();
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
    if (name->empty() || name->find('/') != std::string::npos || *name == "." || *name == ".." ||
        !std::filesystem::is_regular_file(join_path(folder, *name)))
      throw InputError(path, 0, 0, fmt::format("names '{}', which is not a file of the checkpoint folder", *name));
  return m;
}

namespace {
// The bytes of a checkpoint file, refused unless their checksum is the manifest's.
std::string verified_file(const std::string& folder, const std::string& name, const std::string& expected) {
  const std::string path = join_path(folder, name);
  std::string bytes = read_whole_file(path);
  const std::string found = checksum_hex(bytes);
  if (found != expected)
    throw InputError(path, 0, 0, fmt::format("checksum {} differs from checkpoint.json's {}: the file was damaged or "
                                             "comes from another checkpoint; refused (start the run again with --replace)",
                                             found, expected));
  return bytes;
}
}  // namespace

RunControl::RunControl(CheckpointOptions options) : options_(std::move(options)) {
  start_clock_s_ = steady_seconds();
  last_checkpoint_s_ = start_clock_s_;
  if (options_.lock_folder && !options_.out_dir.empty()) lock_ = std::make_unique<FolderLock>(options_.out_dir);
  const std::string folder = checkpoint_folder(options_.out_dir);
  const std::string run_file = join_path(options_.out_dir, kRunFile);
  if (options_.resume) {
    manifest_ = read_checkpoint_manifest(folder);
    const std::string manifest_path = join_path(folder, kManifest);
    // The files, each against its checksum (before any set-up time is spent).
    verified_file(folder, manifest_.simulation_file, manifest_.simulation_checksum);
    verified_file(folder, manifest_.case_file, manifest_.case_checksum);
    // The checkpoint must be of this folder's run and of the command resuming it.
    if (!std::filesystem::is_regular_file(run_file))
      throw InputError(run_file, 0, 0, "missing: this folder does not say which run it belongs to, so its checkpoint "
                                       "cannot be checked; refused");
    CheckpointIdentity folder_id;
    try {
      const auto j = nlohmann::json::parse(read_whole_file(run_file));
      folder_id.case_name = j.at("case").get<std::string>();
      folder_id.mix = j.at("mix").get<std::string>();
      folder_id.case_key = j.at("case_key").get<std::string>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError(run_file, 0, 0, fmt::format("expected the identity of a pumpsim DEM run: {}", e.what()));
    }
    if (const std::string d = identity_difference(manifest_.identity, folder_id); !d.empty())
      throw InputError(manifest_path, 0, 0, fmt::format("the checkpoint is not of this folder's run ({}: checkpoint "
                                                        "against folder); refused", d));
    if (const std::string d = identity_difference(manifest_.identity, identity_of(options_.command)); !d.empty())
      throw InputError(manifest_path, 0, 0, fmt::format("the checkpoint is not of the run being resumed ({}: checkpoint "
                                                        "against command); refused", d));
  } else if (!options_.out_dir.empty() && std::filesystem::exists(join_path(folder, kManifest))) {
    if (!options_.replace)
      throw InfeasibleError(fmt::format(
          "'{}' holds the checkpoint of a stopped run: `pumpsim dem resume {}` continues it; --replace starts afresh "
          "and deletes it", options_.out_dir, shell_word(options_.out_dir)));
    std::error_code ec;
    std::filesystem::remove_all(folder, ec);
    std::filesystem::remove(run_file, ec);
  }
  if (!options_.resume && !options_.out_dir.empty()) {  // a fresh run: its identity goes with its first checkpoint
    std::error_code ec;
    std::filesystem::remove(run_file, ec);  // of an earlier run that left no checkpoint
  }
  if (options_.interval_s > 0 || options_.stop_at_step >= 0) {
    g_stop_signal = 0;
    g_in_setup = 1;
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
  g_in_setup = 0;
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

bool RunControl::checkpoint_may_follow(std::int64_t step) const {
  if (!handlers_installed_) return false;
  return g_stop_signal != 0 || (options_.stop_at_step >= 0 && step == options_.stop_at_step) ||
         (options_.interval_s > 0 && steady_seconds() - last_checkpoint_s_ >= options_.interval_s);
}

void RunControl::between_steps(const Simulation& sim, const std::function<void(StateWriter&)>& save_case) {
  if (!handlers_installed_) return;
  g_in_setup = 0;  // stepping: a signal now writes a checkpoint
  if (sim.half_step_on()) return;  // due during the last step: after the next, at a full step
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
  const std::string simulation_checksum = checksum_hex(read_whole_file(join_path(folder, simulation_file)));
  StateWriter writer;
  if (save_case) save_case(writer);
  write_file_atomic(join_path(folder, case_file), writer.bytes(), Durability::power_loss);
  CheckpointIdentity id = identity_of(options_.command);
  id.particles = sim.particles().size();
  // The folder's run, written with its first checkpoint (a refused run leaves no folder behind);
  // never replaced, so that another run's checkpoint copied in does not match it.
  if (const std::string run_file = join_path(options_.out_dir, kRunFile); !std::filesystem::exists(run_file))
    write_file_atomic(run_file, identity_json(id, false).dump(2) + "\n", Durability::power_loss);
  std::error_code ec;
  const std::string cwd = std::filesystem::current_path(ec).string();
  nlohmann::json manifest = {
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
      {"identity", identity_json(id, true)},
      {"simulation_checksum", simulation_checksum},
      {"case_checksum", checksum_hex(writer.bytes())},
  };
  manifest["manifest_checksum"] = checksum_hex(manifest.dump());
  write_file_atomic(join_path(folder, kManifest), manifest.dump(2) + "\n", Durability::power_loss);  // the commit
  // Now the older checkpoint (and temporaries of an interrupted write) can go.
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name != kManifest && name != simulation_file && name != case_file) std::filesystem::remove(entry.path(), ec);
  }
}

Simulation RunControl::load_simulation() const {
  if (!options_.resume) throw std::logic_error("RunControl::load_simulation: not resuming");
  const std::string folder = checkpoint_folder(options_.out_dir);
  // Verified again as read: the file may have changed since the constructor checked it.
  verified_file(folder, manifest_.simulation_file, manifest_.simulation_checksum);
  Simulation sim = Simulation::load(join_path(folder, manifest_.simulation_file));
  if (sim.particles().size() != manifest_.identity.particles)
    throw InputError(join_path(folder, kManifest), 0, 0,
                     fmt::format("the state file holds {} particles, the checkpoint's identity {}; refused",
                                 sim.particles().size(), manifest_.identity.particles));
  return sim;
}

StateReader RunControl::case_state() const {
  if (!options_.resume) throw std::logic_error("RunControl::case_state: not resuming");
  const std::string folder = checkpoint_folder(options_.out_dir);
  return StateReader(verified_file(folder, manifest_.case_file, manifest_.case_checksum), join_path(folder, manifest_.case_file));
}

void RunControl::finished() {
  if (options_.out_dir.empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(checkpoint_folder(options_.out_dir), ec);
  std::filesystem::remove(join_path(options_.out_dir, kRunFile), ec);
}

double run_steps(Simulation& sim, std::int64_t total_steps, const std::vector<Observer*>& observers,
                 RunControl& control, const std::function<void(StateWriter&)>& save_case) {
  const auto t0 = std::chrono::steady_clock::now();
  while (sim.step_count() < total_steps) {
    control.between_steps(sim, save_case);
    const std::int64_t next = sim.step_count() + 1;
    sim.step(next < total_steps && next_step_unread(observers, next) && !control.checkpoint_may_follow(next));
    for (auto* o : observers) o->on_step(sim);
  }
  for (auto* o : observers) o->on_finish(sim);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() + control.wall_seconds_before();
}

}  // namespace pumpsim::dem
