// A progress line for long runs, on stderr, at most once a second:
//   dem: 42% t=0.0840 s  3.1e+06 particle-steps/s  12 s left
// Printed only when the run has lasted more than `quiet_seconds` (the first line then, the next ones
// at the intervals below). On a terminal with one run going, the line is rewritten in place (\r)
// once a second; when stderr is not a terminal or several runs go at once (rows of
// `pumpsim validate --models dem` in parallel), each update is a line of its own, every 10 s,
// prefixed with the label, so that concurrent runs stay readable.
// A resumed run (`pumpsim dem resume`) calls count_from(): its percentage and time left are of the
// whole run, its rate is measured on this session's steps only.
// A run that ends by a stop rule, not a step count (the slump: until the flow stops), passes
// total_steps 0: its line says the time elapsed instead of a percentage and the time left. A case
// adds what only it knows (the slump's stage, cone lift, height and spread) with set_detail().
#pragma once
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <utility>

#include "models/dem/engine/simulation.hpp"

namespace pumpsim::dem {

class ProgressObserver : public Observer {
 public:
  // `sink` is where the lines go (stderr; a temporary file in tests).
  ProgressObserver(std::string label, std::int64_t total_steps, double quiet_seconds = 2.0,
                   std::FILE* sink = stderr);
  ~ProgressObserver() override;
  ProgressObserver(const ProgressObserver&) = delete;
  ProgressObserver& operator=(const ProgressObserver&) = delete;
  // A resumed run: `steps_done_before` of the total steps were done by the sessions before this one.
  void count_from(std::int64_t steps_done_before) { before_ = steps_done_before; }
  // Text put after the figures on each line (called only when a line is printed).
  void set_detail(std::function<std::string()> detail) { detail_ = std::move(detail); }
  void on_step(const Simulation& sim) override;
  void on_finish(const Simulation& sim) override;
  // Its lines read the time and the particle count only (a detail may read more).
  bool reads_particles_after(std::int64_t) const override { return static_cast<bool>(detail_); }

 private:
  std::string label_;
  std::int64_t total_, before_ = 0, done_ = 0;
  bool open_ended_;
  std::function<std::string()> detail_;
  double quiet_;
  std::FILE* sink_;
  bool printed_ = false, printed_once_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// What a progress line says. The fraction is of the whole run (the steps of earlier sessions
// count as done); the rate and the time left come from this session's steps and wall time only
// (the earlier sessions may have run on another machine or thread count).
struct ProgressFigures {
  double fraction = 0;              // (steps_before + steps_this_session) / total_steps, at most 1
  double particle_steps_per_s = 0;  // steps_this_session * particles / session_seconds
  double seconds_left = 0;          // (total_steps - steps done) at this session's step rate
};
ProgressFigures progress_figures(std::int64_t steps_before, std::int64_t steps_this_session,
                                 std::int64_t total_steps, std::size_t particles, double session_seconds);

// "42% t=0.0840 s  3.1e+06 particle-steps/s  12 s left" (pure, for tests).
std::string progress_text(double fraction, double sim_time_s, double particle_steps_per_s,
                          double seconds_left);
// A run without a step count: "t=0.0840 s  3.1e+06 particle-steps/s  12 s elapsed" (pure).
std::string open_progress_text(double sim_time_s, double particle_steps_per_s, double seconds_elapsed);

}  // namespace pumpsim::dem
