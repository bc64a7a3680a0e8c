// The schedule's plots answer "does anything morph?": a morphing ratio that spreads less than
// 0.001 (0.1 % of its travel) is said to stay, on the schedule plot's panel and on the
// transition plot's morphing panel; a ratio that morphs gets no such label.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "morphfq/report/schedule_report.hpp"
#include "morphfq/schedule/schedule.hpp"

namespace morphfq {
namespace {

// A transition whose lambda goes linearly from lambda0 to lambda1 and whose rho stays at rho0
// (actual and commanded alike), over 11 samples.
TransitionResult transition(double lambda0, double lambda1, double rho0) {
  TransitionResult t;
  t.ran = true;
  for (int k = 0; k <= 10; ++k) {
    const double lambda = lambda0 + (lambda1 - lambda0) * k / 10.0;
    t.history.t.push_back(k);
    t.history.lambda.push_back(lambda);
    t.history.lambda_command.push_back(lambda);
    t.history.rho.push_back(rho0);
    t.history.rho_command.push_back(rho0);
  }
  return t;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(TransitionPlot, SaysNothingMorphsWhenBothRatiosStayWithinATenthOfAPercent) {
  // lambda 0.3000 -> 0.3008: a spread of 0.0008 < 0.001, shown at its middle 0.3004 -> "0.300".
  const std::string script = transition_gnuplot_script(transition(0.3, 0.3008, 0.25), "t.csv", "T");
  EXPECT_TRUE(
      contains(script, "nothing morphs: {/Symbol l} = 0.300, {/Symbol r} = 0.250 throughout"))
      << script;
}

TEST(TransitionPlot, NamesTheRatioThatStaysWhenTheOtherMorphs) {
  const std::string script = transition_gnuplot_script(transition(0.0, 0.2, 0.7), "t.csv", "T");
  EXPECT_TRUE(contains(script, "{/Symbol r} does not morph (0.700 throughout)")) << script;
  EXPECT_FALSE(contains(script, "nothing morphs"));
}

TEST(TransitionPlot, HasNoLabelWhenBothMorph) {
  TransitionResult t = transition(0.0, 0.2, 0.7);
  t.history.rho_command.back() = 0.702;  // the command spreads 0.002: rho morphs
  const std::string script = transition_gnuplot_script(t, "t.csv", "T");
  EXPECT_FALSE(contains(script, "morph ("));
  EXPECT_FALSE(contains(script, "nothing morphs"));
}

// A 2 x 1 grid scheduling lambda, rho and Kp: rho the same at both points, lambda not.
ScheduleResult schedule(double lambda0, double lambda1) {
  ScheduleResult r;
  r.speeds_m_s = {40.0, 80.0};
  r.altitudes_m = {0.0};
  r.fit.quantities = {{"lambda", 0.0, 1.0}, {"rho", 0.0, 1.0}, {"Kp", 0.0, 10.0}};
  for (double lambda : {lambda0, lambda1}) {
    SchedulePoint p;
    p.design.lambda = lambda;
    p.design.rho = 0.4;
    p.design.gains.Kp = 1.0 + lambda;
    r.points.push_back(p);
  }
  return r;
}

TEST(SchedulePlot, SaysNothingMorphsOnTheRatioThatStaysOverTheGrid) {
  const std::string script = schedule_gnuplot_script(schedule(0.1, 0.6), "g", "f", "v", "S");
  EXPECT_TRUE(contains(script, "nothing morphs: {/Symbol r} = 0.400 everywhere")) << script;
  EXPECT_FALSE(contains(script, "nothing morphs: {/Symbol l}"));
}

TEST(SchedulePlot, SaysNothingMorphsForLambdaWhenItSpreadsLessThanATenthOfAPercent) {
  const std::string script = schedule_gnuplot_script(schedule(0.1, 0.1009), "g", "f", "v", "S");
  EXPECT_TRUE(contains(script, "nothing morphs: {/Symbol l} = 0.100 everywhere")) << script;
}

// The margin panel leaves room below the Level-1 line (margin 0) and above the largest margin:
// grid margins 0.13 and 0.40, a verification margin 0.25, so the span [0, 0.40] padded by a
// tenth of it, 0.04, on each side.
TEST(SchedulePlot, MarginPanelLeavesRoomBelowTheLevel1Line) {
  ScheduleResult r = schedule(0.1, 0.6);
  r.points[0].margin = 0.13;
  r.points[1].margin = 0.40;
  VerificationPoint v;
  v.margin = 0.25;
  r.verification.points.push_back(v);
  const std::string script = schedule_gnuplot_script(r, "g", "f", "v", "S");
  const std::string::size_type panel = script.find("set ylabel 'Level-1 margin'");
  ASSERT_NE(panel, std::string::npos) << script;
  const std::string::size_type range = script.rfind("set yrange [", panel);
  ASSERT_NE(range, std::string::npos) << script;
  double low = 0.0, high = 0.0;
  ASSERT_EQ(std::sscanf(script.c_str() + range, "set yrange [%lf:%lf]", &low, &high), 2);
  EXPECT_NEAR(low, -0.04, 1e-9);
  EXPECT_NEAR(high, 0.44, 1e-9);
}

// A gain's ylabel reaches gnuplot in double quotes with the underscore escaped (in single
// quotes the escape would print a backslash and make "s" a subscript).
TEST(SchedulePlot, GainLabelsWithUnderscoresAreDoubleQuotedAndEscaped) {
  ScheduleResult r = schedule(0.1, 0.6);
  r.fit.quantities.push_back({"Tf_s", 0.0, 1.0});
  const std::string script = schedule_gnuplot_script(r, "g", "f", "v", "S");
  EXPECT_TRUE(contains(script, "set ylabel \"Tf\\\\_s\"")) << script;
  EXPECT_FALSE(contains(script, "set ylabel 'Tf")) << script;
}

}  // namespace
}  // namespace morphfq
