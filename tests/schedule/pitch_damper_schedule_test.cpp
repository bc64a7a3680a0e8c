// The shipped pitch-damper problem judged by its low-order equivalent system
// (problems/morphing_pitch_damper_loes.yaml): a candidate's LOES fit warm-started from a
// neighbouring candidate's, as the schedule's gains stage and repair now do, against the
// multi-start fit; and the schedule over the problem's envelope, where a pitch damper can be
// Level 1.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "morphfq/analysis/loes.hpp"
#include "morphfq/control/design.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/schedule/schedule.hpp"
#include "support/shipped_problem.hpp"

namespace morphfq {
namespace {

using PitchDamperProblem = test::ShippedProblem;

const PitchDamperProblem& pitch_damper() {
  static const PitchDamperProblem p("morphing_pitch_damper_loes.yaml");
  return p;
}

// Second method: the multi-start fit of each candidate from scratch. The warm-started fit of a
// candidate next to the last one reaches the same equivalent system, so the same margins.
TEST(PitchDamperSchedule, AWarmStartedEquivalentSystemFitMatchesTheMultiStartFit) {
  const PitchDamperProblem& p = pitch_damper();
  ASSERT_TRUE(p.options.requirements.equivalent_system);
  Gains g = p.options.controller.gains;
  std::optional<LoesParameters> warm;
  for (const double kq : {0.030, 0.032, 0.036, 0.045}) {
    g.Kq = kq;
    const DesignPoint candidate{1.0, 0.0, g};
    const CandidateEvaluation cold = evaluate_candidate(p.model, p.options, p.point, candidate);
    const CandidateEvaluation warmed =
        evaluate_candidate(p.model, p.options, p.point, candidate, &warm);
    ASSERT_TRUE(warm.has_value());
    EXPECT_NEAR(warmed.equivalent_system_margin, cold.equivalent_system_margin, 1e-6) << kq;
    EXPECT_NEAR(warmed.margin, cold.margin, 1e-6) << kq;
    EXPECT_EQ(warmed.feasible, cold.feasible) << kq;
  }
}

// Over 60-80 m/s, 0-2000 m the schedule holds; every grid design is also judged by its LOES.
TEST(PitchDamperSchedule, TheShippedEnvelopeScheduleVerifies) {
  const PitchDamperProblem& p = pitch_damper();
  ScheduleOptions o = schedule_options_from_problem(p.problem);
  o.transition.enabled = false;
  ASSERT_EQ(o.envelope.speed_min_m_s, 60.0);
  const ScheduleResult r = synthesize_schedule(p.model, o);
  for (const SchedulePoint& s : r.points) {
    EXPECT_TRUE(s.feasible) << s.speed_m_s << " m/s, " << s.altitude_m << " m";
  }
  EXPECT_TRUE(r.verification.passed()) << r.summary();
}

}  // namespace
}  // namespace morphfq
