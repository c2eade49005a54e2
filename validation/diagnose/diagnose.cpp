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
      for (const auto& e : c.effects)
        if (auto it = one.covariates.find(e->covariate()); it != one.covariates.end()) kept.insert(*it);
      one.covariates = std::move(kept);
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

// Absolute relative errors of a candidate on one held-out fold, fitted on the other folds.
std::vector<double> heldout_errors(const std::shared_ptr<const PressureModel>& base, const Candidate& cand,
                                   const std::vector<Case>& cases, const std::vector<double>& measured,
                                   const std::vector<std::size_t>& sample, const Folds& folds, int fold,
                                   const std::vector<double>& start) {
  FitData train{&cases, &measured, {}}, test{&cases, &measured, {}};
  for (std::size_t i = 0; i < sample.size(); ++i)
    (folds.of_position[i] == fold ? test : train).rows.push_back(sample[i]);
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
    const std::vector<std::vector<double>> starts =
        r.fit.values.empty() ? std::vector<std::vector<double>>{} : std::vector<std::vector<double>>{r.fit.values};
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

  // 1. Residuals of the base model.
  say(options, fmt::format("diagnose: {} on {} rows", d.model, rows.size()));
  d.before_Pa_per_m = predict_losses(*base, rows);
  d.before = error_metrics(d.before_Pa_per_m, measured);
  std::vector<double> before_residual(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    before_residual[i] = (measured[i] - d.before_Pa_per_m[i]) / measured[i];

  // 2. The working set (every row, or a random sample of a large table) and its structure.
  const std::vector<std::size_t> sample = choose_sample(rows.size(), options.sample_rows, options.seed);
  d.sample_size = sample.size();
  if (sample.size() < rows.size())
    d.notes.push_back(fmt::format("The table has {} rows: the structure tests, fits and cross-validation use a "
                                  "random sample of {} rows (seed {}); the chosen correction is refitted on every "
                                  "row, and the errors before and after are over every row.",
                                  rows.size(), sample.size(), options.seed));
  std::vector<Case> work_cases;
  std::vector<double> work_measured, work_residual;
  for (std::size_t i : sample) {
    work_cases.push_back(cases[i]);
    work_measured.push_back(measured[i]);
    work_residual.push_back(before_residual[i]);
  }
  std::vector<std::size_t> work_rows(sample.size());
  std::iota(work_rows.begin(), work_rows.end(), 0);

  std::vector<std::string> skipped;
  const std::vector<DataColumn> work_columns = numeric_columns(work_cases, &skipped);
  d.columns = numeric_columns(cases, nullptr);
  const std::vector<Grouping> groupings = {group_rows(work_cases, GroupBy::Mix),
                                           group_rows(work_cases, GroupBy::Series)};
  say(options, fmt::format("  residual structure: {} columns, 2 groupings, {} permutations", work_columns.size(),
                           options.permutations));
  d.before_structure = analyse_residual(work_residual, work_columns, groupings, options.permutations, options.seed,
                                        options.alpha);
  d.before_structure.skipped.insert(d.before_structure.skipped.begin(), skipped.begin(), skipped.end());

  // 3. Folds and candidates.
  const Folds folds = make_folds(work_cases, options.cv_groups, options.max_folds, options.seed);
  d.cv_grouping = folds.description;
  d.folds = folds.count;

  std::vector<Candidate> singles;
  const auto wanted = [&](const std::string& kind) {
    return options.effect_kinds.empty() ||
           std::find(options.effect_kinds.begin(), options.effect_kinds.end(), kind) != options.effect_kinds.end();
  };
  for (const auto& info : effect_catalogue())
    if (!info.needs_covariate && wanted(info.kind)) singles.push_back({{make_effect(info.kind)}});
  // The most telling columns, skipping one that duplicates a column already taken (|r| > 0.99,
  // e.g. flow and velocity in one pipe size): it would only repeat the same candidates.
  std::vector<const DataColumn*> taken;
  for (const auto& test : d.before_structure.ranked) {
    if (test.is_group || static_cast<int>(taken.size()) >= options.covariate_columns) continue;
    const auto column = std::find_if(work_columns.begin(), work_columns.end(),
                                     [&](const DataColumn& c) { return c.name == test.name; });
    if (column == work_columns.end()) continue;
    const bool duplicate = std::any_of(taken.begin(), taken.end(), [&](const DataColumn* t) {
      return std::fabs(stats::pearson(t->values, column->values)) > 0.99;
    });
    if (duplicate) {
      d.notes.push_back(fmt::format("Column {} is not tried as a covariate: it duplicates a column already tried "
                                    "(|r| > 0.99).", column->name));
      continue;
    }
    taken.push_back(&*column);
    const double reference = stats::mean(column->values);
    const double spread = stats::standard_deviation(column->values);
    if (wanted("covariate_linear"))
      singles.push_back({{make_effect("covariate_linear", column->name, "", reference, spread)}});
    if (wanted("covariate_via"))
      for (const auto& target : covariate_via_targets())
        singles.push_back({{make_effect("covariate_via", column->name, target, reference, spread)}});
  }
  CaseCache cache(work_cases);
  for (const auto& cand : singles) cache.prepare(cand);
  cache.prepare(Candidate{});

  std::vector<CandidateResult> results;
  {
    CandidateResult none;
    results.push_back(none);
  }
  for (const auto& cand : singles) {
    std::string why;
    if (!applicable(base, cand, cache.for_candidate(cand), work_measured, work_rows, &why)) {
      d.not_applicable.push_back(fmt::format("{}: {}", cand.name(), why));
      continue;
    }
    CandidateResult r;
    r.candidate = cand;
    results.push_back(r);
  }
  say(options, fmt::format("  {} candidates ({} not applicable to {}); CV: {}", results.size() - 1,
                           d.not_applicable.size(), d.model, folds.description));
  evaluate_candidates(results, base, cache, work_measured, work_rows, folds, options, "singles");

  // 4. Pairs of the best singles that beat the base model, where the data can carry them.
  if (options.pairs) {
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
        p.candidate.effects = {ra.candidate.effects.front(), rb.candidate.effects.front()};
        if (4 * p.candidate.parameter_count() > static_cast<int>(work_rows.size())) continue;
        p.fit.values = ra.fit.values;
        p.fit.values.insert(p.fit.values.end(), rb.fit.values.begin(), rb.fit.values.end());
        pairs.push_back(p);
      }
    if (!pairs.empty()) {
      evaluate_candidates(pairs, base, cache, work_measured, work_rows, folds, options, "pairs");
      results.insert(results.end(), pairs.begin(), pairs.end());
    }
  }

  // 5. Rank, test against the base model, find ties, choose.
  const CandidateResult base_result = results.front();
  const int tried = static_cast<int>(results.size()) - 1;
  for (auto& r : results) {
    if (r.candidate.effects.empty()) continue;
    if (!r.fit.ok) {
      r.note = r.fit.message;
      continue;
    }
    const stats::TTest t = stats::one_sample_t_test(differences(base_result.fold_errors_percent, r.fold_errors_percent));
    r.p_vs_base = std::min(1.0, t.p_greater * tried);
  }
  std::stable_sort(results.begin(), results.end(), [](const CandidateResult& a, const CandidateResult& b) {
    const double x = std::isfinite(a.cv_mape_percent) ? a.cv_mape_percent : 1e300;
    const double y = std::isfinite(b.cv_mape_percent) ? b.cv_mape_percent : 1e300;
    return x < y;
  });
  int best = -1;
  for (int i = 0; i < static_cast<int>(results.size()); ++i)
    if (!results[i].candidate.effects.empty() && results[i].fit.ok) {
      best = i;
      break;
    }
  d.before_cv_mape_percent = base_result.cv_mape_percent;
  if (best >= 0) {
    const auto& b = results[best];
    const auto best_model = b.candidate.build(base, b.fit.values);
    const FitData all{&cache.for_candidate(b.candidate), &work_measured, work_rows};
    const std::vector<double> best_res = relative_residuals(*best_model, all);
    std::vector<int> tied = {best};
    for (int i = 0; i < static_cast<int>(results.size()); ++i) {
      auto& r = results[i];
      if (i == best || r.candidate.effects.empty() || !r.fit.ok) continue;
      const std::vector<double> diff = differences(r.fold_errors_percent, b.fold_errors_percent);
      const double se = stats::standard_deviation(diff) / std::sqrt(static_cast<double>(diff.size()));
      r.ties_with_best = stats::mean(diff) <= se + 1e-12;
      const FitData own{&cache.for_candidate(r.candidate), &work_measured, work_rows};
      const std::vector<double> res = relative_residuals(*r.candidate.build(base, r.fit.values), own);
      double gap = 0;
      for (std::size_t k = 0; k < res.size(); ++k) gap = std::max(gap, std::fabs(res[k] - best_res[k]));
      r.same_predictions_as_best = gap < 1e-6;
      if (r.ties_with_best) tied.push_back(i);
    }
    results[best].ties_with_best = true;
    // Parsimony among ties: fewest parameters, then lowest CV error; it must still beat the base.
    int chosen = best;
    for (int i : tied) {
      const auto& r = results[i];
      if (r.p_vs_base >= options.alpha) continue;
      const auto& c = results[chosen];
      if (c.p_vs_base >= options.alpha || r.candidate.parameter_count() < c.candidate.parameter_count())
        chosen = i;
    }
    if (results[chosen].p_vs_base < options.alpha) {
      d.chosen = chosen;
      for (int i : tied)
        if (i != chosen) d.ties.push_back(results[i].candidate.name());
    }
  }
  d.candidates = results;

  // 6. The corrected model, refitted on every row; errors after.
  if (d.chosen >= 0) {
    const auto& c = d.candidates[d.chosen];
    CaseCache every_case(cases);
    every_case.prepare(c.candidate);
    std::vector<std::size_t> all_rows(rows.size());
    std::iota(all_rows.begin(), all_rows.end(), 0);
    const FitData every{&every_case.for_candidate(c.candidate), &measured, all_rows};
    d.chosen_candidate = c.candidate;
    say(options, fmt::format("  chosen: {}; refitting on all {} rows", c.candidate.name(), rows.size()));
    d.final_fit = sample.size() == rows.size() ? c.fit : fit_candidate(base, c.candidate, every, {c.fit.values}, false);
    if (!d.final_fit.ok) d.final_fit = c.fit;
    d.corrected = c.candidate.build(base, d.final_fit.values);
    d.after_cv_mape_percent = c.cv_mape_percent;
  } else {
    d.corrected = base;
    d.after_cv_mape_percent = d.before_cv_mape_percent;
  }
  d.after_Pa_per_m = predict_losses(*d.corrected, rows);
  d.after = error_metrics(d.after_Pa_per_m, measured);
  std::vector<double> after_residual(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) after_residual[i] = (measured[i] - d.after_Pa_per_m[i]) / measured[i];
  std::vector<double> work_after_residual;
  for (std::size_t i : sample) work_after_residual.push_back(after_residual[i]);
  d.after_structure = analyse_residual(work_after_residual, work_columns, groupings, options.permutations,
                                       options.seed + 1, options.alpha);

  // 7. The other grouping, a harder test of the same choice (e.g. leave a whole mix series out).
  const GroupBy other = options.cv_groups == GroupBy::Mix ? GroupBy::Series : GroupBy::Mix;
  const Folds folds2 = make_folds(work_cases, other, options.max_folds, options.seed);
  if (group_rows(work_cases, other).labels.size() >= 3) {
    d.second_grouping = folds2.description;
    d.before_cv2_mape_percent =
        cv_of(base, Candidate{}, {}, cache.for_candidate(Candidate{}), work_measured, work_rows, folds2);
    cache.prepare(d.chosen_candidate);
    d.after_cv2_mape_percent = d.chosen >= 0 ? cv_of(base, d.chosen_candidate, d.candidates[d.chosen].fit.values,
                                                     cache.for_candidate(d.chosen_candidate), work_measured,
                                                     work_rows, folds2)
                                             : d.before_cv2_mape_percent;
  }
  say(options, fmt::format("  done: MAPE {:.2f} % -> {:.2f} %, CV MAPE {:.2f} % -> {:.2f} %", d.before.mape_percent,
                           d.after.mape_percent, d.before_cv_mape_percent, d.after_cv_mape_percent));
  return d;
}

}  // namespace pumpsim
