#include "validation/stats.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <gsl/gsl_cdf.h>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace pumpsim::stats {

double mean(const std::vector<double>& x) {
  if (x.empty()) return 0.0;
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double standard_deviation(const std::vector<double>& x) {
  if (x.size() < 2) return 0.0;
  const double m = mean(x);
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  return std::sqrt(ss / static_cast<double>(x.size() - 1));
}

double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  const std::size_t mid = x.size() / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<long>(mid), x.end());
  const double upper = x[mid];
  if (x.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(x.begin(), x.begin() + static_cast<long>(mid)));
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("pearson: sizes differ");
  const double mx = mean(x), my = mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx <= 0 || syy <= 0) return 0.0;
  return sxy / std::sqrt(sxx * syy);
}

double correlation_p_value(double r, std::size_t n) {
  if (n < 3) return 1.0;
  const double dof = static_cast<double>(n) - 2.0;
  const double r2 = std::min(r * r, 1.0 - 1e-15);
  const double t = std::fabs(r) * std::sqrt(dof / (1.0 - r2));
  return 2.0 * gsl_cdf_tdist_Q(t, dof);
}

Anova one_way_anova(const std::vector<double>& y, const std::vector<int>& group, int group_count) {
  if (y.size() != group.size()) throw std::invalid_argument("one_way_anova: sizes differ");
  Anova out;
  const int n = static_cast<int>(y.size());
  out.df_between = group_count - 1;
  out.df_within = n - group_count;
  if (group_count < 2 || out.df_within < 1) return out;
  std::vector<double> sum(group_count, 0.0);
  std::vector<int> count(group_count, 0);
  double total = 0;
  for (int i = 0; i < n; ++i) {
    sum[group[i]] += y[i];
    ++count[group[i]];
    total += y[i];
  }
  const double grand = total / n;
  double ss_total = 0;
  for (double v : y) ss_total += (v - grand) * (v - grand);
  double ss_between = 0;
  for (int g = 0; g < group_count; ++g)
    if (count[g] > 0) ss_between += sum[g] * sum[g] / count[g];
  ss_between -= total * total / n;
  ss_between = std::max(0.0, ss_between);
  const double ss_within = std::max(0.0, ss_total - ss_between);
  if (ss_total <= 0) return out;
  out.r_squared = ss_between / ss_total;
  if (ss_within <= ss_total * 1e-14) {
    out.f = std::numeric_limits<double>::infinity();
    out.p_value = 0.0;
    return out;
  }
  out.f = (ss_between / out.df_between) / (ss_within / out.df_within);
  out.p_value = gsl_cdf_fdist_Q(out.f, out.df_between, out.df_within);
  return out;
}

TTest one_sample_t_test(const std::vector<double>& x) {
  TTest out;
  out.dof = static_cast<int>(x.size()) - 1;
  if (out.dof < 1) return out;
  const double m = mean(x);
  const double se = standard_deviation(x) / std::sqrt(static_cast<double>(x.size()));
  if (se <= 0) {
    out.t = m == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), m);
    out.p_two_sided = m == 0 ? 1.0 : 0.0;
    out.p_greater = m > 0 ? 0.0 : 1.0;
    return out;
  }
  out.t = m / se;
  out.p_two_sided = 2.0 * gsl_cdf_tdist_Q(std::fabs(out.t), out.dof);
  out.p_greater = gsl_cdf_tdist_Q(out.t, out.dof);
  return out;
}

double t_quantile(double probability, int dof) {
  if (dof < 1) return std::numeric_limits<double>::infinity();
  return gsl_cdf_tdist_Pinv(probability, dof);
}

double aicc(double ssr, std::size_t n, int fitted_parameters) {
  const double k = fitted_parameters + 1.0;
  const double nn = static_cast<double>(n);
  if (nn <= k + 1.0 || !(ssr > 0)) return std::numeric_limits<double>::infinity();
  return nn * std::log(ssr / nn) + 2.0 * k + 2.0 * k * (k + 1.0) / (nn - k - 1.0);
}

namespace {

// SplitMix64: a seed per permutation, so the result does not depend on the thread count.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Parametric p-values of every test for one residual vector. Numeric columns are pre-centred
// and scaled to unit norm, so r = <x_unit, y - mean(y)> / |y - mean(y)|.
struct Prepared {
  std::vector<std::vector<double>> unit_columns;  // per numeric test (empty for groups)
};

std::vector<double> p_values(const std::vector<double>& y, const std::vector<StructureTest>& tests,
                             const Prepared& prep, std::vector<double>* statistic,
                             std::vector<double>* r_squared) {
  const std::size_t n = y.size();
  const double my = mean(y);
  double syy = 0;
  for (double v : y) syy += (v - my) * (v - my);
  std::vector<double> p(tests.size(), 1.0);
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const auto& test = tests[t];
    if (test.is_group) {
      const Anova a = one_way_anova(y, test.groups, test.group_count);
      p[t] = a.p_value;
      if (statistic) (*statistic)[t] = a.f;
      if (r_squared) (*r_squared)[t] = a.r_squared;
    } else {
      const auto& x = prep.unit_columns[t];
      double r = 0;
      if (syy > 0 && !x.empty()) {
        double dot = 0;
        for (std::size_t i = 0; i < n; ++i) dot += x[i] * (y[i] - my);
        r = std::clamp(dot / std::sqrt(syy), -1.0, 1.0);
      }
      p[t] = x.empty() ? 1.0 : correlation_p_value(r, n);
      if (statistic) (*statistic)[t] = r;
      if (r_squared) (*r_squared)[t] = r * r;
    }
  }
  return p;
}

}  // namespace

std::vector<StructureTestResult> minp_permutation_tests(const std::vector<double>& y,
                                                        const std::vector<StructureTest>& tests,
                                                        int permutations, std::uint64_t seed) {
  Prepared prep;
  prep.unit_columns.resize(tests.size());
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const auto& test = tests[t];
    if (test.is_group) {
      if (test.groups.size() != y.size()) throw std::invalid_argument("group test: sizes differ");
      continue;
    }
    if (test.values.size() != y.size()) throw std::invalid_argument("column test: sizes differ");
    const double m = mean(test.values);
    std::vector<double> x(test.values.size());
    double norm = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = test.values[i] - m;
      norm += x[i] * x[i];
    }
    if (norm <= 0) continue;  // a constant column explains nothing (p = 1)
    for (double& v : x) v /= std::sqrt(norm);
    prep.unit_columns[t] = std::move(x);
  }

  std::vector<double> statistic(tests.size()), r_squared(tests.size());
  const std::vector<double> observed = p_values(y, tests, prep, &statistic, &r_squared);

  std::vector<int> exceed(tests.size(), 0);
  std::exception_ptr failure;  // an exception may not leave the parallel region: rethrown below
  if (permutations > 0 && !tests.empty()) {
#pragma omp parallel
    {
      std::vector<int> local(tests.size(), 0);
      std::vector<double> shuffled;
#pragma omp for schedule(static)
      for (int b = 0; b < permutations; ++b) {
        try {
          shuffled = y;
          std::mt19937_64 rng(
              splitmix64(seed ^ (0x5bd1e995ULL * static_cast<std::uint64_t>(b + 1))));
          for (std::size_t i = shuffled.size(); i > 1; --i) {
            std::uniform_int_distribution<std::size_t> pick(0, i - 1);
            std::swap(shuffled[i - 1], shuffled[pick(rng)]);
          }
          const std::vector<double> p = p_values(shuffled, tests, prep, nullptr, nullptr);
          const double min_p = *std::min_element(p.begin(), p.end());
          for (std::size_t t = 0; t < tests.size(); ++t)
            if (min_p <= observed[t]) ++local[t];
        } catch (...) {
#pragma omp critical
          if (!failure) failure = std::current_exception();
        }
      }
#pragma omp critical
      for (std::size_t t = 0; t < tests.size(); ++t) exceed[t] += local[t];
    }
  }
  if (failure) std::rethrow_exception(failure);

  std::vector<StructureTestResult> out;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    StructureTestResult r;
    r.name = tests[t].name;
    r.is_group = tests[t].is_group;
    r.statistic = statistic[t];
    r.r_squared = r_squared[t];
    r.p_raw = observed[t];
    r.p_adjusted = permutations > 0 ? (1.0 + exceed[t]) / (1.0 + permutations)
                                    : std::min(1.0, observed[t] * static_cast<double>(tests.size()));
    out.push_back(r);
  }
  return out;
}

}  // namespace pumpsim::stats
