// The elevator actuator (first-order lag, rate limit, travel) against its closed-form path, and
// the actuated RK4 sub-step against the exact solution of a linear first-order aircraft.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

#include "morphfq/simulation/actuator.hpp"

namespace morphfq {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Actuator, FreeLagFollowsTheExponentialAndItsMean) {
  // tau = 0.05 s, no limits, 0 -> 0.1 rad over h = 0.02 s:
  //   de(h) = 0.1 (1 - e^-0.4) = 0.0329680,  mean = 0.1 (1 - (tau/h)(1 - e^-0.4)) = 0.0175800,
  //   peak rate at the start = 0.1 / 0.05 = 2 rad/s.
  const ActuatorStep a = actuator_step({0.05, kInf, -kInf, kInf}, 0.0, 0.1, 0.02);
  EXPECT_NEAR(a.end, 0.0329680, 1e-7);
  EXPECT_NEAR(a.mean, 0.0175800, 1e-7);
  EXPECT_DOUBLE_EQ(a.peak_rate, 2.0);
  EXPECT_FALSE(a.rate_limited);
  EXPECT_FALSE(a.position_limited);
}

TEST(Actuator, RateLimitRampsThenJoinsTheExponential) {
  // tau = 0.05 s, r = 1 rad/s, 0 -> 0.1 rad: the lag asks 2 rad/s, so the actuator ramps at
  // 1 rad/s until cmd - de = r tau = 0.05, i.e. for 0.05 s. Over h = 0.02 s it only ramps:
  // end 0.02, mean 0.01. Over h = 0.1 s: ramp to 0.05 at 0.05 s, then 0.1 - 0.05 e^-1.
  const ElevatorActuator limited{0.05, 1.0, -kInf, kInf};
  const ActuatorStep ramp = actuator_step(limited, 0.0, 0.1, 0.02);
  EXPECT_TRUE(ramp.rate_limited);
  EXPECT_NEAR(ramp.end, 0.02, 1e-15);
  EXPECT_NEAR(ramp.mean, 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(ramp.peak_rate, 1.0);
  const ActuatorStep joined = actuator_step(limited, 0.0, 0.1, 0.1);
  EXPECT_NEAR(joined.end, 0.1 - 0.05 * std::exp(-1.0), 1e-15);
  // Mean: (ramp area 0.5 * 0.05 * 0.05 + the lag's 0.1 * 0.05 - 0.05 * 0.05 (1 - e^-1)) / 0.1.
  EXPECT_NEAR(joined.mean, (0.00125 + 0.005 - 0.0025 * (1.0 - std::exp(-1.0))) / 0.1, 1e-15);
}

TEST(Actuator, WithoutLagItReachesTheCommandAtTheRateLimit) {
  // tau = 0, r = 2 rad/s, 0 -> 0.01 rad over h = 0.02 s: reached after 0.005 s;
  // mean = (0.005 * 0.005 + 0.01 * 0.015) / 0.02 = 0.00875.
  const ActuatorStep a = actuator_step({0.0, 2.0, -kInf, kInf}, 0.0, 0.01, 0.02);
  EXPECT_NEAR(a.end, 0.01, 1e-15);
  EXPECT_NEAR(a.mean, 0.00875, 1e-15);
  EXPECT_FALSE(a.rate_limited);
  // Without a rate limit the command is reached at once.
  const ActuatorStep instant = actuator_step({0.0, kInf, -kInf, kInf}, 0.0, 0.01, 0.02);
  EXPECT_EQ(instant.end, 0.01);
  EXPECT_EQ(instant.mean, 0.01);
}

TEST(Actuator, TravelClampsEndAndMean) {
  // No lag, no rate limit, command 0.5 rad beyond the travel [-0.3, 0.3].
  const ActuatorStep a = actuator_step({0.0, kInf, -0.3, 0.3}, 0.0, 0.5, 0.02);
  EXPECT_TRUE(a.position_limited);
  EXPECT_EQ(a.end, 0.3);
  EXPECT_EQ(a.mean, 0.3);
}

// x' = -x + de (a first-order "aircraft" in the first state, the others at rest).
std::array<double, 4> first_order(const std::array<double, 4>& x, double elevator, double) {
  return {-x[0] + elevator, 0.0, 0.0, 0.0};
}

TEST(Actuator, FreeStepIntegratesAircraftAndLagTogether) {
  // tau = 0.5 s, x(0) = 0, de(0) = 0, cmd = 1, h = 0.02 s: de = 1 - e^(-2t) and
  // x = 1 - 2 e^-t + e^-2t (x' = -x + de solved by hand); RK4's local error, O(h^5), is
  // below 1e-9 here (2.6e-6 at h = 0.1 s).
  const ElevatorActuator actuator{0.5, kInf, -kInf, kInf};
  const double h = 0.02;
  const ActuatorStep path = actuator_step(actuator, 0.0, 1.0, h);
  const ActuatedState next =
      actuated_rk4_step(first_order, {0.0, 0.0, 0.0, 0.0}, 0.0, 1.0, path, 0.5, 0.0, h);
  EXPECT_NEAR(next.elevator, 1.0 - std::exp(-2.0 * h), 1e-9);
  EXPECT_NEAR(next.x[0], 1.0 - 2.0 * std::exp(-h) + std::exp(-2.0 * h), 1e-9);
}

TEST(Actuator, LimitedStepFliesTheAircraftOnTheMeanPosition) {
  // Rate-limited: the aircraft sees the path's mean 0.01 held; x' = -x + 0.01 from 0 gives
  // x(h) = 0.01 (1 - e^-h); the elevator ends at the path's end.
  const ElevatorActuator actuator{0.05, 1.0, -kInf, kInf};
  const double h = 0.02;
  const ActuatorStep path = actuator_step(actuator, 0.0, 0.1, h);
  ASSERT_TRUE(path.rate_limited);
  const ActuatedState next =
      actuated_rk4_step(first_order, {0.0, 0.0, 0.0, 0.0}, 0.0, 0.1, path, 0.05, 0.0, h);
  EXPECT_NEAR(next.x[0], 0.01 * (1.0 - std::exp(-h)), 1e-12);
  EXPECT_EQ(next.elevator, path.end);
}

}  // namespace
}  // namespace morphfq
