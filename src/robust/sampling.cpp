#include "morphfq/robust/sampling.hpp"

namespace morphfq {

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
