// The shipped approach schedule (problems/morphing_approach_c.yaml: -3 deg path, 40-50 m/s,
// 0-2000 m) with its throttle reserve: morphing buys the drag that keeps the auto-throttle's
// authority, and a verification point that misses a requirement is named by that requirement.
#include <gtest/gtest.h>

#include <string>

#include "morphfq/io/problem.hpp"
#include "morphfq/model/trim.hpp"
#include "morphfq/schedule/schedule.hpp"
#include "support/shipped_problem.hpp"

namespace morphfq {
namespace {

using ApproachSchedule = test::ShippedSchedule;

const ApproachSchedule& approach_schedule() {
  static const ApproachSchedule s("morphing_approach_c.yaml");
  return s;
}

// Every grid design and every verification point trims with at least 5 % of the throttle free
// on each side, checked by a second method: the trim itself at the scheduled shape. Most grid
// points need the drag of a morphed wing to get there (the unmorphed aircraft glides at -3 deg
// near idle from 45 m/s up).
TEST(ApproachSchedule, EveryScheduledPointKeepsTheThrottleReserve) {
  const ApproachSchedule& s = approach_schedule();
  ASSERT_EQ(s.options.design.requirements.throttle_reserve.value_or(0.0), 0.05);
  const ScheduleResult& r = s.result;
  ASSERT_TRUE(r.verification.passed()) << r.summary();
  const auto trim_at = [&](double speed_m_s, double altitude_m, const DesignPoint& d) {
    OperatingPoint point = schedule_operating_point(s.options, speed_m_s, altitude_m);
    point.lambda = d.lambda;
    point.rho = d.rho;
    return trim_aircraft(s.model.at(d.lambda, d.rho), point);
  };
  int morphed = 0, unmorphed_below = 0;
  for (const SchedulePoint& p : r.points) {
    ASSERT_TRUE(p.feasible) << p.speed_m_s << " m/s, " << p.altitude_m << " m";
    const TrimResult t = trim_at(p.speed_m_s, p.altitude_m, p.design);
    ASSERT_TRUE(t.ok());
    EXPECT_GE(t.trim.throttle, 0.05) << p.speed_m_s << " m/s, " << p.altitude_m << " m";
    morphed += p.design.rho > 0.05;
    const TrimResult plain = trim_at(p.speed_m_s, p.altitude_m, DesignPoint{});
    unmorphed_below += !plain.ok() || plain.trim.throttle < 0.05;
  }
  EXPECT_GE(unmorphed_below, 35);  // of 45
  EXPECT_GE(morphed, unmorphed_below);
  for (const VerificationPoint& p : r.verification.points) {
    const TrimResult t = trim_at(p.speed_m_s, p.altitude_m, p.scheduled);
    ASSERT_TRUE(t.ok()) << p.speed_m_s << " m/s, " << p.altitude_m << " m";
    EXPECT_GE(t.trim.throttle, 0.05) << p.speed_m_s << " m/s, " << p.altitude_m << " m";
  }
}

// The schedule designed for a 5 % reserve, verified against 7 % (several grid designs trim at
// 0.052-0.065) and, apart, against a 2 % sampled-loop tolerance: each failing point is named by
// the requirement it misses, with its rule, not by the margin floor.
TEST(ApproachSchedule, AVerificationPointIsNamedByTheRequirementItMisses) {
  const ApproachSchedule& s = approach_schedule();
  const ScheduleResult& r = s.result;
  const auto failures_of = [&](const ScheduleOptions& o, const std::string& name,
                               const std::string& key) {
    const Verification v = verify_schedule(s.model, r.fit, o);
    for (const VerificationPoint& p : v.points) {
      if (p.feasible) continue;
      EXPECT_EQ(p.requirement, name) << p.requirement_text;
      EXPECT_NE(p.requirement_text.find(key), std::string::npos) << p.requirement_text;
    }
    return v.failures;
  };
  ScheduleOptions more_reserve = s.options;
  more_reserve.design.requirements.throttle_reserve = 0.07;
  EXPECT_GT(failures_of(more_reserve, "throttle_reserve", "requirements.throttle_reserve"), 0);
  ScheduleOptions tighter_loop = s.options;
  tighter_loop.design.requirements.sampled_loop_tolerance = 0.02;
  EXPECT_GT(failures_of(tighter_loop, "sampled_loop", "requirements.sampled_loop_tolerance"), 0);
}

}  // namespace
}  // namespace morphfq
