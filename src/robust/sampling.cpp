#include "morphfq/robust/sampling.hpp"

#include <cmath>

namespace morphfq {

namespace {
constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

std::uint64_t mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
}  // namespace

SampleStream::SampleStream(std::uint64_t seed, std::uint64_t index)
    : state_(mix(mix(seed + kGolden) ^ (index * kGolden + 0x632be59bd9b4e019ULL))) {}

std::uint64_t SampleStream::next() {
  state_ += kGolden;
  return mix(state_);
}

double SampleStream::uniform01() {
  // (m + 0.5) / 2^53 with m the top 53 bits: never 0 or 1.
  return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
}

double SampleStream::uniform_pm1() { return 2.0 * uniform01() - 1.0; }

double SampleStream::standard_normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Marsaglia's polar method: (u, v) uniform in the unit disc, s = u^2 + v^2; then
  // u f and v f with f = sqrt(-2 ln s / s) are independent N(0, 1) (no sine or cosine).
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

void draw_sample(const UncertaintyModel& model, std::uint64_t seed, std::uint64_t index,
                 double* x) {
  SampleStream stream(seed, index);
  const auto& parameters = model.parameters();
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    x[i] = parameters[i].distribution == Distribution::normal ? stream.standard_normal()
                                                              : stream.uniform_pm1();
  }
}

Eigen::VectorXd draw_sample(const UncertaintyModel& model, std::uint64_t seed,
                            std::uint64_t index) {
  Eigen::VectorXd x(model.dimension());
  draw_sample(model, seed, index, x.data());
  return x;
}

}  // namespace morphfq
