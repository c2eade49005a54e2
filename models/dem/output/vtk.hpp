// Particle snapshots as legacy VTK polydata (ParaView opens them): position, velocity, radius,
// phase, contact count. Written atomically (src/io/output.hpp).
#pragma once
#include <string>

#include "models/dem/engine/simulation.hpp"

namespace pumpsim::dem {

// The text of one snapshot.
std::string vtk_snapshot(const Particles& particles, double time_s);
void write_vtk_snapshot(const std::string& path, const Particles& particles, double time_s);

// An observer writing folder/prefix_000123.vtk every `interval_steps` steps.
class VtkSnapshotObserver : public Observer {
 public:
  VtkSnapshotObserver(std::string folder, std::string prefix, std::int64_t interval_steps);
  void on_step(const Simulation& sim) override;
  bool reads_particles_after(std::int64_t step) const override { return step % interval_ == 0; }
  int snapshots_written() const { return written_; }
  // Resuming a run (models/dem/output/checkpoint.hpp): the snapshots an observer attached from step 0
  // has written by the simulation's step count, so that the next file gets the next number.
  void continue_from(const Simulation& sim) { written_ = static_cast<int>(sim.step_count() / interval_); }

 private:
  std::string folder_, prefix_;
  std::int64_t interval_;
  int written_ = 0;
};

}  // namespace pumpsim::dem
