// What morphing buys: trim performance checked against the force balance, the saving at a
// condition where a morphed shape has less drag, and the envelope summary by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "morphfq/control/design.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/model/trim.hpp"
#include "morphfq/model/trim_performance.hpp"
#include "morphfq/schedule/morphing_benefit.hpp"
#include "morphfq/schedule/schedule.hpp"
#include "morphfq/schedule/schedule_benefit.hpp"

namespace morphfq {
namespace {

struct SlowFlight {
  Problem problem = [] {
    Problem p = default_problem();
    p.flight_condition.speed_m_s = 40.0;
    p.flight_condition.altitude_m = 0.0;
    return p;
  }();
  AircraftModel model = AircraftModel::from_problem(problem);
  OperatingPoint point = make_operating_point(problem.flight_condition);
};

TEST(TrimPerformance, DragIsTheThrustComponentAlongTheFlightPathInLevelFlight) {
  const SlowFlight f;
  ASSERT_EQ(f.problem.propulsion.thrust_angle_rad, 0.0);
  const TrimPerformance p = trim_performance(f.model, f.point, 0.6, 0.0);
  ASSERT_TRUE(p.trimmed) << p.message;
  OperatingPoint at = f.point;
  at.lambda = 0.6;
  const TrimResult t = trim_aircraft(f.model.at(0.6, 0.0), at);
  // Level flight, thrust along the body axis: T cos(alpha) = D and L + T sin(alpha) = W.
  const double W = f.problem.aircraft.mass_kg * kGravity_m_s2;
  EXPECT_NEAR(t.trim.thrust_N * std::cos(t.trim.alpha_rad), p.drag_N, 1e-6 * p.drag_N);
  EXPECT_NEAR(t.trim.lift_N + t.trim.thrust_N * std::sin(t.trim.alpha_rad), W, 1e-6 * W);
  EXPECT_NEAR(p.lift_to_drag, t.trim.lift_N / t.trim.drag_N, 1e-9 * p.lift_to_drag);
  // Fixed thrust: the power at the thrust line, D V.
  EXPECT_NEAR(p.power_required_W, p.drag_N * 40.0, 1e-9 * p.power_required_W);
}

TEST(TrimPerformance, ConstantPowerCountsThePropellerEfficiency) {
  PropulsionSpec propeller;
  propeller.kind = PropulsionKind::constant_power;
  propeller.efficiency = 0.8;
  EXPECT_DOUBLE_EQ(propulsive_efficiency(propeller), 0.8);
  EXPECT_DOUBLE_EQ(propulsive_efficiency(PropulsionSpec{}), 1.0);
}

TEST(MorphingBenefit, SavingIsTheDragDifferenceOverTheUnmorphedDrag) {
  const SlowFlight f;
  const DesignOptions options = design_options_from_problem(f.problem);
  const MorphingBenefit b = morphing_benefit(f.model, f.point, 0.75, 0.0, options);
  ASSERT_TRUE(b.comparable);
  const TrimPerformance morphed = trim_performance(f.model, f.point, 0.75, 0.0);
  const TrimPerformance unmorphed = trim_performance(f.model, f.point, 0.0, 0.0);
  EXPECT_NEAR(b.drag_saving_pct, 100.0 * (1.0 - morphed.drag_N / unmorphed.drag_N), 1e-9);
  // At one speed the power saving equals the drag saving (P = D V / eta).
  EXPECT_NEAR(b.power_saving_pct, b.drag_saving_pct, 1e-9);
  // At 40 m/s the span-morphed wing flies with less drag and a better L/D.
  EXPECT_GT(b.drag_saving_pct, 1.0);
  EXPECT_GT(b.lift_to_drag_gain_pct, 1.0);
  // The unmorphed aircraft gets its own gain design: Level 1 here.
  EXPECT_TRUE(b.unmorphed_level1);
  EXPECT_GE(b.unmorphed_margin, 0.0);
}

// The warm start (schedule_benefit's cheap path) changes the cost, not the answer: from gains
// that are not Level 1 at lambda = rho = 0 (no feedback: the open-loop phugoid damping is below
// 0.04) a 1-evaluation local search cannot succeed, so the full design runs and gives the same
// verdict as without a warm start; the savings depend on the trims alone.
TEST(MorphingBenefit, WarmStartThatFailsFallsBackToTheFullDesign) {
  const SlowFlight f;
  const DesignOptions options = design_options_from_problem(f.problem);
  OperatingPoint unmorphed = f.point;
  unmorphed.lambda = unmorphed.rho = 0.0;
  const CandidateEvaluation none =
      evaluate_candidate(f.model, options, unmorphed, DesignPoint{0.0, 0.0, Gains{}});
  ASSERT_TRUE(none.trimmed);
  ASSERT_FALSE(none.level1 && none.stable && none.loop_margins_met);
  const MorphingBenefit full = morphing_benefit(f.model, f.point, 0.75, 0.0, options);
  const MorphingBenefit warm =
      morphing_benefit(f.model, f.point, 0.75, 0.0, options, UnmorphedWarmStart{Gains{}, 1});
  EXPECT_TRUE(full.unmorphed_level1);
  EXPECT_EQ(warm.unmorphed_level1, full.unmorphed_level1);
  EXPECT_DOUBLE_EQ(warm.drag_saving_pct, full.drag_saving_pct);
  EXPECT_DOUBLE_EQ(warm.power_saving_pct, full.power_saving_pct);
}

TEST(MorphingBenefit, EnvelopeSummaryAveragesComparablePointsOnly) {
  std::vector<MorphingBenefit> points(3);
  points[0].comparable = true;
  points[0].drag_saving_pct = 4.0;
  points[0].power_saving_pct = 4.0;
  points[1].comparable = true;
  points[1].drag_saving_pct = 10.0;
  points[1].power_saving_pct = 10.0;
  points[2].comparable = false;  // does not trim: not counted
  points[2].drag_saving_pct = 99.0;
  const EnvelopeBenefit e = summarise_benefit(points);
  EXPECT_EQ(e.comparable_points, 2);
  EXPECT_DOUBLE_EQ(e.mean_drag_saving_pct, 7.0);
  EXPECT_DOUBLE_EQ(e.max_drag_saving_pct, 10.0);
  EXPECT_TRUE(e.morphing_helps);

  std::vector<MorphingBenefit> flat(2);
  for (MorphingBenefit& b : flat) b.comparable = true;  // lambda = rho = 0 optimal: no saving
  const EnvelopeBenefit none = summarise_benefit(flat);
  EXPECT_FALSE(none.morphing_helps);
  EXPECT_NE(none.note.find("does not pay"), std::string::npos) << none.note;

  // Saving 0.3 % at one point, costing 0.32 % at the other: a cost of 0.01 % on average, not
  // a saving of "-0.0 %".
  std::vector<MorphingBenefit> mixed(2);
  for (MorphingBenefit& b : mixed) b.comparable = true;
  mixed[0].drag_saving_pct = mixed[0].power_saving_pct = 0.3;
  mixed[1].drag_saving_pct = mixed[1].power_saving_pct = -0.32;
  const EnvelopeBenefit cost = summarise_benefit(mixed);
  EXPECT_TRUE(cost.morphing_helps);
  EXPECT_NE(cost.note.find("costs 0.01 % drag on average (saves at most 0.30 %"),
            std::string::npos)
      << cost.note;
}

// Morphing as the airbrake of a steep approach: the scheduled shape costs drag everywhere, and
// at two of three points only the morphed aircraft meets the requirements (one where the
// unmorphed one misses them, one where it does not trim at all). The summary says both, and
// does not call lambda = rho = 0 optimal.
TEST(MorphingBenefit, EnvelopeSummaryCountsThePointsOnlyTheMorphedAircraftMeets) {
  std::vector<MorphingBenefit> points(3);
  for (MorphingBenefit& b : points) b.morphed_level1 = true;
  points[0].comparable = true;  // the unmorphed meets them too, with less drag
  points[0].unmorphed_level1 = true;
  points[0].drag_saving_pct = points[0].power_saving_pct = -2.0;
  points[1].comparable = true;  // it trims, but misses a requirement
  points[1].drag_saving_pct = points[1].power_saving_pct = -10.0;
  points[2].comparable = false;  // it does not trim
  const EnvelopeBenefit e = summarise_benefit(points);
  EXPECT_EQ(e.enabling_points, 2);
  EXPECT_FALSE(e.morphing_helps);
  EXPECT_DOUBLE_EQ(e.mean_drag_saving_pct, -6.0);
  EXPECT_EQ(e.enabling_note.rfind("morphing is what meets every requirement at 2 of 3 points", 0),
            0u)
      << e.enabling_note;
  EXPECT_TRUE(summarise_benefit(std::vector<MorphingBenefit>(2)).enabling_note.empty());
  EXPECT_NE(e.note.find("costs 6.00 % drag and 6.00 % power on average over 2 points"),
            std::string::npos)
      << e.note;
  EXPECT_EQ(e.note.find("optimal"), std::string::npos) << e.note;
}

// Over a small envelope: one benefit per grid and verification point, each the saving of the
// scheduled shape recomputed here from two independent trims.
TEST(ScheduleBenefit, EveryPointComparesTheScheduledShapeWithTheUnmorphedOne) {
  const Problem problem = default_problem();
  const AircraftModel model = AircraftModel::from_problem(problem);
  ScheduleOptions options = schedule_options_from_problem(problem);
  options.envelope.speed_points = 3;
  options.envelope.altitude_points = 2;
  options.transition.enabled = false;
  const ScheduleResult result = synthesize_schedule(model, options);
  ScheduleBenefitOptions bo;
  bo.unmorphed_design_evaluations = 300;
  const ScheduleBenefit b = schedule_benefit(model, options, result, bo);
  ASSERT_EQ(b.grid.points.size(), result.points.size());
  ASSERT_EQ(b.verification.points.size(), result.verification.points.size());
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const SchedulePoint& p = result.points[i];
    const MorphingBenefit& m = b.grid.points[i];
    EXPECT_DOUBLE_EQ(m.morphed.lambda, p.design.lambda);
    EXPECT_DOUBLE_EQ(m.morphed.rho, p.design.rho);
    OperatingPoint at;
    at.speed_m_s = p.speed_m_s;
    at.altitude_m = p.altitude_m;
    at.density_kg_m3 = p.density_kg_m3;
    const TrimPerformance morphed = trim_performance(model, at, p.design.lambda, p.design.rho);
    const TrimPerformance unmorphed = trim_performance(model, at, 0.0, 0.0);
    ASSERT_EQ(m.comparable, morphed.trimmed && unmorphed.trimmed);
    if (m.comparable) {
      EXPECT_NEAR(m.drag_saving_pct, 100.0 * (unmorphed.drag_N - morphed.drag_N) / unmorphed.drag_N,
                  1e-9);
    }
  }
  EXPECT_FALSE(b.grid.note.empty());
}

}  // namespace
}  // namespace morphfq
