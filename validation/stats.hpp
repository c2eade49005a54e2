// Statistics used by `pumpsim diagnose`: correlation and one-way ANOVA with their parametric
// p-values, Student-t tests, AICc, and a permutation minP adjustment that accounts for having
// tested many columns at once (Westfall & Young 1993, single-step minP).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace pumpsim::stats {

double mean(const std::vector<double>& x);
// Sample standard deviation (n - 1 in the denominator); 0 for fewer than two values.
double standard_deviation(const std::vector<double>& x);

// Median (the mean of the two middle values for an even count); 0 for no values.
double median(std::vector<double> x);

// Pearson correlation of x and y; 0 when either is constant. Throws std::invalid_argument on
// different sizes.
double pearson(const std::vector<double>& x, const std::vector<double>& y);

// Two-sided p-value of a Pearson correlation r over n pairs: t = r sqrt((n-2)/(1-r^2)), n-2 dof.
double correlation_p_value(double r, std::size_t n);

// One-way ANOVA of y by group labels (0..k-1): F = [SS_between/(k-1)] / [SS_within/(n-k)].
struct Anova {
  double f = 0;
  int df_between = 0, df_within = 0;
  double p_value = 1;        // upper tail of F(df_between, df_within)
  double r_squared = 0;      // SS_between / SS_total
};
Anova one_way_anova(const std::vector<double>& y, const std::vector<int>& group, int group_count);

// One-sample t-test of mean(x) = 0: t and its two-sided p-value (n - 1 dof).
struct TTest {
  double t = 0;
  int dof = 0;
  double p_two_sided = 1;
  double p_greater = 1;  // one-sided p for mean(x) > 0
};
TTest one_sample_t_test(const std::vector<double>& x);

// Quantile of Student's t with `dof` degrees of freedom (e.g. 0.975 for a 95 % interval).
double t_quantile(double probability, int dof);

// Akaike's criterion with the small-sample correction, for least squares with Gaussian errors:
// AICc = n ln(SSR/n) + 2k + 2k(k+1)/(n-k-1), k = fitted parameters + 1 (the noise variance).
// Infinite when n <= k + 1.
double aicc(double ssr, std::size_t n, int fitted_parameters);

// What the residual is tested against: a numeric column (correlation) or a grouping (ANOVA).
struct StructureTest {
  std::string name;                 // column or grouping name
  bool is_group = false;
  std::vector<double> values;       // numeric column (is_group == false)
  std::vector<int> groups;          // group index per row (is_group == true)
  int group_count = 0;
};

struct StructureTestResult {
  std::string name;
  bool is_group = false;
  double statistic = 0;     // Pearson r, or F
  double r_squared = 0;     // share of the residual's variance it explains
  double p_raw = 1;         // parametric p-value of this test alone
  double p_adjusted = 1;    // minP permutation-adjusted over all tests (family-wise)
};

// Tests y against every test in `tests`; p_adjusted_j = (1 + #{b : min_k p_k(perm b) <= p_j}) /
// (B + 1), with y permuted across rows B times (deterministic for a seed, independent of the
// number of threads). Results in the order of `tests`.
std::vector<StructureTestResult> minp_permutation_tests(const std::vector<double>& y,
                                                        const std::vector<StructureTest>& tests,
                                                        int permutations, std::uint64_t seed);

}  // namespace pumpsim::stats
