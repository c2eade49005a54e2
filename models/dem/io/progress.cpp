#include "models/dem/io/progress.hpp"

#include <cstdio>
#include <fmt/format.h>

namespace pumpsim::dem {

std::string progress_text(double fraction, double sim_time_s, double rate, double seconds_left) {
  return fmt::format("{:.0f}% t={:.4f} s  {:.2e} particle-steps/s  {:.0f} s left", 100 * fraction, sim_time_s,
                     rate, seconds_left);
}

ProgressObserver::ProgressObserver(std::string label, std::int64_t total_steps, double quiet_seconds)
    : label_(std::move(label)), total_(total_steps > 0 ? total_steps : 1), quiet_(quiet_seconds),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void ProgressObserver::on_step(const Simulation& sim) {
  ++done_;
  if (done_ % 64 != 0) return;  // reading the clock is cheap, but not free
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < quiet_ || std::chrono::duration<double>(now - last_).count() < 1.0) return;
  last_ = now;
  const double fraction = static_cast<double>(done_) / static_cast<double>(total_);
  const double rate = static_cast<double>(done_) * static_cast<double>(sim.particles().size()) / elapsed;
  const double left = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
  std::fprintf(stderr, "\r%s: %s   ", label_.c_str(), progress_text(fraction, sim.time_s(), rate, left).c_str());
  std::fflush(stderr);
  printed_ = true;
}

void ProgressObserver::on_finish(const Simulation& sim) {
  (void)sim;
  if (printed_) std::fprintf(stderr, "\n");
}

}  // namespace pumpsim::dem
