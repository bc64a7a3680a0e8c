#pragma once
// Reproducible random samples of the uncertainty: sample i depends only on (seed, i), so any
// number of threads draws the same samples.
#include <cstdint>

#include <Eigen/Core>

#include "morphfq/robust/uncertainty.hpp"

namespace morphfq {

/// SplitMix64 (Steele, Lea, Flood 2014) keyed by (seed, index): a counter-based stream
/// whose numbers do not depend on the order in which streams are drawn.
class SampleStream {
 public:
  SampleStream(std::uint64_t seed, std::uint64_t index);
  std::uint64_t next();
  double uniform01();        ///< in (0, 1), 53 random bits
  double uniform_pm1();      ///< in (-1, 1)
  double standard_normal();  ///< Marsaglia polar method (both values used in turn)

 private:
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// The standard coordinates of sample `index` (model.dimension() values into x): N(0, 1)
/// for normal coordinates, U(-1, 1) for uniform ones, drawn in coordinate order.
void draw_sample(const UncertaintyModel& model, std::uint64_t seed, std::uint64_t index, double* x);
Eigen::VectorXd draw_sample(const UncertaintyModel& model, std::uint64_t seed, std::uint64_t index);

}  // namespace morphfq
