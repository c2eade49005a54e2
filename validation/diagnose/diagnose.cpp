#include "validation/diagnose/diagnose.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <numeric>
#include <random>
#include <map>
#include <set>

#include "src/core/errors.hpp"
#include "validation/effects/library.hpp"
#include "validation/evaluate.hpp"
#include "validation/stats.hpp"

namespace pumpsim {

namespace {

void say(const DiagnoseOptions& o, const std::string& line) {
  if (o.progress) o.progress(line);
}

std::vector<std::size_t> choose_sample(std::size_t n, std::size_t limit, std::uint64_t seed) {
  std::vector<std::size_t> all(n);
  std::iota(all.begin(), all.end(), 0);
  if (n <= limit) return all;
  std::mt19937_64 rng(seed);
  std::shuffle(all.begin(), all.end(), rng);
  all.resize(limit);
  std::sort(all.begin(), all.end());
  return all;
}

// The working cases, each copy stripped to the covariates a candidate reads: the effect models
// copy the Case on every prediction, and a Case without unneeded covariates copies much faster.
class CaseCache {
 public:
  explicit CaseCache(const std::vector<Case>& cases) : cases_(cases) {}
  void prepare(const Candidate& c) {
    const std::string k = key(c);
    if (stripped_.count(k)) return;
    std::vector<Case> v = cases_;
    for (auto& one : v) {
      std::map<std::string, double> kept;
      std::map<std::string, std::string> kept_labels;
      for (const auto& e : c.effects) {
        if (auto it = one.covariates.find(e->covariate()); it != one.covariates.end()) kept.insert(*it);
        if (auto it = one.labels.find(e->covariate()); it != one.labels.end()) kept_labels.insert(*it);
      }
      one.covariates = std::move(kept);
      one.labels = std::move(kept_labels);
    }
    stripped_.emplace(k, std::move(v));
  }
  // prepare(c) must have been called (before any parallel region).
  const std::vector<Case>& for_candidate(const Candidate& c) const { return stripped_.at(key(c)); }

 private:
  static std::string key(const Candidate& c) {
    std::set<std::string> names;
    for (const auto& e : c.effects)
      if (!e->covariate().empty()) names.insert(e->covariate());
    std::string k;
    for (const auto& n : names) k += n + "\n";
    return k;
  }
  const std::vector<Case>& cases_;
  std::map<std::string, std::vector<Case>> stripped_;
};

struct Folds {
  std::vector<int> of_position;  // fold of each sample position
  int count = 0;
  std::string description;
};

Folds make_folds(const std::vector<Case>& sample_cases, GroupBy by, int max_folds, std::uint64_t seed) {
  const Grouping g = group_rows(sample_cases, by);
  Folds f;
  const int groups = static_cast<int>(g.labels.size());
  if (groups >= 3) {
    std::vector<int> fold_of_group(groups);
    if (groups <= max_folds) {
      std::iota(fold_of_group.begin(), fold_of_group.end(), 0);
      f.count = groups;
      f.description = fmt::format("leave one {} out ({} folds)", g.name, groups);
    } else {
      std::vector<int> order(groups);
      std::iota(order.begin(), order.end(), 0);
      std::mt19937_64 rng(seed + 17);
      std::shuffle(order.begin(), order.end(), rng);
      for (int i = 0; i < groups; ++i) fold_of_group[order[i]] = i % max_folds;
      f.count = max_folds;
      f.description = fmt::format("leave whole {}es out ({} groups in {} folds)", g.name, groups, max_folds);
    }
    for (int idx : g.index) f.of_position.push_back(fold_of_group[idx]);
    return f;
  }
  // Too few groups to leave one out: random folds of rows, said plainly in the report.
  const int n = static_cast<int>(sample_cases.size());
  f.count = std::min(max_folds, n);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed + 29);
  std::shuffle(order.begin(), order.end(), rng);
  f.of_position.assign(n, 0);
  for (int i = 0; i < n; ++i) f.of_position[order[i]] = i % f.count;
  f.description = fmt::format("{} random folds of rows (only {} {} group(s): whole-group CV impossible)",
                              f.count, groups, g.name);
  return f;
}

}  // namespace

// The levels of a text column with at least kMinRowsPerLevel of the given rows, in order of first
// appearance; `dropped` gets the others with their row counts.
std::vector<std::string> fitted_levels(const std::vector<Case>& cases, const std::vector<std::size_t>& rows,
                                       const std::string& column,
                                       std::vector<std::pair<std::string, int>>* dropped) {
  std::vector<std::string> order;
  std::map<std::string, int> count;
  for (std::size_t row : rows) {
    const auto it = cases[row].labels.find(column);
    const std::string level = it == cases[row].labels.end() ? std::string() : it->second;
    if (count[level]++ == 0) order.push_back(level);
  }
  std::vector<std::string> out;
  for (const auto& level : order) {
    if (count[level] >= kMinRowsPerLevel) out.push_back(level);
    else if (dropped) dropped->push_back({level, count[level]});
  }
  return out;
}

// The candidate with each grouping effect reduced to the levels the given rows can fit
// (kMinRowsPerLevel rows each); the other levels get factor 1. `start` (if not empty) is mapped.
Candidate restrict_levels(const Candidate& cand, const std::vector<Case>& cases, const std::vector<std::size_t>& rows,
                          std::vector<double>* start) {
  Candidate out;
  std::vector<double> mapped;
  std::size_t offset = 0;
  for (const auto& e : cand.effects) {
    const std::vector<std::string> levels = e->levels();
    const std::size_t n = e->parameters().size();
    if (levels.empty()) {
      out.effects.push_back(e);
      if (start && !start->empty())
        mapped.insert(mapped.end(), start->begin() + static_cast<long>(offset),
                      start->begin() + static_cast<long>(offset + n));
    } else {
      const std::vector<std::string> present = fitted_levels(cases, rows, e->covariate(), nullptr);
      std::vector<std::string> kept;
      for (std::size_t j = 0; j < levels.size(); ++j)
        if (std::find(present.begin(), present.end(), levels[j]) != present.end()) {
          kept.push_back(levels[j]);
          if (start && !start->empty()) mapped.push_back((*start)[offset + j]);
        }
      if (kept.size() == levels.size()) out.effects.push_back(e);
      else if (!kept.empty()) out.effects.push_back(make_effect(e->kind(), e->covariate(), "", 0.0, 1.0, kept));
    }
    offset += n;
  }
  if (start) *start = std::move(mapped);
  return out;
}

namespace {

bool has_levels(const Candidate& c) {
  return std::any_of(c.effects.begin(), c.effects.end(), [](const auto& e) { return !e->levels().empty(); });
}

// Absolute relative errors of a candidate on one held-out fold, fitted on the other folds (every
// parameter refitted; a level's factor only from the training rows of that level).
std::vector<double> heldout_errors(const std::shared_ptr<const PressureModel>& base, const Candidate& full,
                                   const std::vector<Case>& cases, const std::vector<double>& measured,
                                   const std::vector<std::size_t>& sample, const Folds& folds, int fold,
                                   std::vector<double> start) {
  FitData train{&cases, &measured, {}}, test{&cases, &measured, {}};
  for (std::size_t i = 0; i < sample.size(); ++i)
    (folds.of_position[i] == fold ? test : train).rows.push_back(sample[i]);
  const Candidate cand = has_levels(full) ? restrict_levels(full, cases, train.rows, &start) : full;
  std::shared_ptr<const PressureModel> model = base;
  if (cand.parameter_count() > 0) {
    const FitResult fit = fit_candidate(base, cand, train, start.empty() ? std::vector<std::vector<double>>{}
                                                                       : std::vector<std::vector<double>>{start},
                                        start.empty());
    model = cand.build(base, fit.ok ? fit.values : start);
  }
  std::vector<double> r = relative_residuals(*model, test);
  for (double& v : r) v = std::fabs(v);
  return r;
}

struct CvSummary {
  double mape_percent = kNotComputed;
  std::vector<double> fold_errors_percent;
};

CvSummary summarise(const std::vector<std::vector<double>>& per_fold) {
  CvSummary s;
  double total = 0;
  std::size_t count = 0;
  for (const auto& fold : per_fold) {
    double sum = 0;
    for (double v : fold) sum += v;
    total += sum;
    count += fold.size();
    s.fold_errors_percent.push_back(fold.empty() ? 0.0 : 100.0 * sum / static_cast<double>(fold.size()));
  }
  s.mape_percent = count ? 100.0 * total / static_cast<double>(count) : kNotComputed;
  return s;
}

// Fits every candidate on the sample (multi-start), then on every CV fold (warm-started from the
// full fit), all in parallel.
void evaluate_candidates(std::vector<CandidateResult>& results, const std::shared_ptr<const PressureModel>& base,
                         CaseCache& cache, const std::vector<double>& measured,
                         const std::vector<std::size_t>& sample, const Folds& folds,
                         const DiagnoseOptions& options, const std::string& stage) {
  std::atomic<int> done{0};
  const int count = static_cast<int>(results.size());
  for (const auto& r : results) cache.prepare(r.candidate);
#pragma omp parallel for schedule(dynamic)
  for (int c = 0; c < count; ++c) {
    auto& r = results[c];
    const FitData all{&cache.for_candidate(r.candidate), &measured, sample};
    std::vector<std::vector<double>> starts = r.starts;
    if (starts.empty() && !r.fit.values.empty()) starts.push_back(r.fit.values);
    r.fit = fit_candidate(base, r.candidate, all, starts, true);
    const int k = ++done;
    if (k % 10 == 0 || k == count) {
#pragma omp critical
      say(options, fmt::format("  {}: fitted {}/{} on {} rows", stage, k, count, sample.size()));
    }
  }
  std::vector<std::vector<std::vector<double>>> per_fold(count);
  for (auto& p : per_fold) p.resize(folds.count);
  const int tasks = count * folds.count;
  done = 0;
#pragma omp parallel for schedule(dynamic)
  for (int t = 0; t < tasks; ++t) {
    const int c = t / folds.count, fold = t % folds.count;
    const auto& r = results[c];
    per_fold[c][fold] = heldout_errors(base, r.candidate, cache.for_candidate(r.candidate), measured, sample, folds, fold,
                                       r.fit.ok ? r.fit.values : std::vector<double>{});
    const int k = ++done;
    if (k % 50 == 0 || k == tasks) {
#pragma omp critical
      say(options, fmt::format("  {}: cross-validation {}/{} fold fits", stage, k, tasks));
    }
  }
  for (int c = 0; c < count; ++c) {
    auto& r = results[c];
    const CvSummary s = summarise(per_fold[c]);
    r.cv_mape_percent = s.mape_percent;
    r.fold_errors_percent = s.fold_errors_percent;
    if (r.fit.ok) {
      const FitData all{&cache.for_candidate(r.candidate), &measured, sample};
      const auto model = r.candidate.build(base, r.fit.values);
      const std::vector<double> res = relative_residuals(*model, all);
      double sum = 0;
      for (double v : res) sum += std::fabs(v);
      r.fit_mape_percent = 100.0 * sum / static_cast<double>(res.size());
      r.aicc = stats::aicc(r.fit.ssr, sample.size(), r.candidate.parameter_count());
    }
  }
}

// True when the candidate changes the model's predictions through every one of its parameters
// (otherwise the model does not read what the effect changes), with finite predictions.
bool applicable(const std::shared_ptr<const PressureModel>& base, const Candidate& cand,
                const std::vector<Case>& cases, const std::vector<double>& measured,
                const std::vector<std::size_t>& sample, std::string* why) {
  FitData probe{&cases, &measured, {}};
  // 64 rows spread over the sample; every row for a grouping effect (each level must be seen).
  const bool grouping = std::any_of(cand.effects.begin(), cand.effects.end(), [](const auto& e) { return !e->levels().empty(); });
  if (grouping) probe.rows = sample;
  else
    for (std::size_t i = 0; i < sample.size() && i < 64; ++i)
      probe.rows.push_back(sample[i * std::max<std::size_t>(1, sample.size() / 64) % sample.size()]);
  const auto specs = cand.parameters();
  std::vector<double> initial;
  for (const auto& s : specs) initial.push_back(s.initial);
  std::vector<double> r0;
  try {
    const auto model = cand.build(base, initial);
    for (std::size_t row : probe.rows) first_section_loss_Pa_per_m(*model, cases[row]);
    r0 = relative_residuals(*model, probe);
  } catch (const std::exception& e) {
    *why = e.what();
    return false;
  }
  for (std::size_t j = 0; j < specs.size(); ++j) {
    std::vector<double> v = initial;
    v[j] = from_fit_coordinate(specs[j], to_fit_coordinate(specs[j], v[j]) + 0.5);
    const std::vector<double> r1 = relative_residuals(*cand.build(base, v), probe);
    double change = 0;
    for (std::size_t i = 0; i < r0.size(); ++i) change = std::max(change, std::fabs(r1[i] - r0[i]));
    if (change < 1e-9) {
      *why = fmt::format("parameter {} does not change the model's predictions (the model does not "
                         "read what it acts on)", specs[j].name);
      return false;
    }
  }
  return true;
}

// Per-fold differences a - b.
std::vector<double> differences(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  return d;
}

double cv_of(const std::shared_ptr<const PressureModel>& base, const Candidate& cand,
             const std::vector<double>& start, const std::vector<Case>& cases,
             const std::vector<double>& measured, const std::vector<std::size_t>& sample,
             const Folds& folds) {
  std::vector<std::vector<double>> per_fold(folds.count);
#pragma omp parallel for schedule(dynamic)
  for (int f = 0; f < folds.count; ++f)
    per_fold[f] = heldout_errors(base, cand, cases, measured, sample, folds, f, start);
  return summarise(per_fold).mape_percent;
}

}  // namespace


namespace {

// The candidate's parameters outside their declared physical range, one line each ("" if none).
std::string out_of_range_note(const Candidate& c, const std::vector<double>& values) {
  std::string note;
  const auto specs = c.parameters();
  for (std::size_t j = 0; j < specs.size() && j < values.size(); ++j)
    if (!within_physical_range(specs[j], values[j]))
      note += fmt::format("{}{} = {:.4g} outside its physical range [{:g}, {:g}] ({}): not kept", note.empty() ? "" : "; ",
                          specs[j].name, values[j], specs[j].lo, specs[j].hi, specs[j].range_reason);
  return note;
}

// Starting points for a candidate that adds `added` on top of a model with `prefix` values: the
// prefix's values with the new effect's initial values, and those with its positive parameters
// divided and multiplied by 3.
std::vector<std::vector<double>> starts_on_top(const std::vector<double>& prefix, const Effect& added) {
  std::vector<double> initial;
  bool any_log = false;
  for (const auto& p : added.parameters()) {
    initial.push_back(p.initial);
    any_log = any_log || p.transform == ParameterTransform::Log;
  }
  std::vector<std::vector<double>> out;
  const auto push = [&](double factor) {
    std::vector<double> v = prefix;
    const auto specs = added.parameters();
    for (std::size_t j = 0; j < specs.size(); ++j)
      v.push_back(specs[j].transform == ParameterTransform::Log ? initial[j] * factor : initial[j]);
    out.push_back(std::move(v));
  };
  push(1.0);
  if (any_log) {
    push(1.0 / 3.0);
    push(3.0);
  }
  return out;
}

struct Workspace {
  const std::shared_ptr<const PressureModel>* base;
  const std::vector<Case>* cases;       // the working rows
  const std::vector<double>* measured;
  const DiagnoseOptions* options;
};

// The structure of a model's residual on the given rows (the one permutation stream: options.seed).
StructureReport structure_of(const std::vector<double>& residual, const std::vector<Case>& subset,
                             const DiagnoseOptions& options, std::vector<std::string>* skipped) {
  std::vector<std::string> skip;
  const std::vector<DataColumn> columns = numeric_columns(subset, &skip);
  std::vector<Grouping> groupings = {group_rows(subset, GroupBy::Mix), group_rows(subset, GroupBy::Series)};
  for (const auto& column : text_columns(subset)) groupings.push_back(group_by_label(subset, column));
  StructureReport r = analyse_residual(residual, columns, groupings, options.permutations, options.seed, options.alpha);
  r.skipped.insert(r.skipped.begin(), skip.begin(), skip.end());
  if (skipped) *skipped = skip;
  return r;
}

// Chooses among evaluated results (index 0: the current model, no effect added): the best by CV
// error among those fitted, inside their physical range; ties within one standard error; the
// fewest parameters among the ties that beat the current model at alpha.
int choose(std::vector<CandidateResult>& results, const std::vector<double>& current_fold_errors, int tried_so_far,
           const Workspace& w, const std::vector<std::size_t>& rows, CaseCache& cache,
           const std::shared_ptr<const PressureModel>& base, std::vector<std::string>* ties) {
  for (auto& r : results) {
    if (r.candidate.effects.empty() || &r == &results.front()) continue;
    if (!r.fit.ok) {
      r.note = r.fit.message;
      continue;
    }
    const std::string range = out_of_range_note(r.candidate, r.fit.values);
    if (!range.empty()) {
      r.out_of_range = true;
      r.note = range;
    }
    const stats::TTest t = stats::one_sample_t_test(differences(current_fold_errors, r.fold_errors_percent));
    r.p_vs_base = std::min(1.0, t.p_greater * tried_so_far);
  }
  const CandidateResult current = results.front();
  std::stable_sort(results.begin() + 1, results.end(), [](const CandidateResult& a, const CandidateResult& b) {
    const double x = std::isfinite(a.cv_mape_percent) ? a.cv_mape_percent : 1e300;
    const double y = std::isfinite(b.cv_mape_percent) ? b.cv_mape_percent : 1e300;
    return x < y;
  });
  // Kept only with every parameter inside its physical range and identified (not fixed by another,
  // not a collapsed interval, not a direction the data leave free).
  for (auto& r : results) {
    if (!r.fit.ok || r.out_of_range) continue;
    for (const auto& e : r.fit.estimates)
      if (e.status.rfind("not identified", 0) == 0) {
        r.unidentified = true;
        r.note += (r.note.empty() ? "" : "; ") + fmt::format("{} {}: not kept", e.name, e.status);
        break;
      }
  }
  const auto usable = [](const CandidateResult& r) { return r.fit.ok && !r.out_of_range && !r.unidentified; };
  int best = -1;
  for (int i = 1; i < static_cast<int>(results.size()); ++i)
    if (usable(results[i])) {
      best = i;
      break;
    }
  if (best < 0) return -1;
  const auto& b = results[best];
  const FitData all{&cache.for_candidate(b.candidate), w.measured, rows};
  const std::vector<double> best_res = relative_residuals(*b.candidate.build(base, b.fit.values), all);
  std::vector<int> tied = {best};
  for (int i = 1; i < static_cast<int>(results.size()); ++i) {
    auto& r = results[i];
    if (i == best || !usable(r)) continue;
    const std::vector<double> diff = differences(r.fold_errors_percent, b.fold_errors_percent);
    const double se = stats::standard_deviation(diff) / std::sqrt(static_cast<double>(diff.size()));
    r.ties_with_best = stats::mean(diff) <= se + 1e-12;
    const FitData own{&cache.for_candidate(r.candidate), w.measured, rows};
    const std::vector<double> res = relative_residuals(*r.candidate.build(base, r.fit.values), own);
    double gap = 0;
    for (std::size_t k = 0; k < res.size(); ++k) gap = std::max(gap, std::fabs(res[k] - best_res[k]));
    r.same_predictions_as_best = gap < 1e-6;
    if (r.ties_with_best) tied.push_back(i);
  }
  results[best].ties_with_best = true;
  const double alpha = w.options->alpha;
  int chosen = best;
  for (int i : tied) {
    const auto& r = results[i];
    if (r.p_vs_base >= alpha) continue;
    const auto& c = results[chosen];
    if (c.p_vs_base >= alpha || r.candidate.parameter_count() < c.candidate.parameter_count()) chosen = i;
  }
  (void)current;
  if (results[chosen].p_vs_base >= alpha) return -1;
  for (int i : tied)
    if (i != chosen) ties->push_back(results[i].candidate.name());
  return chosen;
}

// `current` with effect `e` added: before the first grouping effect (a factor per level scales the
// wall stress of the whole model, every other effect included), else last. `starts` gets the
// starting points: current's values with e's initial ones (and, for its positive parameters, those
// divided and multiplied by 3) in the same order.
Candidate with_effect(const Candidate& current, const std::vector<double>& values, const std::shared_ptr<const Effect>& e,
                      std::vector<std::vector<double>>* starts) {
  std::size_t at = current.effects.size(), offset = values.size();
  if (e->levels().empty()) {
    std::size_t o = 0;
    for (std::size_t i = 0; i < current.effects.size(); ++i) {
      if (!current.effects[i]->levels().empty()) {
        at = i;
        offset = o;
        break;
      }
      o += current.effects[i]->parameters().size();
    }
  }
  Candidate out = current;
  out.effects.insert(out.effects.begin() + static_cast<long>(at), e);
  if (starts) {
    starts->clear();
    const std::vector<double> head(values.begin(), values.begin() + static_cast<long>(std::min(offset, values.size())));
    const std::vector<double> tail(values.begin() + static_cast<long>(std::min(offset, values.size())), values.end());
    for (auto v : starts_on_top(head, *e)) {
      v.insert(v.end(), tail.begin(), tail.end());
      starts->push_back(std::move(v));
    }
  }
  return out;
}

// The candidates of one step on top of `current` (its fitted values `current_values`).
std::vector<CandidateResult> step_candidates(const Workspace& w, const std::vector<std::size_t>& rows,
                                             const std::vector<Case>& subset, const Candidate& current,
                                             const std::vector<double>& current_values, const StructureReport& structure,
                                             CaseCache& cache, Selection& sel, bool first) {
  const DiagnoseOptions& o = *w.options;
  const auto& base = *w.base;
  const auto wanted = [&](const std::string& kind) {
    return o.effect_kinds.empty() || std::find(o.effect_kinds.begin(), o.effect_kinds.end(), kind) != o.effect_kinds.end();
  };
  const auto used = [&](const std::string& name) {
    return std::any_of(current.effects.begin(), current.effects.end(), [&](const auto& e) { return e->name() == name; });
  };
  std::vector<std::shared_ptr<const Effect>> singles;
  std::vector<std::string> skipped;
  const std::vector<DataColumn> columns = numeric_columns(subset, &skipped);
  for (const auto& info : effect_catalogue()) {
    if (info.needs_covariate || !wanted(info.kind)) continue;
    double reference = 0.0;
    if (info.kind == "herschel_bulkley_layer") {  // U0: the geometric mean velocity of the rows
      double log_sum = 0;
      for (const auto& c : subset) log_sum += std::log(data_column_value(c, "velocity_m_s").value_or(1.0));
      reference = std::exp(log_sum / static_cast<double>(subset.size()));
    }
    singles.push_back(make_effect(info.kind, "", "", reference));
  }
  std::vector<const DataColumn*> taken;
  for (const auto& test : structure.ranked) {
    if (test.is_group || static_cast<int>(taken.size()) >= o.covariate_columns) continue;
    const auto column = std::find_if(columns.begin(), columns.end(), [&](const DataColumn& c) { return c.name == test.name; });
    if (column == columns.end()) continue;
    const bool duplicate = std::any_of(taken.begin(), taken.end(), [&](const DataColumn* t) {
      return std::fabs(stats::pearson(t->values, column->values)) > 0.99;
    });
    if (duplicate) {
      if (first)
        sel.notes.push_back(fmt::format("Column {} is not tried as a covariate: it duplicates a column already tried "
                                        "(|r| > 0.99).", column->name));
      continue;
    }
    taken.push_back(&*column);
    const double reference = stats::mean(column->values);
    const double spread = stats::standard_deviation(column->values);
    if (wanted("covariate_linear")) singles.push_back(make_effect("covariate_linear", column->name, "", reference, spread));
    if (wanted("covariate_via"))
      for (const auto& target : covariate_via_targets())
        singles.push_back(make_effect("covariate_via", column->name, target, reference, spread));
  }
  if (wanted("group_factor"))
    for (const auto& column : text_columns(subset)) {
      std::vector<std::pair<std::string, int>> dropped;
      std::vector<std::size_t> all(subset.size());
      std::iota(all.begin(), all.end(), 0);
      const std::vector<std::string> levels = fitted_levels(subset, all, column, &dropped);
      if (first)
        for (const auto& [level, count] : dropped)
          sel.notes.push_back(fmt::format("Level '{}' of column {} has {} row(s), fewer than {}: it gets no factor of "
                                          "its own (factor 1, the model without the grouping).",
                                          level.empty() ? "(blank)" : level, column, count, kMinRowsPerLevel));
      if (levels.empty() || levels.size() + dropped.size() < 2) {
        if (first)
          sel.notes.push_back(fmt::format("Column {} is not tried as a grouping effect: it has {} level(s) with at least "
                                          "{} rows.", column, levels.size(), kMinRowsPerLevel));
        continue;
      }
      singles.push_back(make_effect("group_factor", column, "", 0.0, 1.0, levels));
    }
  const auto current_model = current.build(base, current_values);
  std::vector<CandidateResult> out;
  for (const auto& e : singles) {
    if (used(e->name())) continue;
    Candidate alone{{e}};
    std::vector<std::vector<double>> starts;
    const Candidate cand = with_effect(current, current_values, e, &starts);
    cache.prepare(alone);
    cache.prepare(cand);
    std::string why;
    if (!applicable(current_model, alone, cache.for_candidate(cand), *w.measured, rows, &why)) {
      if (first) sel.not_applicable.push_back(fmt::format("{}: {}", e->name(), why));
      continue;
    }
    if (4 * cand.parameter_count() > static_cast<int>(rows.size())) continue;
    CandidateResult r;
    r.candidate = cand;
    if (!current.effects.empty()) r.starts = starts;
    out.push_back(r);
  }
  return out;
}

// The forward selection on the given working rows.
Selection run_selection(const Workspace& w, std::vector<std::size_t> rows, const std::string& label) {
  const DiagnoseOptions& o = *w.options;
  const auto& base = *w.base;
  Selection sel;
  sel.rows = rows;
  std::vector<Case> subset;
  for (std::size_t i : rows) subset.push_back((*w.cases)[i]);
  const Folds folds = make_folds(subset, o.cv_groups, o.max_folds, o.seed);
  sel.cv_grouping = folds.description;
  sel.folds = folds.count;
  CaseCache cache(*w.cases);
  cache.prepare(Candidate{});

  Candidate current;
  std::vector<double> current_values;
  CandidateResult current_result;  // its CV
  {
    std::vector<CandidateResult> none(1);
    evaluate_candidates(none, base, cache, *w.measured, rows, folds, o, label + " base");
    current_result = none.front();
  }
  sel.base_cv_mape_percent = current_result.cv_mape_percent;
  const auto residual_of = [&](const Candidate& c, const std::vector<double>& values) {
    const FitData data{&cache.for_candidate(c), w.measured, rows};
    return relative_residuals(*c.build(base, values), data);
  };
  StructureReport structure = structure_of(residual_of(current, current_values), subset, o, nullptr);
  sel.base_structure = structure;
  int tried = 0;
  for (int step = 1; step <= o.max_steps; ++step) {
    if (step > 1 && structure.is_noise) {
      sel.stop_reason = fmt::format("Stopped after step {}: the residual is consistent with noise.", step - 1);
      break;
    }
    std::vector<CandidateResult> results(1, current_result);
    std::vector<CandidateResult> fresh =
        step_candidates(w, rows, subset, current, current_values, structure, cache, sel, step == 1);
    if (fresh.empty()) {
      sel.stop_reason = fmt::format("Stopped at step {}: no further candidate (the rows cannot carry more parameters, "
                                    "or every effect is used).", step);
      break;
    }
    results.insert(results.end(), fresh.begin(), fresh.end());
    say(o, fmt::format("  {} step {}: {} candidates on top of {}; CV: {}", label, step, fresh.size(), current.name(),
                       folds.description));
    std::vector<CandidateResult> evaluated(results.begin() + 1, results.end());
    evaluate_candidates(evaluated, base, cache, *w.measured, rows, folds, o, fmt::format("{} step {}", label, step));
    std::copy(evaluated.begin(), evaluated.end(), results.begin() + 1);
    if (step == 1 && o.pairs) {  // pairs of the three best singles that beat the base model
      std::vector<int> order;
      for (int i = 1; i < static_cast<int>(results.size()); ++i)
        if (results[i].fit.ok && results[i].cv_mape_percent < results[0].cv_mape_percent) order.push_back(i);
      std::sort(order.begin(), order.end(),
                [&](int a, int b) { return results[a].cv_mape_percent < results[b].cv_mape_percent; });
      if (order.size() > 3) order.resize(3);
      std::vector<CandidateResult> pairs;
      for (std::size_t a = 0; a < order.size(); ++a)
        for (std::size_t b = a + 1; b < order.size(); ++b) {
          const auto& ra = results[order[a]];
          const auto& rb = results[order[b]];
          CandidateResult p;
          const bool swap = !ra.candidate.effects.front()->levels().empty();  // a grouping's factor goes last
          const auto& first = swap ? rb : ra;
          const auto& second = swap ? ra : rb;
          p.candidate.effects = {first.candidate.effects.front(), second.candidate.effects.front()};
          if (4 * p.candidate.parameter_count() > static_cast<int>(rows.size())) continue;
          p.fit.values = first.fit.values;
          p.fit.values.insert(p.fit.values.end(), second.fit.values.begin(), second.fit.values.end());
          pairs.push_back(p);
        }
      if (!pairs.empty()) {
        evaluate_candidates(pairs, base, cache, *w.measured, rows, folds, o, label + " pairs");
        results.insert(results.end(), pairs.begin(), pairs.end());
      }
    }
    tried += static_cast<int>(results.size()) - 1;
    std::vector<std::string> ties;
    const int chosen = choose(results, current_result.fold_errors_percent, tried, w, rows, cache, base, &ties);
    if (step == 1) {
      sel.first_candidates = results;
      sel.first_chosen = chosen;
      sel.first_ties = ties;
    }
    if (chosen < 0) {
      sel.stop_reason =
          structure.is_noise
              ? fmt::format("Stopped at step {}: no candidate is supported, and the residual is consistent with noise.", step)
              : fmt::format("Stopped at step {}: no candidate is supported (Bonferroni over {} tried). The residual "
                            "remains structured in {}; no effect in the library explains it.",
                            step, tried, structured_in(structure));
      break;
    }
    const CandidateResult& c = results[chosen];
    SelectionStep st;
    st.model = c.candidate;
    for (const auto& e : c.candidate.effects)
      if (std::none_of(current.effects.begin(), current.effects.end(), [&](const auto& x) { return x == e; }))
        st.added += (st.added.empty() ? "" : "+") + e->name();
    st.fit = c.fit;
    st.fit_mape_percent = c.fit_mape_percent;
    st.cv_mape_percent = c.cv_mape_percent;
    st.previous_cv_mape_percent = current_result.cv_mape_percent;
    st.p_vs_previous = c.p_vs_base;
    st.tried_so_far = tried;
    current = c.candidate;
    current_values = c.fit.values;
    current_result = c;
    structure = structure_of(residual_of(current, current_values), subset, o, nullptr);
    st.remaining = structure;
    sel.steps.push_back(st);
    say(o, fmt::format("  {} step {}: added {} (CV MAPE {:.2f} % -> {:.2f} %, p = {:.3g})", label, step, st.added,
                       st.previous_cv_mape_percent, st.cv_mape_percent, st.p_vs_previous));
    if (step == o.max_steps) sel.stop_reason = fmt::format("Stopped after {} steps (the most allowed).", step);
  }
  if (!structure.is_noise && !structure.small && sel.stop_reason.find("remains structured") == std::string::npos)
    sel.stop_reason += fmt::format(" The residual remains structured in {}; no effect in the library explains it.",
                                   structured_in(structure));
  sel.model = current;
  sel.fit = current_result.fit;
  if (current.effects.empty()) sel.fit = FitResult{};
  sel.cv_mape_percent = current_result.cv_mape_percent;
  sel.final_structure = structure;
  return sel;
}

}  // namespace

std::string outlier_rule() {
  return fmt::format("a row is an outlier when its residual under the model selected on every row lies more than {:g} "
                     "robust standard deviations from the median residual (robust sigma = 1.4826 x the median absolute "
                     "deviation, at least {:g} %; Iglewicz and Hoaglin's modified z-score)",
                     kOutlierCutoff, 100 * kOutlierFloor);
}

Diagnosis diagnose(const std::shared_ptr<const PressureModel>& base, const std::vector<MeasuredCase>& rows,
                   const DiagnoseOptions& options) {
  if (rows.size() < 4) throw UsageError(fmt::format("diagnose needs at least 4 rows, the table has {}", rows.size()));
  Diagnosis d;
  d.model = base->name();
  d.rows = rows.size();
  d.data_file = rows.front().file;
  d.domain = fitted_domain(rows);
  std::vector<Case> cases;
  cases.reserve(rows.size());
  for (const auto& r : rows) {
    cases.push_back(r.to_case());
    d.row_ids.push_back(r.test_id);
    d.mix_ids.push_back(r.mix_id);
  }
  d.measured_Pa_per_m = measured_losses(rows);
  const std::vector<double>& measured = d.measured_Pa_per_m;
  d.text_groupings = text_columns(cases);

  say(options, fmt::format("diagnose: {} on {} rows", d.model, rows.size()));
  d.before_Pa_per_m = predict_losses(*base, rows);
  d.before = error_metrics(d.before_Pa_per_m, measured);

  // The working set (every row, or a random sample of a large table).
  const std::vector<std::size_t> sample = choose_sample(rows.size(), options.sample_rows, options.seed);
  d.sample_size = sample.size();
  if (sample.size() < rows.size())
    d.notes.push_back(fmt::format("The table has {} rows: the structure tests, fits and cross-validation use a "
                                  "random sample of {} rows (seed {}); the kept correction is refitted on every "
                                  "row, and the errors before and after are over every row.",
                                  rows.size(), sample.size(), options.seed));
  std::vector<Case> work_cases;
  std::vector<double> work_measured;
  for (std::size_t i : sample) {
    work_cases.push_back(cases[i]);
    work_measured.push_back(measured[i]);
  }
  std::vector<std::size_t> work_rows(sample.size());
  std::iota(work_rows.begin(), work_rows.end(), 0);
  d.columns = numeric_columns(cases, nullptr);
  const Workspace w{&base, &work_cases, &work_measured, &options};

  Selection sel = run_selection(w, work_rows, "all rows");

  // Outliers under the model found on every row, by the robust rule; the search again without them.
  if (options.outliers) {
    CaseCache cache(work_cases);
    cache.prepare(sel.model);
    const FitData data{&cache.for_candidate(sel.model), &work_measured, work_rows};
    const std::vector<double> r =
        relative_residuals(*sel.model.build(base, sel.model.effects.empty() ? std::vector<double>{} : sel.fit.values), data);
    const double med = stats::median(r);
    std::vector<double> dev(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) dev[i] = std::fabs(r[i] - med);
    const double sigma = 1.4826 * stats::median(dev);
    d.outlier_median = med;
    d.outlier_mad_sigma = sigma;
    const double limit = kOutlierCutoff * std::max(sigma, kOutlierFloor);
    std::vector<std::size_t> kept;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (dev[i] <= limit) {
        kept.push_back(i);
        continue;
      }
      OutlierRow o;
      o.row = sample[i];
      o.test_id = d.row_ids[o.row];
      o.mix_id = d.mix_ids[o.row];
      o.measured_Pa_per_m = work_measured[i];
      o.predicted_Pa_per_m = work_measured[i] * (1.0 + r[i]);
      o.residual = r[i];
      o.robust_z = sigma > 0 ? (r[i] - med) / sigma : INFINITY;
      d.outliers.push_back(o);
    }
    if (!d.outliers.empty() && kept.size() >= 4) {
      say(options, fmt::format("  {} outlier row(s): the search again without them", d.outliers.size()));
      Selection clean = run_selection(w, kept, "without outliers");
      d.with_outliers = std::move(sel);
      sel = std::move(clean);
    }
  }

  // The kept search into the diagnosis.
  d.before_structure = sel.base_structure;
  d.before_cv_mape_percent = sel.base_cv_mape_percent;
  d.cv_grouping = sel.cv_grouping;
  d.folds = sel.folds;
  d.candidates = sel.first_candidates;
  d.chosen = sel.first_chosen;
  d.ties = sel.first_ties;
  d.not_applicable = sel.not_applicable;
  d.notes.insert(d.notes.end(), sel.notes.begin(), sel.notes.end());
  d.steps = sel.steps;
  d.stop_reason = sel.stop_reason;
  d.chosen_candidate = sel.model;

  // The kept model, refitted on every row; errors after.
  std::vector<std::size_t> fit_rows;  // every row of the table but the outliers
  {
    std::vector<bool> outlier(rows.size(), false);
    for (const auto& o : d.outliers)
      if (d.with_outliers) outlier[o.row] = true;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (!outlier[i]) fit_rows.push_back(i);
  }
  if (!sel.model.effects.empty()) {
    CaseCache every_case(cases);
    every_case.prepare(sel.model);
    const FitData every{&every_case.for_candidate(sel.model), &measured, fit_rows};
    say(options, fmt::format("  kept: {}; refitting on {} rows", sel.model.name(), fit_rows.size()));
    d.final_fit = sample.size() == rows.size() ? sel.fit : fit_candidate(base, sel.model, every, {sel.fit.values}, false);
    if (!d.final_fit.ok) d.final_fit = sel.fit;
    d.corrected = sel.model.build(base, d.final_fit.values);
    d.after_cv_mape_percent = sel.cv_mape_percent;
  } else {
    d.corrected = base;
    d.after_cv_mape_percent = d.before_cv_mape_percent;
  }
  d.after_Pa_per_m = predict_losses(*d.corrected, rows);
  d.after = error_metrics(d.after_Pa_per_m, measured);
  d.after_structure = sel.final_structure;

  // The other grouping, a harder test of the same choice (e.g. leave a whole mix series out).
  const GroupBy other = options.cv_groups == GroupBy::Mix ? GroupBy::Series : GroupBy::Mix;
  std::vector<Case> kept_cases;
  for (std::size_t i : sel.rows) kept_cases.push_back(work_cases[i]);
  if (group_rows(kept_cases, other).labels.size() >= 3) {
    const Folds folds2 = make_folds(kept_cases, other, options.max_folds, options.seed);
    CaseCache cache(work_cases);
    cache.prepare(Candidate{});
    cache.prepare(sel.model);
    d.second_grouping = folds2.description;
    d.before_cv2_mape_percent =
        cv_of(base, Candidate{}, {}, cache.for_candidate(Candidate{}), work_measured, sel.rows, folds2);
    d.after_cv2_mape_percent = !sel.model.effects.empty()
                                   ? cv_of(base, sel.model, sel.fit.values, cache.for_candidate(sel.model), work_measured,
                                           sel.rows, folds2)
                                   : d.before_cv2_mape_percent;
  }
  say(options, fmt::format("  done: MAPE {:.2f} % -> {:.2f} %, CV MAPE {:.2f} % -> {:.2f} %", d.before.mape_percent,
                           d.after.mape_percent, d.before_cv_mape_percent, d.after_cv_mape_percent));
  return d;
}

}  // namespace pumpsim
