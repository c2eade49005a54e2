#include "models/dem/output/progress.hpp"

#include <algorithm>
#include <atomic>
#include <fmt/format.h>
#include <unistd.h>

namespace pumpsim::dem {

namespace {
std::atomic<int> active_observers{0};  // progress observers alive in this process
}  // namespace

std::string progress_text(double fraction, double sim_time_s, double rate, double seconds_left) {
  return fmt::format("{:.0f}% t={:.4f} s  {:.2e} particle-steps/s  {:.0f} s left", 100 * fraction, sim_time_s,
                     rate, seconds_left);
}

std::string open_progress_text(double sim_time_s, double rate, double seconds_elapsed) {
  return fmt::format("t={:.4f} s  {:.2e} particle-steps/s  {:.0f} s elapsed", sim_time_s, rate, seconds_elapsed);
}

ProgressFigures progress_figures(std::int64_t steps_before, std::int64_t steps_this_session,
                                 std::int64_t total_steps, std::size_t particles, double session_seconds) {
  ProgressFigures f;
  const auto total = static_cast<double>(std::max<std::int64_t>(total_steps, 1));
  const auto session = static_cast<double>(std::max<std::int64_t>(steps_this_session, 0));
  const double done = std::min(total, static_cast<double>(std::max<std::int64_t>(steps_before, 0)) + session);
  f.fraction = done / total;
  if (session_seconds > 0 && session > 0) {
    const double steps_per_s = session / session_seconds;
    f.particle_steps_per_s = steps_per_s * static_cast<double>(particles);
    f.seconds_left = (total - done) / steps_per_s;
  }
  return f;
}

ProgressObserver::ProgressObserver(std::string label, std::int64_t total_steps, double quiet_seconds,
                                   std::FILE* sink)
    : label_(std::move(label)), total_(total_steps > 0 ? total_steps : 1), open_ended_(total_steps <= 0),
      quiet_(quiet_seconds), sink_(sink),
      start_(std::chrono::steady_clock::now()), last_(start_) {
  ++active_observers;
}

ProgressObserver::~ProgressObserver() { --active_observers; }

void ProgressObserver::on_step(const Simulation& sim) {
  ++done_;
  if (done_ % 64 != 0) return;  // reading the clock is cheap, but not free
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const bool own_lines = active_observers.load() > 1 || !isatty(fileno(sink_));
  if (elapsed < quiet_) return;
  if (printed_once_ && std::chrono::duration<double>(now - last_).count() < (own_lines ? 10.0 : 1.0)) return;
  last_ = now;
  printed_once_ = true;
  const ProgressFigures f = progress_figures(before_, done_, total_, sim.particles().size(), elapsed);
  std::string text = open_ended_ ? open_progress_text(sim.time_s(), f.particle_steps_per_s, elapsed)
                                 : progress_text(f.fraction, sim.time_s(), f.particle_steps_per_s, f.seconds_left);
  if (detail_) text += "  " + detail_();
  if (own_lines) {  // one whole line per call: lines of concurrent runs do not mix
    std::fprintf(sink_, "%s: %s\n", label_.c_str(), text.c_str());
  } else {
    std::fprintf(sink_, "\r%s: %s   ", label_.c_str(), text.c_str());
    printed_ = true;
  }
  std::fflush(sink_);
}

void ProgressObserver::on_finish(const Simulation& sim) {
  (void)sim;
  if (printed_) std::fprintf(sink_, "\n");
}

}  // namespace pumpsim::dem
