// The verification repair of a bilinear schedule (schedule/verification_repair.hpp): which
// grid points it re-designs, its penalty against schedules interpolated by the fit itself,
// and a schedule spoilt at one grid point and repaired.
#include "morphfq/schedule/verification_repair.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "morphfq/core/error.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/schedule/schedule.hpp"
#include "support/shipped_problem.hpp"

namespace morphfq {
namespace {

// The shipped min_drag schedule (bilinear, 9 x 5 grid; it verifies), without the transition.
using RepairedMinDragSchedule = test::ShippedSchedule;

const RepairedMinDragSchedule& repair_schedule_fixture() {
  static const RepairedMinDragSchedule s("morphing_min_drag.yaml");
  return s;
}

TEST(VerificationRepair, CornersOfAFailingPointAreTheCornersOfItsCell) {
  // A 3 x 3 grid split 2 x 2: the refined grid is 5 x 5 (index = ih * 5 + iv).
  ScheduleOptions o;
  o.envelope.speed_points = 3;
  o.envelope.altitude_points = 3;
  Verification v;
  v.refinement = 2;
  v.points.resize(25);
  for (VerificationPoint& p : v.points) p.feasible = true;
  v.points[1 * 5 + 2].feasible = false;  // iv 2, ih 1: the edge midpoint between (1,0), (1,1)
  v.points[3 * 5 + 3].feasible = false;  // iv 3, ih 3: the centre of cell (1..2, 1..2)
  const std::vector<std::pair<int, int>> expected = {{1, 0}, {1, 1}, {2, 1}, {1, 2}, {2, 2}};
  EXPECT_EQ(repair_corners(v, o), expected);  // (1,1) shared, once; altitude-major order
}

TEST(VerificationRepair, PenaltyJudgesWhatTheRefittedScheduleFliesAroundTheCorner) {
  const RepairedMinDragSchedule& s = repair_schedule_fixture();
  ASSERT_TRUE(s.result.fit.ok);
  ASSERT_EQ(s.result.fit.form, ScheduleForm::bilinear);
  const int nv = s.options.envelope.speed_points, i = 4, j = 2;  // 60 m/s, 2000 m
  const SchedulePoint& corner = s.result.at(i, j);
  ASSERT_TRUE(corner.feasible);
  const GridDesignSetup setup = grid_design_setup(s.model, s.options, corner.speed_m_s);
  OperatingPoint own_point =
      schedule_operating_point(s.options, corner.speed_m_s, corner.altitude_m);
  own_point.lambda = corner.design.lambda;
  own_point.rho = corner.design.rho;
  int evaluations = 0;
  const auto penalty = repair_penalty(s.model, s.options, s.result.fit, i, j, corner.design,
                                      setup.model, setup.options, own_point, &evaluations);
  // The shipped schedule keeps the floor around this corner: no penalty.
  EXPECT_EQ(penalty(corner.design), 0.0);
  EXPECT_EQ(evaluations, 9);  // the corner and its 8 refined neighbours

  // A candidate with Ki cut to a fifth, judged by a second method: the table with the
  // corner's Ki replaced, interpolated by ScheduleFit::evaluate, every refined point of the
  // four cells around the corner and the corner itself judged from scratch.
  DesignPoint candidate = corner.design;
  candidate.gains.Ki *= 0.2;
  ScheduleFit changed = s.result.fit;
  for (std::size_t q = 0; q < changed.quantities.size(); ++q) {
    changed.table[q][static_cast<std::size_t>(j * nv + i)] =
        scheduled_value(candidate, changed.quantities[q].name);
  }
  const double floor = s.options.design.required_margin + s.options.envelope.margin_reserve;
  DesignOptions own = setup.options;
  double shortfall =
      std::max(0.0, floor - evaluate_candidate(setup.model, own, own_point, candidate).margin);
  const double dv = 0.5 * (s.result.speeds_m_s[1] - s.result.speeds_m_s[0]);
  const double dh = 0.5 * (s.result.altitudes_m[1] - s.result.altitudes_m[0]);
  for (int b = -1; b <= 1; ++b) {
    for (int a = -1; a <= 1; ++a) {
      if (a == 0 && b == 0) continue;
      const double v = corner.speed_m_s + a * dv, h = corner.altitude_m + b * dh;
      const CandidateEvaluation e =
          evaluate_candidate(s.model, schedule_point_options(s.options, v),
                             schedule_operating_point(s.options, v, h), changed.evaluate(v, h));
      ASSERT_TRUE(e.trimmed);
      shortfall += std::max(0.0, floor - e.margin);
    }
  }
  const double value = penalty(candidate);
  EXPECT_GT(value, 0.1);  // Ki at a fifth loses the floor around the corner
  EXPECT_NEAR(value, kRepairWeight * shortfall, 1e-9);
}

TEST(VerificationRepair, TheShippedMinDragScheduleVerifiesThroughItsRepair) {
  // With the sampled-loop requirement the grid designs alone leave points below the required
  // margin between the low-Ki designs at 75-80 m/s near sea level and the rest (Ki ~ 5).
  const RepairedMinDragSchedule& s = repair_schedule_fixture();
  ASSERT_TRUE(s.options.design.requirements.sampled_loop_tolerance.has_value());
  EXPECT_TRUE(s.result.repair.ran());
  EXPECT_GT(s.result.repair.failures_before, 0);
  EXPECT_GE(s.result.repair.rounds, 1);
  EXPECT_TRUE(s.result.verification.passed()) << s.result.summary();
  EXPECT_GE(s.result.verification.min_margin, s.options.design.required_margin);
  int repaired = 0;
  for (const SchedulePoint& p : s.result.points) {
    EXPECT_TRUE(p.feasible) << p.speed_m_s << " m/s, " << p.altitude_m << " m";
    if (p.start.find("+repair") != std::string::npos) ++repaired;
  }
  EXPECT_EQ(repaired, s.result.repair.points);
}

TEST(VerificationRepair, RestoresAScheduleSpoiltAtOneGridPoint) {
  const RepairedMinDragSchedule& s = repair_schedule_fixture();
  ASSERT_TRUE(s.result.verification.passed());

  // Spoil the 60 m/s, 2000 m design's Ki (a fifth of it): the schedule around it fails.
  ScheduleResult spoilt = s.result;
  const int nv = s.options.envelope.speed_points, i = 4, j = 2, k = j * nv + i;
  spoilt.points[static_cast<std::size_t>(k)].design.gains.Ki *= 0.2;
  spoilt.fit = fit_schedule(spoilt.points, s.options);
  spoilt.verification = verify_schedule(s.model, spoilt.fit, s.options);
  ASSERT_GT(spoilt.verification.failures, 0);
  const int failures_before = spoilt.verification.failures;

  repair_schedule(s.model, s.options, spoilt);
  EXPECT_TRUE(spoilt.repair.ran());
  EXPECT_GE(spoilt.repair.rounds, 1);
  EXPECT_EQ(spoilt.repair.failures_before, failures_before);
  EXPECT_EQ(spoilt.verification.failures, 0);
  // The verification reported is the repaired schedule's, re-run here from scratch.
  const Verification again = verify_schedule(s.model, spoilt.fit, s.options);
  EXPECT_EQ(again.failures, spoilt.verification.failures);
  EXPECT_DOUBLE_EQ(again.min_margin, spoilt.verification.min_margin);
  // The re-designed point keeps its shape and is Level 1 with the floor, judged afresh.
  const SchedulePoint& p = spoilt.points[static_cast<std::size_t>(k)];
  EXPECT_NE(p.start.find("+repair"), std::string::npos);
  EXPECT_EQ(p.design.lambda, s.result.points[static_cast<std::size_t>(k)].design.lambda);
  EXPECT_EQ(p.design.rho, s.result.points[static_cast<std::size_t>(k)].design.rho);
  const GridDesignSetup setup = grid_design_setup(s.model, s.options, p.speed_m_s);
  OperatingPoint point = schedule_operating_point(s.options, p.speed_m_s, p.altitude_m);
  point.lambda = p.design.lambda;
  point.rho = p.design.rho;
  const CandidateEvaluation e = evaluate_candidate(setup.model, setup.options, point, p.design);
  EXPECT_TRUE(e.feasible);
  EXPECT_GE(e.margin, s.options.design.required_margin + s.options.envelope.margin_reserve - 1e-12);
}

TEST(VerificationRepair, OffLeavesTheFailuresAndRecordsNothing) {
  const RepairedMinDragSchedule& s = repair_schedule_fixture();
  ScheduleOptions o = s.options;
  o.repair_rounds = 0;
  ScheduleResult spoilt = s.result;
  const int k = 2 * o.envelope.speed_points + 4;
  spoilt.points[static_cast<std::size_t>(k)].design.gains.Ki *= 0.2;
  spoilt.fit = fit_schedule(spoilt.points, o);
  spoilt.verification = verify_schedule(s.model, spoilt.fit, o);
  const int failures = spoilt.verification.failures;
  repair_schedule(s.model, o, spoilt);
  EXPECT_FALSE(spoilt.repair.ran());
  EXPECT_EQ(spoilt.verification.failures, failures);
}

TEST(VerificationRepair, RoundsOutsideZeroToTenAreBadInputNamingTheField) {
  ScheduleOptions o = schedule_options_from_problem(default_problem());
  for (int rounds : {-1, 11}) {
    o.repair_rounds = rounds;
    try {
      validate(o);
      ADD_FAILURE() << "repair_rounds " << rounds << " accepted";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("schedule.repair_rounds"), std::string::npos)
          << error.what();
    }
  }
  o.repair_rounds = 0;
  EXPECT_NO_THROW(validate(o));
}

}  // namespace
}  // namespace morphfq
