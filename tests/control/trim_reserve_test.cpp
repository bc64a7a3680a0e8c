// The trim reserves (control/trim_reserve.hpp). requirements.throttle_reserve: the trim
// throttle must leave a share of its range free on each side; on the shipped approach (-3 deg
// path, 40 m/s) the unmorphed aircraft trims at throttle 0.045, so a reserve of 0.05 makes the
// design morph for drag. requirements.elevator_reserve_deg: the trim elevator must leave travel
// for the commands; without it a search that morphs for drag can trim next to the stop.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/control/design.hpp"
#include "morphfq/control/trim_reserve.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/model/trim.hpp"
#include "morphfq/simulation/validation.hpp"
#include "support/shipped_problem.hpp"

namespace morphfq {
namespace {

using ApproachFixture = test::ShippedProblem;

const ApproachFixture& approach() {
  static const ApproachFixture f("morphing_approach_c.yaml");
  return f;
}

DesignOptions with_reserve(double reserve) {
  DesignOptions o = approach().options;
  o.requirements.throttle_reserve = reserve;
  return o;
}

// The two margins on numbers worked by hand: both ends of the throttle, both signs of the
// elevator, and the clamp.
TEST(TrimReserve, MarginsByHand) {
  const TrimLimits limits;  // throttle [0, 1], elevator +-25 deg
  EXPECT_NEAR(throttle_reserve_margin(0.15, limits, 0.05), (0.15 - 0.05) / 0.05, 1e-12);
  EXPECT_NEAR(throttle_reserve_margin(0.97, limits, 0.05), (0.03 - 0.05) / 0.05, 1e-12);
  EXPECT_NEAR(throttle_reserve_margin(0.5, limits, 0.25), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(throttle_reserve_margin(0.5, limits, 0.01), 10.0);  // 49 clamped
  EXPECT_DOUBLE_EQ(throttle_reserve_margin(std::nan(""), limits, 0.05), -10.0);
  EXPECT_NEAR(elevator_reserve_margin(deg_to_rad(-20.0), limits, deg_to_rad(4.0)), 0.25, 1e-12);
  EXPECT_NEAR(elevator_reserve_margin(deg_to_rad(20.0), limits, deg_to_rad(4.0)), 0.25, 1e-12);
  EXPECT_NEAR(elevator_reserve_margin(deg_to_rad(24.0), limits, deg_to_rad(4.0)), -0.75, 1e-12);
}

// The margin from the trim by hand: the throttle from the force balance along the flight path
// (thrust along the body axis, MODEL.md section 3), T cos(alpha) = D + W sin(gamma), over the
// 2500 N of full throttle, then (min(dt, 1 - dt) - r) / r.
TEST(ThrottleReserve, MarginIsTheFreeThrottleBeyondTheReserveOverTheReserve) {
  const ApproachFixture& f = approach();
  const CandidateEvaluation e = evaluate_candidate(
      f.model, with_reserve(0.05), f.point, DesignPoint{0.0, 0.0, f.options.controller.gains});
  ASSERT_TRUE(e.trimmed);
  const TrimResult trim = trim_aircraft(f.model.at(0.0, 0.0), f.point);
  ASSERT_TRUE(trim.ok());
  const double weight_N = f.problem.aircraft.mass_kg * kGravity_m_s2;
  const double thrust_N =
      (trim.trim.drag_N + weight_N * std::sin(deg_to_rad(-3.0))) / std::cos(trim.trim.alpha_rad);
  const double throttle = thrust_N / 2500.0;
  EXPECT_NEAR(e.throttle, throttle, 1e-6);
  ASSERT_LT(throttle, 0.05);  // near idle on the -3 deg path: the reserve is not met
  EXPECT_NEAR(e.throttle_margin, (throttle - 0.05) / 0.05, 1e-4);
  EXPECT_FALSE(e.throttle_met);
  EXPECT_FALSE(e.feasible);
  EXPECT_LE(e.margin, e.throttle_margin);

  // A smaller reserve is met; near 0.5 the nearer end is still idle: (dt - r) / r.
  const CandidateEvaluation small =
      evaluate_candidate(f.model, with_reserve(0.02), f.point, e.point);
  EXPECT_NEAR(small.throttle_margin, (throttle - 0.02) / 0.02, 1e-4);
  EXPECT_TRUE(small.throttle_met);
  const CandidateEvaluation large =
      evaluate_candidate(f.model, with_reserve(0.49), f.point, e.point);
  EXPECT_NEAR(large.throttle_margin, (throttle - 0.49) / 0.49, 1e-5);

  // Without the requirement nothing is judged.
  DesignOptions none = f.options;
  none.requirements.throttle_reserve.reset();
  const CandidateEvaluation free = evaluate_candidate(f.model, none, f.point, e.point);
  EXPECT_DOUBLE_EQ(free.throttle_margin, 10.0);
  EXPECT_TRUE(free.throttle_met);
}

// The shipped approach keeps 0.05: its design adds drag by morphing (rho > 0) until the trim
// throttle clears the reserve, and the unmorphed aircraft cannot, whatever its gains.
TEST(ThrottleReserve, TheApproachDesignMorphsForTheDragTheReserveNeeds) {
  const ApproachFixture& f = approach();
  ASSERT_EQ(f.options.requirements.throttle_reserve.value_or(0.0), 0.05);
  const DesignResult r = design_controller(f.model, f.point, f.options);
  ASSERT_TRUE(r.feasible) << r.failed_requirement_text;
  EXPECT_GE(r.open_loop.trim.trim.throttle, 0.05);
  EXPECT_GT(r.design.rho, 0.05);
  // The drag the reserve asks for: with thrust T >= 0.05 T_max along the body axis,
  // D = T cos(alpha) - W sin(gamma) >= 0.05 T_max cos(alpha) + W sin(3 deg).
  const double weight_N = f.problem.aircraft.mass_kg * kGravity_m_s2;
  const Trim& t = r.open_loop.trim.trim;
  EXPECT_GE(t.drag_N,
            0.05 * 2500.0 * std::cos(t.alpha_rad) + weight_N * std::sin(deg_to_rad(3.0)) - 1e-6);

  DesignOptions unmorphed = f.options;
  unmorphed.fix_morphing = true;
  OperatingPoint at_zero = f.point;
  at_zero.lambda = at_zero.rho = 0.0;
  const DesignResult fixed = design_controller(f.model, at_zero, unmorphed);
  EXPECT_FALSE(fixed.feasible);
  EXPECT_EQ(fixed.failed_requirement, "throttle_reserve") << fixed.failed_requirement_text;
  EXPECT_NE(fixed.failed_requirement_text.find("requirements.throttle_reserve"), std::string::npos);
}

// More reserve than any shape's drag can buy: the most drag morphing gives at 40 m/s with the
// elevator's 7 deg kept (rho ~0.4-0.5) trims near throttle 0.10-0.11, below 0.2. No design: the
// best compromise misses the reserve, and CAP and the elevator reserve by as much (the max-min
// search balances them), and the failure names the first of them in the check order (Level 1
// first).
TEST(ThrottleReserve, AReserveNoShapeCanHoldLeavesNoDesign) {
  const ApproachFixture& f = approach();
  DesignOptions o = with_reserve(0.2);
  o.max_evaluations = 1000;
  const DesignResult r = design_controller(f.model, f.point, o);
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.evaluation.throttle_met);
  EXPECT_LT(r.open_loop.trim.trim.throttle, 0.15);
  EXPECT_GT(r.design.rho, 0.4);
  EXPECT_LE(r.margin, r.evaluation.throttle_margin + 1e-12);
  EXPECT_FALSE(r.failed_requirement.empty());
}

// The elevator's margin by hand from the trim: (25 deg - |de| - r) / r.
TEST(ElevatorReserve, MarginIsTheTravelLeftBeyondTheReserveOverTheReserve) {
  const ApproachFixture& f = approach();
  ASSERT_EQ(f.options.requirements.elevator_reserve_rad.value_or(0.0), deg_to_rad(7.0));
  const DesignPoint unmorphed{0.0, 0.0, f.options.controller.gains};
  const CandidateEvaluation e = evaluate_candidate(f.model, f.options, f.point, unmorphed);
  const TrimResult trim = trim_aircraft(f.model.at(0.0, 0.0), f.point);
  ASSERT_TRUE(trim.ok());
  const double left_deg = 25.0 - std::abs(rad_to_deg(trim.trim.elevator_rad));
  ASSERT_LT(trim.trim.elevator_rad, 0.0);  // nose-up trim at 40 m/s
  EXPECT_NEAR(e.elevator_margin, (left_deg - 7.0) / 7.0, 1e-9);
  EXPECT_TRUE(e.elevator_met);
  DesignOptions most = f.options;
  const double more_deg = left_deg + 1.0;  // a degree more than the trim leaves
  most.requirements.elevator_reserve_rad = deg_to_rad(more_deg);
  const CandidateEvaluation short_of = evaluate_candidate(f.model, most, f.point, unmorphed);
  EXPECT_NEAR(short_of.elevator_margin, (left_deg - more_deg) / more_deg, 1e-9);
  EXPECT_FALSE(short_of.elevator_met);
  EXPECT_FALSE(short_of.feasible);
}

// GN_ISRES on the approach without the elevator reserve morphs for drag until the trim needs
// -23 deg of the 25: the validation's 5 deg step then rides the stop and fails. With the
// reserve the same search keeps 7 deg, and the validation (the sampled, limited loop flown in
// time, a second judge) passes.
TEST(ElevatorReserve, KeepsTheValidationStepOffTheElevatorStop) {
  const ApproachFixture& f = approach();
  DesignOptions o = f.options;
  o.algorithm = "GN_ISRES";
  const ValidationOptions checks = validation_options(f.problem);
  DesignOptions without = o;
  without.requirements.elevator_reserve_rad.reset();
  const DesignResult near_stop = design_controller(f.model, f.point, without);
  ASSERT_TRUE(near_stop.feasible) << near_stop.failed_requirement_text;
  EXPECT_GT(std::abs(rad_to_deg(near_stop.open_loop.trim.trim.elevator_rad)), 18.0);
  EXPECT_FALSE(
      validate_design(near_stop.open_loop, o.controller, near_stop.design.gains, checks).passed);

  const DesignResult kept = design_controller(f.model, f.point, o);
  ASSERT_TRUE(kept.feasible) << kept.failed_requirement_text;
  EXPECT_LE(std::abs(rad_to_deg(kept.open_loop.trim.trim.elevator_rad)), 18.0);
  EXPECT_TRUE(validate_design(kept.open_loop, o.controller, kept.design.gains, checks).passed);
}

TEST(ElevatorReserve, AReserveOutsideZeroToSixtyDegIsBadInputNamingTheField) {
  for (const double reserve_deg : {0.0, 60.0, -1.0, std::nan("")}) {
    DesignOptions o = approach().options;
    o.requirements.elevator_reserve_rad = deg_to_rad(reserve_deg);
    try {
      validate(o);
      ADD_FAILURE() << "accepted " << reserve_deg;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("requirements.elevator_reserve_deg"), std::string::npos)
          << e.what();
    }
  }
}

TEST(ThrottleReserve, AReserveOutsideZeroToOneHalfIsBadInputNamingTheField) {
  for (const double reserve : {0.0, 0.5, -0.1, std::nan("")}) {
    try {
      validate(with_reserve(reserve));
      ADD_FAILURE() << "accepted " << reserve;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("requirements.throttle_reserve"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace morphfq
