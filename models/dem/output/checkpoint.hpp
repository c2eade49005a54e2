// Checkpoints of a long DEM run, so that it survives an interruption and continues bit-identically.
//
// A case drives its steps through a RunControl (run_steps, or control.between_steps() before each
// sim.step() of its own loop). Between two steps the control writes a checkpoint
//   - every `interval_s` of wall time (`--checkpoint-minutes`, default 5),
//   - on SIGINT or SIGTERM (an async-signal-safe handler only sets a flag; the checkpoint is
//     written at the next step, then InterruptedError is thrown: the CLI prints how to resume and
//     exits with kExitInterrupted),
//   - at a chosen step (`--stop-at-step`, then it stops as on a signal: for tests).
// The folder OUT/checkpoint/ holds
//   checkpoint.json        the command that started the run (`pumpsim dem resume OUT` runs it again
//                          with --resume: the same parser rebuilds the case spec, the walls' motions
//                          and the observers), its working directory, step, time, wall time, reason
//   simulation-<step>.bin  Simulation::save (particles, walls, contact histories, time, step)
//   case-<step>.bin        the case's own state (observers' samples and sums, stage, monitors)
// checkpoint.json holds a checksum of each of the two files and of itself, and the run's identity
// (case, mix, particle count, key of the case spec); OUT/run.json (written with the first checkpoint)
// holds the identity of the run the folder belongs to. Each file is written atomically (temporary name + rename) and flushed to the disk (fsync of the
// file and of the folder), checkpoint.json last, naming the two others: it is the commit. Files of
// older checkpoints are removed only after it, so a kill or a power loss during a write leaves the
// previous checkpoint whole. A finished run removes the folder.
#pragma once
#include <csignal>
#include <signal.h>  // struct sigaction
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string_view>
#include <string>
#include <type_traits>
#include <vector>

#include "models/dem/engine/simulation.hpp"
#include "src/io/output.hpp"

namespace pumpsim::dem {

// State as bytes (a case's own state, the engine's state file): trivially copyable values and
// vectors of them, strings.
class StateWriter {
 public:
  template <class T> void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "StateWriter::pod needs a trivially copyable type");
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T> void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "StateWriter::vec needs trivially copyable elements");
    pod<std::uint64_t>(v.size());
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void str(const std::string& s);
  void strings(const std::vector<std::string>& v);
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what a StateWriter wrote, in the same order. Throws InputError naming the file and what
// it holds (`what`: "case state in the checkpoint", "DEM state file") when the bytes run out or a
// length is impossible.
class StateReader {
 public:
  StateReader(std::string bytes, std::string path, std::string what = "case state in the checkpoint")
      : bytes_(std::move(bytes)), path_(std::move(path)), what_(std::move(what)) {}
  template <class T> T pod() {
    static_assert(!std::is_same_v<T, bool> && !std::is_enum_v<T>, "flags and kinds are read with flag() / kind()");
    T v;
    into(v);
    return v;
  }
  // A bool as saved (one byte), refused unless 0 or 1: another byte is no bool (undefined to load).
  bool flag() {
    need(1);
    const auto b = static_cast<unsigned char>(bytes_[at_++]);
    if (b > 1) fail("byte " + std::to_string(b) + " at offset " + std::to_string(at_ - 1) + " is not a flag");
    return b == 1;
  }
  // An enum as saved (its underlying integer), refused unless one of its `count` values.
  template <class E> E kind(int count) {
    need(sizeof(E));
    std::underlying_type_t<E> raw;
    std::memcpy(&raw, bytes_.data() + at_, sizeof raw);
    at_ += sizeof(E);
    if (raw < 0 || raw >= count)
      fail(std::to_string(raw) + " at offset " + std::to_string(at_ - sizeof(E)) + " is not a valid kind");
    return static_cast<E>(raw);
  }
  // Reads into an existing value (for types without a default constructor).
  template <class T> void into(T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "StateReader::into needs a trivially copyable type");
    need(sizeof(T));
    std::memcpy(static_cast<void*>(&v), bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
  }
  template <class T> void vec(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "StateReader::vec needs trivially copyable elements");
    const auto n = pod<std::uint64_t>();
    if (n > bytes_.size() / sizeof(T)) fail("impossible array length");
    need(n * sizeof(T));
    v.resize(n);
    if (n) std::memcpy(v.data(), bytes_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
  }
  std::string str();
  std::vector<std::string> strings();
  // Throws unless every byte was read (a reader that reads less than was written is a bug).
  void expect_end() const;

 private:
  void need(std::size_t n) const;
  [[noreturn]] void fail(const std::string& what) const;
  std::string bytes_, path_, what_;
  std::size_t at_ = 0;
};

struct CheckpointOptions {
  std::string out_dir;              // the run's output folder; the checkpoint is out_dir/checkpoint
  double interval_s = 300;          // wall time between checkpoints; 0: no checkpoints, no handlers
  std::int64_t stop_at_step = -1;   // >= 0: write a checkpoint at this step and stop
  std::vector<std::string> command; // the words after `pumpsim` that started the run
  bool resume = false;              // continue from out_dir/checkpoint
  bool replace = false;             // a fresh run may delete a checkpoint found in out_dir
  bool lock_folder = false;         // hold out_dir's lock (".NAME.lock" beside it) while the control lives
};

// What a checkpoint belongs to: the case (pump, slump), the mix, the particle count and a key of the
// case's spec (a hash of the command's words without the run-control flags --out, --resume,
// --replace, --stop-at-step, --checkpoint-minutes, --quiet). A checkpoint whose identity differs
// from its folder's run (OUT/run.json) or from the command resuming it is refused.
struct CheckpointIdentity {
  std::string case_name, mix;
  std::uint64_t particles = 0;
  std::string case_key;
};
std::string case_key(const std::vector<std::string>& command);

// A 64-bit checksum (FNV-1a) of bytes, as 16 hex digits: each file of a checkpoint carries one in
// checkpoint.json, and checkpoint.json one of itself.
std::string checksum_hex(std::string_view bytes);

// The checkpoint folder of an output folder: join_path(out_dir, "checkpoint").
std::string checkpoint_folder(const std::string& out_dir);

// What checkpoint.json says (read by `pumpsim dem resume`).
struct CheckpointManifest {
  std::vector<std::string> command;
  std::string working_directory;
  std::int64_t step = 0;
  double time_s = 0;
  double wall_seconds = 0;  // wall time of the sessions up to this checkpoint
  std::string reason;       // "interval", "SIGINT", "SIGTERM", "stop-at-step"
  std::string label;        // the case being run (a batch: which mix), set_label()
  std::string simulation_file, case_file;  // names inside the checkpoint folder
  std::string simulation_checksum, case_checksum;
  CheckpointIdentity identity;
};
// Reads folder/checkpoint.json and checks its own checksum. Throws InputError (file, what is wrong)
// when it is missing, damaged or of another format.
CheckpointManifest read_checkpoint_manifest(const std::string& folder);

class RunControl {
 public:
  RunControl() = default;  // no checkpoints, no signal handling (library use, tests)
  // Installs the SIGINT/SIGTERM handlers when checkpoints are on (restored by the destructor); until
  // the first between_steps() (the set-up) a signal ends the program at once, there being nothing to
  // save. With options.resume, reads and verifies the checkpoint: InputError when there is none,
  // when a file's checksum differs or its identity is not this folder's run. A fresh run into a
  // folder holding a checkpoint is refused (InfeasibleError) unless options.replace.
  explicit RunControl(CheckpointOptions options);
  ~RunControl();
  RunControl(const RunControl&) = delete;
  RunControl& operator=(const RunControl&) = delete;

  bool enabled() const { return options_.interval_s > 0 || options_.stop_at_step >= 0; }
  const CheckpointOptions& options() const { return options_; }

  // Call before each sim.step(), when everything of the previous step is done (observers,
  // samples): writes a checkpoint when one is due (save_case appends the case's state), and
  // after a signal or at the stop step throws InterruptedError saying how to resume.
  void between_steps(const Simulation& sim, const std::function<void(StateWriter&)>& save_case);
  // Whether between_steps may write a checkpoint (or stop) once the step count is `step`: a
  // signal has come, `step` is the stop step, or the interval has passed. The step before it then
  // leaves the particles at the full step (Simulation::step(next_unread)); when a checkpoint falls
  // due during a step that left them half a step on, between_steps waits one step for it.
  bool checkpoint_may_follow(std::int64_t step) const;

  // Resuming: true when constructed with options.resume. The case builds its set-up as for a
  // fresh run (same spec, same seed), then replaces the simulation by load_simulation(), sets the
  // walls' motion callbacks again and reads its own state from case_state().
  bool resuming() const { return options_.resume; }
  Simulation load_simulation() const;
  StateReader case_state() const;
  // Wall time of the sessions before this one (0 for a fresh run).
  double wall_seconds_before() const { return manifest_.wall_seconds; }
  std::int64_t resumed_at_step() const { return manifest_.step; }

  // A command running several cases (a batch of mixes) names the one under way: the label goes
  // into the checkpoint, and resumed_label() tells a resumed batch where to start again.
  void set_label(const std::string& label) { label_ = label; }
  const std::string& resumed_label() const { return manifest_.label; }
  // The resumed case has finished: the cases after it in a batch start fresh.
  void resumed_case_done() { options_.resume = false; }

  // The run completed: removes the checkpoint folder (a stale checkpoint would let `dem resume`
  // redo the end of a finished run).
  void finished();

  // The checkpoint is written now (for tests; between_steps decides when).
  void write_checkpoint(const Simulation& sim, const std::function<void(StateWriter&)>& save_case,
                        const std::string& reason);

 private:
  CheckpointOptions options_;
  CheckpointManifest manifest_;  // of the checkpoint resumed from
  std::unique_ptr<FolderLock> lock_;
  std::string label_;
  double start_clock_s_ = 0;     // steady clock at construction
  double last_checkpoint_s_ = 0;
  bool handlers_installed_ = false;
  struct sigaction old_int_ {}, old_term_ {};
};

// Steps until sim.step_count() reaches total_steps, with control.between_steps() before each step
// and every observer's on_step() after it (as Simulation::run, and as it giving a step's second
// half-kick and the next one's first in one pass where nothing reads the particles between them:
// no observer, no checkpoint), then on_finish(). Returns the wall time of the stepping, including
// the sessions before a resume.
double run_steps(Simulation& sim, std::int64_t total_steps, const std::vector<Observer*>& observers,
                 RunControl& control, const std::function<void(StateWriter&)>& save_case);

// The set-up of a case is long (packing a plug of 1 mm particles takes minutes): a line on stderr
// says what it does, and a signal then stops the program at once.
void announce_setup(const std::string& what);

// The signal that arrived since the handlers were installed (0 if none). For tests: raise(SIGINT)
// then between_steps() writes the checkpoint and throws.
int pending_stop_signal();

}  // namespace pumpsim::dem
