#include "morphfq/robust/clearance_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace morphfq {

namespace {

constexpr int kMaxFractionTerms = 500;
constexpr double kFractionTolerance = 1e-15;
constexpr double kTiny = 1e-300;
constexpr int kBisectionSteps = 200;
constexpr double kInverseTolerance = 1e-13;

// The continued fraction of I_x(a, b) (valid for x < (a + 1)/(a + b + 2)):
// I_x = x^a (1-x)^b / (a B(a, b)) * 1/(1 + d1/(1 + d2/(1 + ...))), with
// d_{2m+1} = -(a+m)(a+b+m) x / ((a+2m)(a+2m+1)), d_{2m} = m(b-m) x / ((a+2m-1)(a+2m)),
// evaluated by the modified Lentz method.
double beta_fraction(double a, double b, double x) {
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxFractionTerms; ++m) {
    const double m2 = 2.0 * m;
    const double even = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + even * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + even / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + odd * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + odd / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1.0) < kFractionTolerance) break;
  }
  return h;
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  // log of x^a (1-x)^b / B(a, b).
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  // Symmetry I_x(a, b) = 1 - I_{1-x}(b, a) where the fraction converges slowly.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}

double inverse_regularized_incomplete_beta(double a, double b, double p) {
  if (p <= 0.0) return 0.0;
  if (p >= 1.0) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < kBisectionSteps && hi - lo > kInverseTolerance; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (regularized_incomplete_beta(a, b, mid) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

BinomialInterval clopper_pearson(int successes, int trials, double confidence) {
  if (trials < 1 || successes < 0 || successes > trials) {
    throw std::invalid_argument("clopper_pearson: need 0 <= successes <= trials, trials >= 1");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("clopper_pearson: confidence must lie in (0, 1)");
  }
  const double k = successes, n = trials, alpha = 1.0 - confidence;
  BinomialInterval r;
  r.confidence = confidence;
  r.estimate = k / n;
  if (successes > 0) {
    r.lower = inverse_regularized_incomplete_beta(k, n - k + 1.0, alpha / 2.0);
    r.one_sided_lower = inverse_regularized_incomplete_beta(k, n - k + 1.0, alpha);
  }
  if (successes < trials) {
    r.upper = inverse_regularized_incomplete_beta(k + 1.0, n - k, 1.0 - alpha / 2.0);
    r.one_sided_upper = inverse_regularized_incomplete_beta(k + 1.0, n - k, 1.0 - alpha);
  }
  return r;
}

int zero_failure_samples(double reliability, double confidence) {
  if (!(reliability > 0.0 && reliability < 1.0) || !(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("zero_failure_samples: reliability and confidence in (0, 1)");
  }
  // Smallest n with reliability^n <= 1 - confidence.
  return static_cast<int>(std::ceil(std::log1p(-confidence) / std::log(reliability) - 1e-12));
}

double percentile(std::vector<double> values, double q) {
  return percentiles(std::move(values), {q}).front();
}

std::vector<double> percentiles(std::vector<double> values, const std::vector<double>& levels) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
               values.end());
  std::vector<double> out(levels.size(), std::numeric_limits<double>::quiet_NaN());
  if (values.empty()) return out;
  // Order statistics by selection, levels in ascending order: after nth_element at `below`
  // everything past it is >= values[below], so the next order statistic is the minimum of
  // the rest and the next selection needs only [below, end).
  std::vector<std::size_t> order(levels.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&levels](std::size_t a, std::size_t b) { return levels[a] < levels[b]; });
  auto first = values.begin();
  for (const std::size_t k : order) {
    const double position =
        std::clamp(levels[k], 0.0, 1.0) * static_cast<double>(values.size() - 1);
    const std::size_t below = static_cast<std::size_t>(std::floor(position));
    const auto at = values.begin() + static_cast<std::ptrdiff_t>(below);
    std::nth_element(first, at, values.end());
    first = at;
    const double low = *at;
    const double high = below + 1 < values.size() ? *std::min_element(at + 1, values.end()) : low;
    const double t = position - static_cast<double>(below);
    // Equal neighbours (an infinite gain margin among them) need no interpolation.
    out[k] = (t == 0.0 || high == low) ? low : low + t * (high - low);
  }
  return out;
}

}  // namespace morphfq
