#pragma once
// Reproducible random samples of the uncertainty: sample i depends only on (seed, i), so any
// number of threads draws the same samples.
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "morphfq/robust/uncertainty.hpp"

namespace morphfq {

/// SplitMix64 (Steele, Lea, Flood 2014) keyed by (seed, index): a counter-based stream
/// whose numbers do not depend on the order in which streams are drawn.
/// Defined here, inline: draw_sample calls these about 100 times a sample.
class SampleStream {
 public:
  SampleStream(std::uint64_t seed, std::uint64_t index)
      : state_(mix(mix(seed + kGolden) ^ (index * kGolden + 0x632be59bd9b4e019ULL))) {}
  std::uint64_t next() {
    state_ += kGolden;
    return mix(state_);
  }
  /// In (0, 1), 53 random bits: (m + 0.5) / 2^53 with m the top 53 bits, never 0 or 1.
  double uniform01() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }
  double uniform_pm1() { return 2.0 * uniform01() - 1.0; }  ///< in (-1, 1)
  /// N(0, 1) by Marsaglia's polar method, both values used in turn: (u, v) uniform in the
  /// unit disc, s = u^2 + v^2; then u f and v f with f = sqrt(-2 ln s / s) are independent
  /// N(0, 1) (no sine or cosine).
  double standard_normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = uniform_pm1();
      v = uniform_pm1();
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }

 private:
  static constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;
  /// SplitMix64's output function.
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// The standard coordinates of sample `index` (model.dimension() values into x): N(0, 1)
/// for normal coordinates, U(-1, 1) for uniform ones, drawn in coordinate order.
void draw_sample(const UncertaintyModel& model, std::uint64_t seed, std::uint64_t index, double* x);
Eigen::VectorXd draw_sample(const UncertaintyModel& model, std::uint64_t seed, std::uint64_t index);

}  // namespace morphfq
