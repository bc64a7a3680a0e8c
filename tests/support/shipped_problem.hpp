#pragma once
// A shipped problem (problems/<file>) loaded as the tests use it: the aircraft, the flight
// condition and the design options, or the schedule options (without the transition) and the
// schedule synthesised from them.
#include <string>

#include "morphfq/control/design.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/schedule/schedule.hpp"

namespace morphfq::test {

/// The path of problems/<file> in the source tree.
std::string shipped_problem_path(const std::string& file);

struct ShippedProblem {
  explicit ShippedProblem(const std::string& file);
  Problem problem;
  AircraftModel model;
  OperatingPoint point;
  DesignOptions options;
};

struct ShippedSchedule {
  explicit ShippedSchedule(const std::string& file);
  Problem problem;
  AircraftModel model;
  ScheduleOptions options;  ///< the problem's, transition.enabled false
  ScheduleResult result;    ///< synthesize_schedule(model, options)
};

}  // namespace morphfq::test
