#include "models/dem/output/vtk.hpp"

#include <fmt/format.h>

#include "src/io/output.hpp"

namespace pumpsim::dem {

std::string vtk_snapshot(const Particles& p, double time_s) {
  const std::size_t n = p.size();
  std::string out;
  out.reserve(n * 160 + 512);
  out += "# vtk DataFile Version 3.0\n";
  out += fmt::format("pumpsim DEM particles, time_s = {:.9g}\nASCII\nDATASET POLYDATA\n", time_s);
  out += fmt::format("POINTS {} double\n", n);
  for (const auto& x : p.position) out += fmt::format("{:.9g} {:.9g} {:.9g}\n", x.x, x.y, x.z);
  out += fmt::format("VERTICES {} {}\n", n, 2 * n);
  for (std::size_t i = 0; i < n; ++i) out += fmt::format("1 {}\n", i);
  out += fmt::format("POINT_DATA {}\n", n);
  out += "VECTORS velocity_m_s double\n";
  for (const auto& v : p.velocity) out += fmt::format("{:.6g} {:.6g} {:.6g}\n", v.x, v.y, v.z);
  out += "SCALARS radius_m double 1\nLOOKUP_TABLE default\n";
  for (double r : p.radius) out += fmt::format("{:.9g}\n", r);
  out += "SCALARS phase int 1\nLOOKUP_TABLE default\n";
  for (auto ph : p.phase) out += fmt::format("{}\n", static_cast<int>(ph));
  out += "SCALARS contact_count int 1\nLOOKUP_TABLE default\n";
  for (auto c : p.contact_count) out += fmt::format("{}\n", c);
  out += "SCALARS id long 1\nLOOKUP_TABLE default\n";
  for (auto id : p.id) out += fmt::format("{}\n", id);
  return out;
}

void write_vtk_snapshot(const std::string& path, const Particles& particles, double time_s) {
  write_file_atomic(path, vtk_snapshot(particles, time_s));
}

VtkSnapshotObserver::VtkSnapshotObserver(std::string folder, std::string prefix, std::int64_t interval_steps)
    : folder_(std::move(folder)), prefix_(std::move(prefix)), interval_(interval_steps > 0 ? interval_steps : 1) {
  ensure_directory(folder_);
}

void VtkSnapshotObserver::on_step(const Simulation& sim) {
  if (sim.step_count() % interval_ != 0) return;
  write_vtk_snapshot(join_path(folder_, fmt::format("{}_{:06d}.vtk", prefix_, written_)), sim.particles(), sim.time_s());
  ++written_;
}

}  // namespace pumpsim::dem
