// The cache of DEM results (docs/dem-model.md). A result is stored under a hash of
// everything that determines it, one JSON file per result in a folder (default
// $PUMPSIM_CACHE_DIR, else out/cache/dem/ under the working directory):
//
//   <dir>/<16 hex digits>.json  = the pump summary JSON (pump_summary_json) plus a member
//                                 "cache": {"schema", "key_hash", "created_utc", "key": {...}}
//
// The key holds, in clear: the cache schema, the mix id, the mix's row of data/mixes.csv and its
// rows of data/contact_parameters.csv (every cell), digests of the other data files the case reads
// (materials.csv, grading_coarse.csv, circuits/dem_pipe.csv), the piston speed, the reduction (MP
// diameter, modulus scale, seed, threads), the plug and span settings (plug length, piston start,
// solid fraction, zeta, start-up, end time, sample interval, piston ramp, time-step safety, overlap
// guard). A file is trusted only if it parses,
// has this schema, its stored key equals the key asked for, and it holds a finite horizontal loss;
// otherwise the lookup says why and the result is recomputed and rewritten.
//
// Files are written atomically (write_file_atomic: temporary file + rename), so two processes
// computing the same key leave one whole file. Within a process, get_or_compute runs one
// computation per file at a time: a second caller of the same key waits for the first and takes
// its result (OpenMP rows of `pumpsim validate` call it in parallel).
#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "models/dem/pump/pump_case.hpp"

namespace pumpsim::dem {

// Raise when the pump case's physics or the file layout change in a way the key's fields do not
// capture: every older file then misses (and `pumpsim dem cache --list` shows it as stale).
// 2: the pipe wall's law (Coulomb or the layer) in the key; 3: the plug's spheres numbered along
// the pipe (the same physics, other round-off: a result moves within the case's chaos).
inline constexpr int kDemCacheSchemaVersion = 3;

// FNV-1a, 64 bit (Fowler, Noll, Vo), as 16 lower-case hex digits: the key's file name.
std::string fnv1a64_hex(const std::string& text);

// clang-tidy 14's bugprone-exception-escape flags the implicit noexcept special members of structs
// holding an nlohmann::json (it follows the library's assertion code); they cannot throw.
struct DemCacheKey {  // NOLINT(bugprone-exception-escape): json member, note above
  nlohmann::json fields;  // everything that determines the result, in clear
  std::string hash;       // fnv1a64_hex(fields.dump())
};

// The key of a pump case: the mix's rows of the spec's mix and contact tables, the digests of its
// other tables (spec.setup.tables), the reduction and the run's settings. Throws UsageError for an
// unknown mix, InputError for a bad table.
DemCacheKey dem_cache_key(const PumpCaseSpec& spec);

// $PUMPSIM_CACHE_DIR when set and not empty, else "out/cache/dem".
std::string default_dem_cache_dir();
// The results that come with pumpsim (read-only, consulted after the cache folder):
// data/dem/pump_results/, written by `scripts/dem_pump_batch.sh --bundle`.
std::string default_bundled_dem_dir();

// One cached result as read back.
struct CachedDemResult {  // NOLINT(bugprone-exception-escape): json member, note above
  std::string path;
  nlohmann::json summary;  // the whole file (summary fields and "cache")
  double horizontal_loss_Pa_per_m = 0;
};

// What a lookup found: a trusted result, nothing, or a file that is not trusted (problem says why).
struct CacheLookup {
  std::optional<CachedDemResult> hit;
  std::string problem;
};

// A listing row: what a file holds, or why it is not usable.
struct CacheEntry {  // NOLINT(bugprone-exception-escape): json member, note above
  std::string path;
  std::string problem;  // empty for a readable entry of the current schema
  std::string mix_id, reduction, created_utc;
  double piston_speed_m_s = 0, plug_length_m = 0, end_time_s = 0, horizontal_loss_MPa_per_m = 0;
  std::int64_t particles = 0;
  nlohmann::json summary;
};

class DemResultCache {
 public:
  // `bundled_dir` ("" for none) is read when `dir` has no trusted file for a key; never written.
  explicit DemResultCache(std::string dir = default_dem_cache_dir(),
                          std::string bundled_dir = default_bundled_dem_dir());
  const std::string& dir() const { return dir_; }
  const std::string& bundled_dir() const { return bundled_dir_; }
  std::string path_of(const DemCacheKey& key) const;  // <dir>/<hash>.json

  CacheLookup find(const DemCacheKey& key) const;
  // Adds "cache" to the summary JSON text and writes it atomically; returns it as read back.
  CachedDemResult store(const DemCacheKey& key, const std::string& summary_json) const;

  struct Outcome {  // NOLINT(bugprone-exception-escape): json member, note above
    CachedDemResult result;
    bool hit = false;     // read from the folder, not computed by this call
    std::string problem;  // a file that was there but not trusted (then recomputed)
  };
  // The cached result, or compute() (which returns pump_summary_json text) stored. Thread-safe;
  // one computation per key at a time in this process; a failure is remembered for the process
  // (the same key fails again at once, without rerunning).
  Outcome get_or_compute(const DemCacheKey& key, const std::function<std::string()>& compute) const;

  // Every *.json in the folder (sorted by name); none when the folder does not exist.
  std::vector<CacheEntry> list() const;
  std::vector<CacheEntry> list_bundled() const;  // the same for the bundled folder
  // Removes the folder's cache files (*.json and left-over temporaries); returns how many.
  std::size_t clear() const;

 private:
  std::string dir_, bundled_dir_;
};

// The newest readable entry of `mix_id` at a piston speed within 1 % of `speed_m_s`, if any (the
// cache folder's first, then the bundled results).
std::optional<CacheEntry> newest_cached(const DemResultCache& cache, const std::string& mix_id, double speed_m_s);

}  // namespace pumpsim::dem
