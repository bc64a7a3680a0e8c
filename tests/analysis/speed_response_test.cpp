// The airspeed's exact answer to the commands (analysis/speed_response.hpp): a first-order
// speed loop against its closed forms, and the approach problem's auto-throttle loop against a
// march of the same closed loop by its exact zero-order-hold transition (a second method).
#include "morphfq/analysis/speed_response.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/simulation/discretize.hpp"

namespace morphfq {
namespace {

// dV/dt = -a (V - V_ref) + k theta_ref: V/theta_ref = k / (s + a), V/V_ref = a / (s + a).
StateSpace first_order_speed_loop(double a, double k) {
  StateSpace s;
  s.A = Eigen::MatrixXd::Constant(1, 1, -a);
  s.B.resize(1, 2);
  s.B << k, a;
  s.C = Eigen::MatrixXd::Identity(1, 1);
  s.D = Eigen::MatrixXd::Zero(1, 2);
  return s;
}

TEST(SpeedResponse, FirstOrderSpeedLoopMatchesItsClosedForms) {
  const double a = 0.4, k = -3.0;  // 1/s; m/s per rad of theta_ref over a
  const SpeedResponse r = speed_response(first_order_speed_loop(a, k), 0, true, 2.0);
  ASSERT_TRUE(r.computed);
  // theta step: V rises monotonically to k/a per rad; the largest change is the final one.
  EXPECT_NEAR(r.final_speed_change_m_s_per_deg, deg_to_rad(k / a), 1e-12);
  EXPECT_NEAR(r.peak_speed_change_m_s_per_deg, deg_to_rad(k / a), 1e-12);
  EXPECT_TRUE(std::isinf(r.peak_time_s));
  // V_ref step of a first-order lag: 10-90 % rise ln 9 / a, 2 % settling ln 50 / a, no overshoot.
  ASSERT_TRUE(r.speed_command);
  ASSERT_TRUE(r.speed_step.computed);
  EXPECT_TRUE(r.speed_step.reaches_command);
  EXPECT_NEAR(r.speed_step.final_value, 1.0, 1e-12);
  EXPECT_NEAR(r.speed_step.rise_time_s, std::log(9.0) / a, 1e-9);
  EXPECT_NEAR(r.speed_step.settling_time_s, std::log(50.0) / a, 1e-9);
  EXPECT_NEAR(r.speed_step.overshoot_pct, 0.0, 1e-9);
  // Without a speed reference there is no speed step.
  EXPECT_FALSE(speed_response(first_order_speed_loop(a, k), 0, false).speed_command);
}

TEST(SpeedResponse, AnUnstableLoopHasNoFigures) {
  EXPECT_FALSE(speed_response(first_order_speed_loop(-0.1, 1.0), 0, true).computed);
  EXPECT_FALSE(speed_response(first_order_speed_loop(0.4, 1.0), 3, true).computed);  // no state 3
}

// problems/morphing_approach_c.yaml with its designed gains at lambda = rho = 0: the speed dips
// in a theta_ref step and the auto-throttle brings it back.
TEST(SpeedResponse, AutoThrottleLoopAgreesWithAZeroOrderHoldMarch) {
  const Problem problem =
      load_problem(std::string(MORPHFQ_SOURCE_DIR) + "/problems/morphing_approach_c.yaml");
  const AircraftModel model = AircraftModel::from_problem(problem);
  const OperatingPoint point = make_operating_point(problem.flight_condition);
  const OpenLoopResult open = evaluate_open_loop(model, point, problem.requirements);
  ASSERT_TRUE(open.ok());
  Gains g = problem.controller.gains;
  g.Kp = 1.914;
  g.Ki = 9.894;
  g.Kd = 0.5452;
  g.b = 0.5241;
  g.Tf_s = 0.8138;
  const ClosedLoopResult cl =
      evaluate_closed_loop(open, problem.controller, g, problem.requirements);
  const SpeedResponse& r = cl.speed;
  ASSERT_TRUE(r.computed);
  ASSERT_TRUE(r.speed_command);

  // Second method: x_{k+1} = Ad x_k + Bd u with u the unit theta_ref step, dt 0.01 s, 200 s.
  const double dt = 0.01;
  const ZohMatrices z = zoh_matrices(cl.system.A, cl.system.B.col(0), dt);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(cl.system.A.rows());
  double peak = 0.0, peak_time = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    x = z.Ad * x + z.Bd;
    if (std::abs(x(0)) > std::abs(peak)) {
      peak = x(0);
      peak_time = k * dt;
    }
  }
  const double per_degree = deg_to_rad(1.0);
  EXPECT_LT(r.peak_speed_change_m_s_per_deg, 0.0);  // the climb costs speed
  EXPECT_NEAR(r.peak_speed_change_m_s_per_deg, peak * per_degree,
              1e-4 * std::abs(peak * per_degree));
  EXPECT_NEAR(r.peak_time_s, peak_time, 0.05);
  // The peak is the extremum itself: the state at the reported time by a second method (the
  // exact ZOH of the step over [0, t], i.e. the matrix exponential) has V' = (A x + b)_V = 0,
  // and its V is the reported peak.
  const ZohMatrices at_peak = zoh_matrices(cl.system.A, cl.system.B.col(0), r.peak_time_s);
  const Eigen::VectorXd x_peak = at_peak.Bd;
  const double slope = (cl.system.A * x_peak + cl.system.B.col(0))(0);
  const double slope_scale = (cl.system.A.row(0).cwiseAbs() * x_peak.cwiseAbs())(0) + 1.0;
  EXPECT_NEAR(slope, 0.0, 1e-9 * slope_scale);
  EXPECT_NEAR(x_peak(0) * per_degree, r.peak_speed_change_m_s_per_deg,
              1e-9 * std::abs(r.peak_speed_change_m_s_per_deg));
  // The speed-error integrator trims the error out: V returns to its reference.
  EXPECT_NEAR(r.final_speed_change_m_s_per_deg, 0.0, 1e-9);
  EXPECT_NEAR(x(0) * per_degree, 0.0, 0.02 * std::abs(r.peak_speed_change_m_s_per_deg));

  // The V_ref step by the same march: the 2 % settling time is the last time outside the band.
  const ZohMatrices zv = zoh_matrices(cl.system.A, cl.system.B.col(1), dt);
  x.setZero();
  double last_outside = 0.0, largest = 0.0;
  for (int k = 1; k <= 30000; ++k) {
    x = zv.Ad * x + zv.Bd;
    if (std::abs(x(0) - 1.0) > 0.02) last_outside = k * dt;
    largest = std::max(largest, x(0));
  }
  ASSERT_TRUE(r.speed_step.reaches_command);
  EXPECT_NEAR(r.speed_step.settling_time_s, last_outside, dt);
  EXPECT_NEAR(r.speed_step.overshoot_pct, 100.0 * std::max(0.0, largest - 1.0), 0.01);
}

}  // namespace
}  // namespace morphfq
