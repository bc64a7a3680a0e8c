#include "support/default_open_loop.hpp"

#include "morphfq/io/problem.hpp"
#include "morphfq/model/longitudinal_equations.hpp"

namespace morphfq::test {

const OpenLoopResult& default_open_loop() {
  static const OpenLoopResult open = [] {
    const Problem problem = default_problem();
    return evaluate_open_loop(AircraftModel::from_problem(problem),
                              make_operating_point(problem.flight_condition), problem.requirements);
  }();
  return open;
}

}  // namespace morphfq::test
