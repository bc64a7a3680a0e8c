#include "support/shipped_problem.hpp"

namespace morphfq::test {

std::string shipped_problem_path(const std::string& file) {
  return std::string(MORPHFQ_SOURCE_DIR) + "/problems/" + file;
}

ShippedProblem::ShippedProblem(const std::string& file)
    : problem(load_problem(shipped_problem_path(file))),
      model(AircraftModel::from_problem(problem)),
      point(make_operating_point(problem.flight_condition)),
      options(design_options_from_problem(problem)) {}

ShippedSchedule::ShippedSchedule(const std::string& file)
    : problem(load_problem(shipped_problem_path(file))),
      model(AircraftModel::from_problem(problem)),
      options([this] {
        ScheduleOptions o = schedule_options_from_problem(problem);
        o.transition.enabled = false;
        return o;
      }()),
      result(synthesize_schedule(model, options)) {}

}  // namespace morphfq::test
