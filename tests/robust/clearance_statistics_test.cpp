// The exact binomial statistics of a clearance campaign against closed forms and textbook
// values.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <vector>

#include "morphfq/robust/clearance_statistics.hpp"

namespace morphfq {
namespace {

// I_x(a, b) for integers a, b as the binomial tail sum_{j=a}^{a+b-1} C(n, j) x^j (1-x)^(n-j),
// n = a + b - 1: a second method for the continued fraction.
double binomial_tail(int a, int b, double x) {
  const int n = a + b - 1;
  double sum = 0.0;
  for (int j = a; j <= n; ++j) {
    const double log_choose =
        std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0);
    sum += std::exp(log_choose + j * std::log(x) + (n - j) * std::log1p(-x));
  }
  return sum;
}

TEST(IncompleteBeta, MatchesTheBinomialTailForIntegerArguments) {
  for (const auto& [a, b] :
       std::vector<std::pair<int, int>>{{1, 1}, {2, 3}, {5, 5}, {1, 299}, {40, 7}}) {
    for (const double x : {0.01, 0.2, 0.5, 0.77, 0.99}) {
      EXPECT_NEAR(regularized_incomplete_beta(a, b, x), binomial_tail(a, b, x), 1e-12)
          << "a " << a << " b " << b << " x " << x;
    }
  }
}

TEST(IncompleteBeta, ClosedFormsAndSymmetry) {
  EXPECT_NEAR(regularized_incomplete_beta(3.5, 1.0, 0.4), std::pow(0.4, 3.5), 1e-13);
  EXPECT_NEAR(regularized_incomplete_beta(1.0, 2.5, 0.4), 1.0 - std::pow(0.6, 2.5), 1e-13);
  EXPECT_NEAR(regularized_incomplete_beta(7.3, 7.3, 0.5), 0.5, 1e-13);
  EXPECT_DOUBLE_EQ(regularized_incomplete_beta(2.0, 3.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(regularized_incomplete_beta(2.0, 3.0, 1.0), 1.0);
}

TEST(IncompleteBeta, InverseRecoversTheArgument) {
  // Where I_x(4, 12) is not flat (its mass lies around the mean 0.25) the argument comes back;
  // everywhere the probability does.
  for (const double x : {1e-3, 0.03, 0.25, 0.5, 0.7}) {
    const double p = regularized_incomplete_beta(4.0, 12.0, x);
    EXPECT_NEAR(inverse_regularized_incomplete_beta(4.0, 12.0, p), x, 1e-10) << x;
  }
  for (const double p : {1e-9, 0.025, 0.5, 0.975, 1.0 - 1e-9}) {
    const double x = inverse_regularized_incomplete_beta(4.0, 12.0, p);
    EXPECT_NEAR(regularized_incomplete_beta(4.0, 12.0, x), p, 1e-12) << p;
  }
}

TEST(ClopperPearson, NoFailureIn299SamplesShows99PercentAt95PercentConfidence) {
  // All 299 pass: the one-sided 95 % lower bound of the pass probability is 0.05^(1/299).
  const BinomialInterval r = clopper_pearson(299, 299, 0.95);
  EXPECT_NEAR(r.one_sided_lower, std::pow(0.05, 1.0 / 299.0), 1e-10);
  EXPECT_GT(r.one_sided_lower, 0.99);
  EXPECT_NEAR(r.lower, std::pow(0.025, 1.0 / 299.0), 1e-10);
  EXPECT_DOUBLE_EQ(r.upper, 1.0);
  // Zero successes in 299: the failure-side mirror, upper bound near 0.01.
  const BinomialInterval none = clopper_pearson(0, 299, 0.95);
  EXPECT_NEAR(none.one_sided_upper, 1.0 - std::pow(0.05, 1.0 / 299.0), 1e-10);
  EXPECT_NEAR(none.one_sided_upper, 0.01, 3e-4);
  EXPECT_DOUBLE_EQ(none.lower, 0.0);
}

TEST(ClopperPearson, FiveOfTenMatchesTheTextbookInterval) {
  // R binom.test(5, 10): 95 % CI 0.1870860 to 0.8129140.
  const BinomialInterval r = clopper_pearson(5, 10, 0.95);
  EXPECT_NEAR(r.lower, 0.1870860, 1e-6);
  EXPECT_NEAR(r.upper, 0.8129140, 1e-6);
  EXPECT_DOUBLE_EQ(r.estimate, 0.5);
}

TEST(ClopperPearson, RejectsImpossibleCounts) {
  EXPECT_THROW(clopper_pearson(3, 2), std::invalid_argument);
  EXPECT_THROW(clopper_pearson(0, 0), std::invalid_argument);
  EXPECT_THROW(clopper_pearson(1, 2, 1.0), std::invalid_argument);
}

TEST(ZeroFailureSamples, SmallestSampleWhoseAllPassShowsTheReliability) {
  EXPECT_EQ(zero_failure_samples(0.99, 0.95), 299);  // 0.99^299 = 0.0496 <= 0.05 < 0.99^298
  EXPECT_EQ(zero_failure_samples(0.90, 0.95), 29);   // 0.9^29 = 0.047, 0.9^28 = 0.052
  EXPECT_EQ(zero_failure_samples(0.999, 0.90), 2302);
}

TEST(Percentile, InterpolatesBetweenOrderStatisticsLikeNumpy) {
  const std::vector<double> v = {4.0, 1.0, NAN, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(percentile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(percentile(v, 0.25), 1.75);
  EXPECT_TRUE(std::isnan(percentile({NAN}, 0.5)));
  const double inf = INFINITY;
  EXPECT_EQ(percentile({1.0, inf, inf}, 0.75), inf);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0, inf}, 0.25), 1.5);
}

// Several levels in one call, given out of order, on shuffled data with ties: each equals
// the interpolation between neighbours of the fully sorted values (numpy's 'linear').
TEST(Percentile, SeveralLevelsInAnyOrderMatchTheSortedInterpolation) {
  std::vector<double> v;
  for (int i = 0; i < 1000; ++i) v.push_back(static_cast<double>((i * 7919) % 613) / 10.0);
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const std::vector<double> levels = {0.99, 0.01, 0.5, 0.05, 0.95, 0.5};
  const std::vector<double> got = percentiles(v, levels);
  ASSERT_EQ(got.size(), levels.size());
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const double position = levels[k] * 999.0;
    const auto below = static_cast<std::size_t>(std::floor(position));
    const double t = position - static_cast<double>(below);
    const double expected = sorted[below] + t * (sorted[below + 1] - sorted[below]);
    EXPECT_DOUBLE_EQ(got[k], expected) << "level " << levels[k];
  }
}

}  // namespace
}  // namespace morphfq
