// The design validation on the default problem: simulated modes against the eigen-analysis,
// the sampled loop against the continuous one, nonlinear against linear, step figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/analysis/command_response.hpp"
#include "morphfq/control/design.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/model/longitudinal_equations.hpp"
#include "morphfq/simulation/validation.hpp"
#include "support/shipped_problem.hpp"

namespace morphfq {
namespace {

class ValidationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    problem_ = new Problem(default_problem());
    open_ = new OpenLoopResult(evaluate_open_loop(AircraftModel::from_problem(*problem_),
                                                  make_operating_point(problem_->flight_condition),
                                                  problem_->requirements));
    ASSERT_TRUE(open_->ok());
  }
  static void TearDownTestSuite() {
    delete open_;
    delete problem_;
  }
  /// Level 1 on the default problem, both closed-loop modes oscillatory.
  static Gains gains() {
    Gains g;
    g.Kp = 0.5;
    g.Ki = 0.1;
    g.Kd = 0.05;
    return g;
  }
  /// The two-degree-of-freedom design of the default problem (settles in about 4 s).
  static Gains two_dof_gains() {
    Gains g;
    g.Kp = 1.6342;
    g.Ki = 12.0;
    g.Kd = 0.3559;
    g.b = 0.5856;
    g.Tf_s = 1.0076;
    return g;
  }
  static Problem* problem_;
  static OpenLoopResult* open_;
};
Problem* ValidationTest::problem_ = nullptr;
OpenLoopResult* ValidationTest::open_ = nullptr;

TEST_F(ValidationTest, TheTestGainsAreALevelOneOscillatoryDesign) {
  const ClosedLoopResult cl =
      evaluate_closed_loop(*open_, problem_->controller, gains(), problem_->requirements);
  EXPECT_EQ(cl.qualities.level, 1);
  EXPECT_TRUE(cl.modes.phugoid.oscillatory);
  EXPECT_TRUE(cl.modes.short_period.oscillatory);
}

// With the test gains theta is still about 6 % short of a 5 deg command after 120 s (the
// slow speed mode): the default problem's tracking requirement fails in the sampled, limited
// loop and in the nonlinear one, and the validation says so.
TEST_F(ValidationTest, ADesignThatNeverReachesTheCommandFails) {
  const ValidationResult v =
      validate_design(*open_, problem_->controller, gains(), validation_options(*problem_));
  ASSERT_TRUE(problem_->requirements.command_response.settling_time_s);
  ASSERT_TRUE(v.step_response.available);
  for (const TrackingCheck* t : {&v.step_response.linear, &v.step_response.nonlinear}) {
    EXPECT_FALSE(t->reaches_command) << t->message;
    EXPECT_FALSE(t->passed);
    EXPECT_GT(t->steady_state_error_pct, 2.0) << t->message;
    EXPECT_NE(t->message.find("never reaches the command"), std::string::npos) << t->message;
  }
  EXPECT_FALSE(v.passed);
  EXPECT_NE(v.message.find("validation FAILED"), std::string::npos);
}

// A design that reaches the command but too slowly fails on the figure it misses.
TEST_F(ValidationTest, ADesignThatSettlesTooSlowlyFailsOnSettlingTime) {
  ValidationOptions o = validation_options(*problem_);
  o.command_response.settling_time_s = 1.0;  // the 2-DOF design settles in about 4 s
  const Gains g = two_dof_gains();
  const ValidationResult v = validate_design(*open_, problem_->controller, g, o);
  EXPECT_TRUE(v.step_response.linear.reaches_command) << v.step_response.linear.message;
  EXPECT_FALSE(v.step_response.linear.passed);
  EXPECT_NE(v.step_response.linear.message.find("settling_time"), std::string::npos)
      << v.step_response.linear.message;
  EXPECT_FALSE(v.passed);
}

// The 2-DOF design at fixed thrust: the 5 deg step is a climb that bleeds speed, and the
// validation says where the linear step leaves the linear model's range (|dV| over 10 % of
// the trim speed). Second method: the continuous closed loop's exact speed response (its sum
// of exponentials) crosses 10 % of V0 for the 5 deg command within a sample of that time.
TEST_F(ValidationTest, TheLinearStepSaysWhereItLeavesTheLinearModelsRange) {
  const Gains g = two_dof_gains();
  const ValidationOptions o = validation_options(*problem_);
  const ValidationResult v = validate_design(*open_, problem_->controller, g, o);
  const LinearValidity& lv = v.step_response.linear_validity;
  ASSERT_FALSE(lv.within);
  EXPECT_EQ(lv.exceeded, "speed");
  EXPECT_GT(lv.first_exceeded_s, v.step_response.linear.theta.settling_time_s);

  const ClosedLoopResult cl =
      evaluate_closed_loop(*open_, problem_->controller, g, problem_->requirements);
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(cl.system.A.rows());
  c(kV) = 1.0;
  std::vector<ExponentialSum> sums;
  ASSERT_TRUE(step_response_sums(cl.system, 0, {c}, {0.0}, sums));
  const ExponentialSum& dv = sums[0];
  const double step = v.step_response.step_rad;
  const double limit = 0.1 * open_->point.speed_m_s;
  const auto excess = [&](double t) {  // |dV(t)| - limit for the step, m/s
    double y = dv.final_value;
    for (int i = 0; i < dv.count; ++i) {
      y += (dv.coefficients[i] * std::exp(dv.poles[i] * t)).real();
    }
    return std::abs(step * y) - limit;
  };
  double lo = 0.0, hi = 120.0;
  ASSERT_LT(excess(lo), 0.0);
  ASSERT_GT(excess(hi), 0.0);
  for (int k = 0; k < 60; ++k) (excess(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
  EXPECT_NEAR(lv.first_exceeded_s, hi, 0.1);  // the sampled loop's samples, 20 ms apart
}

// The modal checks (the tracking checks fail for these gains, see above).
TEST_F(ValidationTest, DefaultDesignPassesTheModalChecksWithStatedTolerances) {
  const ValidationResult v =
      validate_design(*open_, problem_->controller, gains(), validation_options(*problem_));
  EXPECT_TRUE(v.phugoid.passed && v.short_period.passed && v.sampled_loop.passed &&
              v.nonlinear.passed)
      << v.message;
  const ClosedLoopResult cl =
      evaluate_closed_loop(*open_, problem_->controller, gains(), problem_->requirements);
  for (const auto& [validated, eig] : {std::pair{&v.phugoid, &cl.modes.phugoid},
                                       std::pair{&v.short_period, &cl.modes.short_period}}) {
    EXPECT_TRUE(validated->found);
    EXPECT_TRUE(validated->passed);
    // Validation's eigen-analysis is identify_modes on the assembled closed-loop A; the
    // design's is the loop-polynomial analysis (analyze_closed_loop): two methods that must
    // agree to round-off.
    EXPECT_NEAR(validated->zeta_eig, eig->zeta, 1e-10 * eig->zeta);
    EXPECT_NEAR(validated->wn_eig, eig->wn_rad_s, 1e-10 * eig->wn_rad_s);
    EXPECT_NEAR(validated->zeta_sim, eig->zeta, 0.02 * eig->zeta);
    EXPECT_NEAR(validated->wn_sim, eig->wn_rad_s, 0.02 * eig->wn_rad_s);
  }
  EXPECT_NE(v.fit.method.find("pencil"), std::string::npos);
  EXPECT_TRUE(v.nonlinear.passed);
  EXPECT_LT(v.nonlinear.max_deviation, 0.10);
}

// The pass marks decide the verdict: a mode tolerance below the agreement the simulation
// reached fails the mode, one above it passes; likewise for the nonlinear tolerance.
TEST_F(ValidationTest, VerdictsFollowTheTolerances) {
  ValidationOptions o = validation_options(*problem_);
  const ValidationResult reference = validate_design(*open_, problem_->controller, gains(), o);
  // The modal checks pass at the stated tolerances (the test gains miss the tracking
  // requirement, see above: not what this test is about).
  ASSERT_TRUE(reference.short_period.passed && reference.nonlinear.passed) << reference.message;
  const ModeValidation& sp = reference.short_period;
  const double sp_error = std::max(sp.zeta_error, sp.wn_error);
  ASSERT_GT(sp_error, 0.0);

  o.tolerances.mode_relative = 0.5 * sp_error;
  o.tolerances.nonlinear_relative = 0.5 * reference.nonlinear.max_deviation;
  const ValidationResult tight = validate_design(*open_, problem_->controller, gains(), o);
  EXPECT_FALSE(tight.short_period.passed);
  EXPECT_EQ(tight.short_period.tolerance, o.tolerances.mode_relative);
  EXPECT_FALSE(tight.nonlinear.passed);
  EXPECT_FALSE(tight.passed);

  o.tolerances.mode_relative = 2.0 * sp_error;
  o.tolerances.nonlinear_relative = 2.0 * reference.nonlinear.max_deviation;
  const ValidationResult loose = validate_design(*open_, problem_->controller, gains(), o);
  EXPECT_TRUE(loose.short_period.passed);
  EXPECT_TRUE(loose.nonlinear.passed);
}

TEST_F(ValidationTest, FitStartedFromTheEigenvaluesAgrees) {
  ValidationOptions o = validation_options(*problem_);
  o.fit_from_eigenvalues = true;
  const ValidationResult v = validate_design(*open_, problem_->controller, gains(), o);
  EXPECT_TRUE(v.phugoid.passed && v.short_period.passed);
  EXPECT_NE(v.fit.method.find("given"), std::string::npos);
}

TEST_F(ValidationTest, SweepShowsWhereTheLinearVerdictStops) {
  const ValidationResult v =
      validate_design(*open_, problem_->controller, gains(), validation_options(*problem_));
  ASSERT_EQ(v.nonlinear.sweep.size(), 4u);
  for (int i = 0; i < 3; ++i) {  // 1, 2, 5 deg agree
    EXPECT_TRUE(v.nonlinear.sweep[i].agrees) << v.nonlinear.sweep[i].status;
    EXPECT_FALSE(v.nonlinear.sweep[i].diverged);
  }
  // Trim alpha 2.65 deg + 10 deg is beyond the 12 deg validity limit.
  const PerturbationCase& large = v.nonlinear.sweep[3];
  EXPECT_TRUE(large.diverged);
  EXPECT_FALSE(large.agrees);
  EXPECT_NE(large.status.find("beyond_validity"), std::string::npos);
  EXPECT_NEAR(v.nonlinear.agrees_up_to_rad, deg_to_rad(5.0), 1e-12);
  EXPECT_NE(v.nonlinear.message.find("stops holding at 10 deg"), std::string::npos)
      << v.nonlinear.message;
  // The deviation grows with the perturbation (second-order effects).
  EXPECT_GT(v.nonlinear.sweep[2].max_deviation, v.nonlinear.sweep[0].max_deviation);
}

TEST_F(ValidationTest, SampledLoopAtTheDefaultSampleTimeMatchesTheContinuousDesign) {
  const SimulationSetup s = make_simulation_setup(*open_, problem_->controller, gains());
  const SampledLoopComparison c = compare_sampled_loop(s, 0.02, 0.05);
  EXPECT_TRUE(c.stable);
  EXPECT_TRUE(c.passed) << c.message;
  EXPECT_LT(std::abs(c.short_period.zeta_change), 0.05);
  EXPECT_LT(std::abs(c.phugoid.zeta_change), 0.05);
  // As T -> 0 the sampled loop tends to the continuous one.
  const SampledLoopComparison fine = compare_sampled_loop(s, 0.001, 0.05);
  EXPECT_LT(std::abs(fine.short_period.zeta_change), 0.005);
  EXPECT_LT(std::abs(fine.short_period.wn_change), 0.005);
}

TEST_F(ValidationTest, LongSampleTimeReportsTheDampingLoss) {
  // T = 0.1 s is about 1/9 of the short period (wn_sp 6.7 rad/s, period 1.1 s): the ZOH
  // delay of T/2 costs damping, and the comparison says so.
  const SimulationSetup s = make_simulation_setup(*open_, problem_->controller, gains());
  const SampledLoopComparison c = compare_sampled_loop(s, 0.1, 0.05);
  EXPECT_FALSE(c.passed);
  EXPECT_LT(c.short_period.zeta_change, -0.05);
  EXPECT_NE(c.message.find("DEGRADED"), std::string::npos) << c.message;
  // Simulated with the same sample time, the loop's response is the discrete loop's.
  ValidationOptions o = validation_options(*problem_);
  o.simulation.spec.sample_time_s = 0.1;
  o.simulation.spec.integration_step_s = 0.005;
  const ValidationResult v = validate_design(*open_, problem_->controller, gains(), o);
  EXPECT_FALSE(v.passed);
  EXPECT_FALSE(v.sampled_loop.passed);
}

TEST_F(ValidationTest, PitchStepFiguresAreReported) {
  const SimulationSetup s = make_simulation_setup(*open_, problem_->controller, gains());
  const SimulationOptions o = simulation_options(*problem_);
  const StepResponseValidation r = pitch_step_response(s, o);
  ASSERT_TRUE(r.available) << r.note;
  EXPECT_GT(r.theta.rise_time_s, 0.0);
  EXPECT_LT(r.theta.rise_time_s, 10.0);
  EXPECT_GT(r.peak_elevator_rad, 0.0);
  EXPECT_LE(r.peak_elevator_rate_rad_s, o.elevator.rate_limit_rad_s + 1e-12);
  EXPECT_LE(r.peak_abs_elevator_rad, o.elevator.position_limit_rad + 1e-12);
  EXPECT_EQ(r.theta.steady_state_value, o.spec.pitch_step_rad);

  ControllerSpec damper = problem_->controller;
  damper.structure = ControllerStructure::pitch_damper;
  Gains g;
  g.Kq = 0.1;
  const StepResponseValidation none =
      pitch_step_response(make_simulation_setup(*open_, damper, g), o);
  EXPECT_FALSE(none.available);
  EXPECT_NE(none.note.find("pitch_damper"), std::string::npos);
}

// The approach (problems/morphing_approach_c.yaml) trims at throttle 0.062. A 5 deg nose-down
// command steepens the -3 deg path to -8 deg: the auto-throttle runs to idle at once and stays
// there while the speed climbs. The step's throttle-limit share agrees with a count over the
// flown history (the throttle command at -trim throttle, i.e. idle); the nose-up step never
// reaches a limit.
TEST(ValidationThrottle, ANoseDownStepOnTheApproachSitsAtIdle) {
  const test::ShippedProblem approach("morphing_approach_c.yaml");
  const DesignResult d = design_controller(approach.model, approach.point, approach.options);
  ASSERT_TRUE(d.feasible) << d.failed_requirement_text;
  const SimulationSetup setup =
      make_simulation_setup(d.open_loop, approach.options.controller, d.design.gains);
  SimulationOptions o = simulation_options(approach.problem);
  o.spec.pitch_step_rad = deg_to_rad(-5.0);
  const StepResponseValidation down = pitch_step_response(setup, o);
  ASSERT_TRUE(down.available);
  o.spec.scenario = Scenario::pitch_step;
  o.event_time_s = 0.0;
  const SimulationResult flown = simulate_linear(setup, o);
  const double idle = -setup.trim.throttle;
  const auto at_idle = std::count_if(flown.history.throttle.begin(), flown.history.throttle.end(),
                                     [&](double t) { return t <= idle + 1e-12; });
  const double share = static_cast<double>(at_idle) / flown.history.throttle.size();
  EXPECT_GT(down.throttle_saturated_fraction, 0.9);
  EXPECT_NEAR(down.throttle_saturated_fraction, share, 2.0 / flown.history.throttle.size());
  EXPECT_GT(down.linear_validity.max_speed_deviation_m_s, 10.0);  // the speed runs away
  o.spec.pitch_step_rad = deg_to_rad(5.0);
  EXPECT_EQ(pitch_step_response(setup, o).throttle_saturated_fraction, 0.0);
}

}  // namespace
}  // namespace morphfq
