#include "models/dem/cache/result_cache.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "src/core/errors.hpp"
#include "src/core/units.hpp"
#include "src/io/csv.hpp"
#include "src/io/output.hpp"
#include "src/io/tables.hpp"

namespace pumpsim::dem {

namespace fs = std::filesystem;
using nlohmann::json;

std::string fnv1a64_hex(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;  // FNV offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;  // FNV prime
  }
  return fmt::format("{:016x}", h);
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, "cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The rows of a table whose mix_id is `mix_id`, each as {column: cell text}.
std::vector<json> rows_of_mix(const DataTable& table, const std::string& mix_id) {
  const std::string& path = table.file;
  const CsvTable t = parse_csv(table.text, table.file);
  const int id = t.index("mix_id");
  if (id < 0) throw InputError(path, t.header_line, 0, "expected a column 'mix_id'");
  std::vector<json> out;
  for (const auto& row : t.rows) {
    if (static_cast<int>(row.fields.size()) <= id || row.fields[id].text != mix_id) continue;
    json cells = json::object();
    for (std::size_t c = 0; c < t.header.size() && c < row.fields.size(); ++c)
      cells[t.header[c].text] = row.fields[c].text;
    out.push_back(std::move(cells));
  }
  return out;
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// Checks a parsed file against the key; returns the problem, empty when it is trusted.
std::string check_entry(const json& j, const DemCacheKey* key, const std::string& file_hash) {
  if (!j.is_object()) return "not a JSON object";
  if (!j.contains("cache") || !j["cache"].is_object()) return "no \"cache\" member (not a cache file)";
  const json& c = j["cache"];
  if (!c.contains("schema") || !c["schema"].is_number_integer()) return "no cache schema";
  if (c["schema"].get<int>() != kDemCacheSchemaVersion)
    return fmt::format("stale: cache schema {} (this pumpsim writes {})", c["schema"].dump(), kDemCacheSchemaVersion);
  if (!c.contains("key") || !c.contains("key_hash") || !c["key_hash"].is_string()) return "no stored key";
  if (c["key_hash"].get<std::string>() != file_hash) return "the stored key hash does not match the file name";
  if (fnv1a64_hex(c["key"].dump()) != file_hash) return "the stored key does not hash to the file name";
  if (key && c["key"] != key->fields) return "the stored key differs from the one asked for (hash collision?)";
  const auto loss = j.find("horizontal_loss_MPa_per_m");
  if (loss == j.end() || !loss->is_number() || !std::isfinite(loss->get<double>()))
    return "no finite horizontal_loss_MPa_per_m";
  const auto samples = j.find("stage_samples");
  if (samples == j.end() || !samples->is_object() || !(*samples)["horizontal"].is_number() ||
      !((*samples)["horizontal"].get<double>() > 0))
    return "no horizontal-stage sample";
  return "";
}

CachedDemResult to_result(std::string path, json j) {
  CachedDemResult r;
  r.path = std::move(path);
  r.horizontal_loss_Pa_per_m = units::mpa_to_pa(j["horizontal_loss_MPa_per_m"].get<double>());
  r.summary = std::move(j);
  return r;
}

// One computation per cache file at a time in this process, and the failures met so far.
struct InFlight {
  std::mutex mutex;
  std::map<std::string, std::shared_future<DemResultCache::Outcome>> running;
  std::map<std::string, std::exception_ptr> failures;
};
InFlight& in_flight() {
  static InFlight state;
  return state;
}

bool is_cache_file_name(const std::string& name) {
  if (name.size() != 21 || name.substr(16) != ".json") return false;
  return std::all_of(name.begin(), name.begin() + 16, [](char ch) {
    return (ch >= '0' && ch <= '9') || (ch >= 'a' && ch <= 'f');
  });
}

}  // namespace

DemCacheKey dem_cache_key(const PumpCaseSpec& spec) {
  const PumpSetupSpec& s = spec.setup;
  if (!s.tables) throw std::invalid_argument("dem_cache_key: the spec carries no data tables");
  const DemTables& tables = *s.tables;
  const auto mix_rows = rows_of_mix(tables.mixes_table, s.mix_id);
  if (mix_rows.empty())
    throw UsageError(fmt::format("unknown mix '{}' (not in {})", s.mix_id, tables.mixes_table.file));
  json contact_rows = json::array();
  for (auto& row : rows_of_mix(tables.contacts_table, s.mix_id)) contact_rows.push_back(row);
  // The other tables by their names in data/ (the key's names whichever file the user gave).
  json digests = json::object();
  for (const auto& [name, table] : {std::pair<const char*, const DataTable*>{kMaterialsTable, &tables.materials_table},
                                    {kCoarseGradingTable, &tables.grading_table},
                                    {kDemPipeTable, &tables.pipe_table}})
    digests[name] = fnv1a64_hex(table->text);
  DemCacheKey key;
  key.fields = {
      {"cache_schema", kDemCacheSchemaVersion},
      {"mix_id", s.mix_id},
      {"mix_row", mix_rows.front()},
      {"contact_parameter_rows", contact_rows},
      {"data_file_digests", digests},
      {"piston_speed_m_s", s.piston_speed_m_s},
      {"reduction",
       {{"mp_diameter_m", s.reduction.mp_diameter_m},
        {"shear_modulus_scale", s.reduction.shear_modulus_scale},
        {"seed", s.reduction.seed},
        {"threads", s.reduction.threads},
        {"described", s.reduction.describe()}}},  // carries any field a later reduction adds
      {"plug_length_m", s.plug_length_m},
      {"piston_start_m", s.piston_start_m},
      {"solid_fraction", s.solid_fraction},
      {"wall_surface_energy_scale", s.wall_surface_energy_scale},
      {"zeta", s.zeta ? json(*s.zeta) : json(nullptr)},
      {"startup_s", spec.startup_s},
      {"end_time_s", spec.end_time_s ? json(*spec.end_time_s) : json(nullptr)},
      {"vertical_run_m", spec.vertical_run_m},
      {"sample_interval_s", spec.sample_interval_s},
      {"piston_ramp_s", spec.piston_ramp_s},
      {"rayleigh_safety", spec.rayleigh_safety},
      {"max_overlap_fraction", spec.max_overlap_fraction},
      {"wall_law",
       s.layer.enabled ? json{{"law", "lubricating layer"},
                              {"thickness_m", s.layer.thickness_m},
                              {"patch_m", s.layer.patch_m},
                              {"regularisation_speed_m_s", s.layer.regularisation_speed_m_s},
                              {"cap_reach_through", s.layer.cap_reach_through},
                              {"reach_through_gap_fraction", s.layer.reach_through_gap_fraction},
                              {"bulk_yield_factor", s.layer.bulk_yield_factor}}
                       : json{{"law", "Coulomb friction"}}},
  };
  key.hash = fnv1a64_hex(key.fields.dump());
  return key;
}

std::string default_dem_cache_dir() {
  if (const char* env = std::getenv("PUMPSIM_CACHE_DIR"); env && *env) return env;
  return "out/cache/dem";
}

std::string default_bundled_dem_dir() { return data_path("dem/pump_results"); }

DemResultCache::DemResultCache(std::string dir, std::string bundled_dir)
    : dir_(std::move(dir)), bundled_dir_(std::move(bundled_dir)) {}

std::string DemResultCache::path_of(const DemCacheKey& key) const { return join_path(dir_, key.hash + ".json"); }

namespace {
CacheLookup find_in(const std::string& path, const DemCacheKey& key, const char* what) {
  CacheLookup out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  json j;
  try {
    j = json::parse(read_text(path));
  } catch (const std::exception& e) {
    out.problem = fmt::format("{} {} is not valid JSON ({})", what, path, e.what());
    return out;
  }
  if (const std::string problem = check_entry(j, &key, key.hash); !problem.empty()) {
    out.problem = fmt::format("{} {} is not trusted: {}", what, path, problem);
    return out;
  }
  out.hit = to_result(path, std::move(j));
  return out;
}
}  // namespace

CacheLookup DemResultCache::find(const DemCacheKey& key) const {
  CacheLookup out = find_in(path_of(key), key, "cache file");
  if (out.hit || bundled_dir_.empty()) {
    if (!out.problem.empty()) out.problem += "; recomputing";
    return out;
  }
  CacheLookup bundled = find_in(join_path(bundled_dir_, key.hash + ".json"), key, "bundled result");
  if (!out.problem.empty()) bundled.problem = out.problem + (bundled.problem.empty() ? "" : "; " + bundled.problem);
  if (!bundled.hit && !bundled.problem.empty()) bundled.problem += "; recomputing";
  return bundled;
}

CachedDemResult DemResultCache::store(const DemCacheKey& key, const std::string& summary_json) const {
  json j = json::parse(summary_json);
  j["cache"] = {{"schema", kDemCacheSchemaVersion},
                {"key_hash", key.hash},
                {"created_utc", utc_now()},
                {"key", key.fields}};
  const std::string path = path_of(key);
  if (const std::string problem = check_entry(j, &key, key.hash); !problem.empty())
    throw std::runtime_error(fmt::format("the DEM result for {} cannot be cached: {}", path, problem));
  ensure_directory(dir_);
  write_file_atomic(path, j.dump(2) + "\n");
  return to_result(path, std::move(j));
}

DemResultCache::Outcome DemResultCache::get_or_compute(const DemCacheKey& key,
                                                       const std::function<std::string()>& compute) const {
  const std::string path = path_of(key);
  InFlight& state = in_flight();
  std::promise<Outcome> promise;
  std::shared_future<Outcome> future;
  bool owner = false;
  {
    std::lock_guard<std::mutex> lock(state.mutex);
    if (const auto failed = state.failures.find(path); failed != state.failures.end())
      std::rethrow_exception(failed->second);
    if (const auto running = state.running.find(path); running != state.running.end()) {
      future = running->second;
    } else {
      future = promise.get_future().share();
      state.running.emplace(path, future);
      owner = true;
    }
  }
  if (!owner) return future.get();  // another caller computes this key: its outcome (or exception)

  try {
    Outcome o;
    CacheLookup found = find(key);
    o.problem = found.problem;
    if (found.hit) {
      o.result = std::move(*found.hit);
      o.hit = true;
    } else {
      o.result = store(key, compute());
    }
    promise.set_value(o);
  } catch (...) {
    std::lock_guard<std::mutex> lock(state.mutex);
    state.failures.emplace(path, std::current_exception());
    promise.set_exception(std::current_exception());
  }
  {
    std::lock_guard<std::mutex> lock(state.mutex);
    state.running.erase(path);
  }
  return future.get();
}

namespace {
std::vector<CacheEntry> list_folder(const std::string& dir) {
  std::vector<CacheEntry> out;
  std::error_code ec;
  if (dir.empty() || !fs::is_directory(dir, ec)) return out;
  for (const auto& f : fs::directory_iterator(dir, ec)) {
    const std::string name = f.path().filename().string();
    if (!f.is_regular_file() || f.path().extension() != ".json") continue;
    CacheEntry e;
    e.path = f.path().string();
    try {
      e.summary = json::parse(read_text(e.path));
      e.problem = is_cache_file_name(name) ? check_entry(e.summary, nullptr, name.substr(0, 16))
                                            : "not a cache file name (16 hex digits .json)";
    } catch (const std::exception& ex) {
      e.problem = fmt::format("not valid JSON ({})", ex.what());
    }
    const json& j = e.summary;
    if (j.is_object()) {  // what it says it holds, also for a file that is not used
      const auto number = [&](const json& o, const char* k) {
        return o.is_object() && o.contains(k) && o[k].is_number() ? o[k].get<double>() : 0.0;
      };
      const auto text = [&](const json& o, const char* k) {
        return o.is_object() && o.contains(k) && o[k].is_string() ? o[k].get<std::string>() : std::string();
      };
      e.mix_id = text(j, "mix");
      e.reduction = text(j, "reduction");
      e.piston_speed_m_s = number(j, "piston_speed_m_s");
      e.plug_length_m = number(j, "plug_length_m");
      e.horizontal_loss_MPa_per_m = number(j, "horizontal_loss_MPa_per_m");
      e.particles = static_cast<std::int64_t>(number(j, "particles"));
      if (j.contains("cache") && j["cache"].is_object()) {
        e.created_utc = text(j["cache"], "created_utc");
        if (j["cache"].contains("key")) e.end_time_s = number(j["cache"]["key"], "end_time_s");
      }
    }
    out.push_back(std::move(e));
  }
  std::sort(out.begin(), out.end(), [](const CacheEntry& a, const CacheEntry& b) { return a.path < b.path; });
  return out;
}
}  // namespace

std::vector<CacheEntry> DemResultCache::list() const { return list_folder(dir_); }
std::vector<CacheEntry> DemResultCache::list_bundled() const { return list_folder(bundled_dir_); }

std::size_t DemResultCache::clear() const {
  std::size_t removed = 0;
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) return 0;
  std::vector<fs::path> doomed;
  for (const auto& f : fs::directory_iterator(dir_, ec)) {
    const std::string name = f.path().filename().string();
    const bool temporary = name.size() > 21 && is_cache_file_name(name.substr(0, 21)) &&
                           name.compare(21, 5, ".tmp-") == 0;
    if (f.is_regular_file() && (is_cache_file_name(name) || temporary)) doomed.push_back(f.path());
  }
  for (const auto& p : doomed)
    if (fs::remove(p, ec)) ++removed;
  return removed;
}

std::optional<CacheEntry> newest_cached(const DemResultCache& cache, const std::string& mix_id, double speed_m_s) {
  const auto newest_in = [&](std::vector<CacheEntry> entries) {
    std::optional<CacheEntry> best;
    for (auto& e : entries) {
      if (!e.problem.empty() || e.mix_id != mix_id) continue;
      if (std::fabs(e.piston_speed_m_s - speed_m_s) > 0.01 * speed_m_s) continue;
      if (!best || e.created_utc > best->created_utc) best = std::move(e);
    }
    return best;
  };
  if (auto own = newest_in(cache.list())) return own;
  return newest_in(cache.list_bundled());  // read only when the cache folder has none
}

}  // namespace pumpsim::dem
