// The statistics of `diagnose` against hand calculations and closed forms, and the permutation
// minP adjustment's family-wise error rate under the null hypothesis.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "src/core/units.hpp"
#include "validation/stats.hpp"

using namespace pumpsim;

TEST_CASE("Stats: Pearson r and its p-value match a hand calculation", "[stats]") {
  // x = 1..5, y = 2,4,5,4,5: Sxy = 6, Sxx = 10, Syy = 6, r = 6 / sqrt(60).
  const std::vector<double> x = {1, 2, 3, 4, 5}, y = {2, 4, 5, 4, 5};
  const double r = stats::pearson(x, y);
  CHECK(r == Approx(6.0 / std::sqrt(60.0)).epsilon(1e-12));
  // t = r sqrt(3 / (1 - r^2)); Student t with 3 dof has the closed-form CDF
  // F(t) = 1/2 + [t / (sqrt 3 (1 + t^2 / 3)) + atan(t / sqrt 3)] / pi.
  const double t = r * std::sqrt(3.0 / (1.0 - r * r));
  const double cdf = 0.5 + (t / (std::sqrt(3.0) * (1.0 + t * t / 3.0)) + std::atan(t / std::sqrt(3.0))) / units::pi;
  CHECK(stats::correlation_p_value(r, x.size()) == Approx(2.0 * (1.0 - cdf)).epsilon(1e-9));
  CHECK(stats::pearson({1, 1, 1}, {1, 2, 3}) == 0.0);  // a constant column explains nothing
}

TEST_CASE("Stats: one-way ANOVA of two groups: F = 13.5 by hand", "[stats]") {
  // Groups {1,2,3} and {4,5,6}: SS_between = 6 (2 - 3.5)^2 = 13.5 on 1 dof, SS_within = 4 on 4 dof.
  const stats::Anova a = stats::one_way_anova({1, 2, 3, 4, 5, 6}, {0, 0, 0, 1, 1, 1}, 2);
  CHECK(a.f == Approx(13.5).epsilon(1e-12));
  CHECK(a.df_between == 1);
  CHECK(a.df_within == 4);
  CHECK(a.r_squared == Approx(13.5 / 17.5).epsilon(1e-12));
  // F(1, 4) is t^2 with 4 dof, whose two-sided tail is closed-form: P(|T| > t) = 1 - t (t^2 + 6) / (t^2 + 4)^(3/2).
  const double t = std::sqrt(13.5);
  CHECK(a.p_value == Approx(1.0 - t / std::sqrt(t * t + 4.0) * (1.0 + 2.0 / (t * t + 4.0))).epsilon(1e-9));
}

TEST_CASE("Stats: one-sample t-test with 2 dof matches its closed form", "[stats]") {
  // {1, 2, 3}: mean 2, sd 1, t = 2 sqrt 3; with 2 dof P(|T| > t) = 1 - t / sqrt(2 + t^2).
  const stats::TTest t = stats::one_sample_t_test({1, 2, 3});
  CHECK(t.t == Approx(2.0 * std::sqrt(3.0)).epsilon(1e-12));
  CHECK(t.p_two_sided == Approx(1.0 - t.t / std::sqrt(2.0 + t.t * t.t)).epsilon(1e-9));
  CHECK(t.p_greater == Approx(0.5 * t.p_two_sided).epsilon(1e-9));
}

TEST_CASE("Stats: AICc by hand", "[stats]") {
  // n = 10, SSR = 2, one fitted parameter (k = 2 with the variance):
  // 10 ln(0.2) + 4 + 2*2*3/7.
  CHECK(stats::aicc(2.0, 10, 1) == Approx(10.0 * std::log(0.2) + 4.0 + 12.0 / 7.0).epsilon(1e-12));
  CHECK(std::isinf(stats::aicc(2.0, 3, 1)));  // n <= k + 1: undefined
  CHECK(stats::t_quantile(0.975, 1) == Approx(12.7062).epsilon(1e-5));  // tan(pi (0.975 - 1/2))
}

TEST_CASE("Stats: minP permutation tests find a real correlation among noise columns", "[stats]") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 30;
  std::vector<stats::StructureTest> tests(6);
  std::vector<double> y(n);
  for (int t = 0; t < 6; ++t) {
    tests[t].name = "x" + std::to_string(t);
    for (int i = 0; i < n; ++i) tests[t].values.push_back(g(rng));
  }
  for (int i = 0; i < n; ++i) y[i] = tests[3].values[i] + 0.3 * g(rng);
  const auto results = stats::minp_permutation_tests(y, tests, 199, 11);
  CHECK(results[3].p_adjusted == Approx(1.0 / 200.0));  // no permutation reaches it
  for (int t = 0; t < 6; ++t) {
    CHECK(results[t].p_adjusted >= results[t].p_raw);  // adjustment never makes a test stronger
    if (t != 3) CHECK(results[t].p_adjusted > 0.05);
  }
}

TEST_CASE("Stats: minP keeps the family-wise false-positive rate near 5 % where raw p-values do not", "[stats]") {
  // 200 null data sets (pure noise residual, 10 unrelated columns and one grouping), 199 permutations.
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> g(0.0, 1.0);
  const int runs = 200, n = 24;
  int adjusted_hits = 0, raw_hits = 0;
  for (int run = 0; run < runs; ++run) {
    std::vector<stats::StructureTest> tests(11);
    for (int t = 0; t < 10; ++t)
      for (int i = 0; i < n; ++i) tests[t].values.push_back(g(rng));
    tests[10].is_group = true;
    tests[10].group_count = 4;
    for (int i = 0; i < n; ++i) tests[10].groups.push_back(i % 4);
    std::vector<double> y(n);
    for (double& v : y) v = g(rng);
    const auto results = stats::minp_permutation_tests(y, tests, 199, static_cast<std::uint64_t>(run));
    bool any_adjusted = false, any_raw = false;
    for (const auto& r : results) {
      any_adjusted = any_adjusted || r.p_adjusted < 0.05;
      any_raw = any_raw || r.p_raw < 0.05;
    }
    adjusted_hits += any_adjusted;
    raw_hits += any_raw;
  }
  // Expected 5 % (10 of 200; binomial sd 3.1): allow up to 20. Raw p-values over 11 tests: ~43 %.
  CHECK(adjusted_hits <= 20);
  CHECK(raw_hits >= 50);
}
