#include "models/dem/engine/limits.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"

namespace pumpsim::dem {

void check_time_step(const Simulation& sim) {
  const double dt = sim.time_step_s(), rayleigh = sim.rayleigh_time_step_s();
  if (!(dt > 0) || !(rayleigh > 0)) return;
  const double limit = kMaxTimeStepRayleighFraction * rayleigh;
  if (dt <= limit) return;
  const bool fixed = sim.config().time_step_s > 0;
  const std::string which = fixed ? param("time_step_s")
                                  : fmt::format("the automatic step, safety factor {:g}", sim.config().rayleigh_safety);
  throw InfeasibleError(fmt::format(
      "the time step {:.4g} s ({}) is above the stability limit {:.4g} s = {:g} x the Rayleigh time step {:.4g} s "
      "of the smallest particle ({:.0f} % of it; EDEM's range is 10-40 %); {}",
      dt, which, limit, kMaxTimeStepRayleighFraction, rayleigh, 100 * dt / rayleigh,
      fixed ? fmt::format("give a step of at most {:.4g} s, or leave {} out for the automatic one", limit,
                        param("time_step_s"))
            : fmt::format("use a safety factor of at most {:g}", kMaxTimeStepRayleighFraction)));
}

MemoryEstimate estimate_memory(std::size_t particles, std::size_t walls, int threads) {
  MemoryEstimate m;
  const double extra_threads = threads > 1 ? threads : 0;  // per-thread arrays exist only with 2+
  m.per_particle_bytes = 161 + 24 + 4 + 48.0 * static_cast<double>(walls) + 52 * extra_threads + 24;
  m.per_neighbour_bytes = 2 * 52;
  m.total_bytes = static_cast<double>(particles) *
                  (m.per_particle_bytes + kNeighboursPerParticle * m.per_neighbour_bytes);
  return m;
}

namespace {
std::uint64_t cgroup_limit_bytes() {
  for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(path);
    std::string text;
    if (!(in >> text) || text == "max") continue;
    try {
      return std::stoull(text);
    } catch (const std::exception&) {
      continue;
    }
  }
  return 0;
}
}  // namespace

std::uint64_t machine_memory_bytes() {
  std::uint64_t total = 0;
  std::ifstream meminfo("/proc/meminfo");
  std::string line;
  while (std::getline(meminfo, line)) {
    std::istringstream words(line);
    std::string key;
    std::uint64_t kib = 0;
    if (words >> key >> kib && key == "MemTotal:") {
      total = kib * 1024;
      break;
    }
  }
  if (total == 0) {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    if (pages > 0 && page > 0) total = static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
  }
  const std::uint64_t cgroup = cgroup_limit_bytes();
  if (cgroup > 0 && (total == 0 || cgroup < total)) total = cgroup;
  return total;
}

void check_memory(std::size_t particles, std::size_t walls, int threads, const std::string& what,
                  const std::string& hint, std::uint64_t available_bytes) {
  if (available_bytes == 0) return;  // unknown: nothing to compare with
  const MemoryEstimate m = estimate_memory(particles, walls, threads);
  if (m.total_bytes <= static_cast<double>(available_bytes)) return;
  throw InfeasibleError(fmt::format(
      "{} needs {} particles, about {:.1f} GB for the DEM engine ({:.0f} B a particle + {:g} neighbour-list entries "
      "of {:.0f} B; models/dem/engine/limits.hpp), more than this machine's memory of {:.1f} GB; {}",
      what, particles, m.total_bytes / 1e9, m.per_particle_bytes, kNeighboursPerParticle, m.per_neighbour_bytes,
      static_cast<double>(available_bytes) / 1e9, hint));
}

void check_memory(std::size_t particles, std::size_t walls, int threads, const std::string& what,
                  const std::string& hint) {
  check_memory(particles, walls, threads, what, hint, machine_memory_bytes());
}

void check_fits_opening(double particle_m, const std::string& particle, double opening_m, const std::string& opening) {
  if (particle_m < opening_m) return;
  throw InfeasibleError(fmt::format("{} of {:.1f} mm does not pass {} of {:.1f} mm: the particle must be narrower "
                                    "than the opening",
                                    particle, units::m_to_mm(particle_m), opening, units::m_to_mm(opening_m)));
}

}  // namespace pumpsim::dem
