// The margin-drag Pareto front: dominance by hand, and a front at a condition where morphing
// lowers the drag, each of its designs re-evaluated independently.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "morphfq/control/design.hpp"
#include "morphfq/control/pareto.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/report/pareto_report.hpp"

#include <nlohmann/json.hpp>

namespace morphfq {
namespace {

ParetoPoint made(double margin, double objective, bool feasible = true) {
  ParetoPoint p;
  p.margin = margin;
  p.objective = objective;
  p.feasible = feasible;
  return p;
}

TEST(Pareto, NonDominatedKeepsExactlyTheHandPickedFront) {
  // (margin, drag): (0.1, 600) and (0.3, 650) and (0.5, 700) trade off; (0.2, 660) is beaten
  // by (0.3, 650); (0.4, 500) would beat everything but is infeasible; a duplicate of
  // (0.1, 600) appears once; (0.05, 600 - 1e-7) is the same drag to the search's tolerance
  // with less margin.
  std::vector<ParetoPoint> designs = {made(0.3, 650),        made(0.1, 600),        made(0.2, 660),
                                      made(0.5, 700),        made(0.4, 500, false), made(0.1, 600),
                                      made(0.05, 600 - 1e-7)};
  const std::vector<ParetoPoint> front = non_dominated(designs);
  ASSERT_EQ(front.size(), 3u);
  EXPECT_DOUBLE_EQ(front[0].margin, 0.1);
  EXPECT_DOUBLE_EQ(front[1].margin, 0.3);
  EXPECT_DOUBLE_EQ(front[2].margin, 0.5);
  EXPECT_TRUE(designs[2].dominated);
  EXPECT_FALSE(designs[0].dominated);
  EXPECT_FALSE(designs[4].dominated);  // infeasible points are not judged
  EXPECT_TRUE(designs[6].dominated);
}

// 29.9 m/s at 2000 m (problems/seed_condition.yaml): level flight needs CL about 1.59 > CLmax
// 1.2 at every morphing state, so nothing trims and there is no margin to report.
TEST(Pareto, NoTrimMeansNullMarginWithTheReason) {
  Problem p = default_problem();
  p.flight_condition.speed_m_s = 29.9;
  p.flight_condition.altitude_m = 2000.0;
  const AircraftModel model = AircraftModel::from_problem(p);
  DesignOptions options = design_options_from_problem(p);
  options.max_evaluations = 200;
  ParetoOptions po;
  po.points = 3;
  const ParetoResult r = pareto_front(model, make_operating_point(p.flight_condition), options, po);
  EXPECT_FALSE(r.ok());
  const nlohmann::json j = pareto_json(r, po, options.controller);
  EXPECT_TRUE(j.at("max_margin").is_null()) << j.at("max_margin");
  EXPECT_EQ(j.at("max_margin_requirement"), "trim");
  EXPECT_FALSE(j.at("max_margin_reason").get<std::string>().empty());
  EXPECT_TRUE(j.at("front").empty());
}

struct SlowFlight {
  // 40 m/s at sea level: a single-point min_drag design morphs (lambda about 0.75).
  Problem problem = [] {
    Problem p = default_problem();
    p.flight_condition.speed_m_s = 40.0;
    p.flight_condition.altitude_m = 0.0;
    return p;
  }();
  AircraftModel model = AircraftModel::from_problem(problem);
  OperatingPoint point = make_operating_point(problem.flight_condition);
  DesignOptions options = design_options_from_problem(problem);
};

TEST(Pareto, FrontIsMonotoneAndEveryDesignReproducesItsFigures) {
  const SlowFlight f;
  ParetoOptions po;
  po.points = 6;
  const ParetoResult r = pareto_front(f.model, f.point, f.options, po);
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.designs.size(), 6u);
  EXPECT_GT(r.max_margin, 0.0);
  for (std::size_t i = 1; i < r.front.size(); ++i) {
    EXPECT_GT(r.front[i].margin, r.front[i - 1].margin);
    EXPECT_GE(r.front[i].objective, r.front[i - 1].objective);  // margin costs drag
  }
  DesignOptions check = f.options;
  for (const ParetoPoint& p : r.designs) {
    ASSERT_TRUE(p.feasible);
    EXPECT_GE(p.margin, p.required_margin - 1e-12);
    // An independent evaluation of the reported design: the same trim drag and margin.
    const CandidateEvaluation e = evaluate_candidate(f.model, check, f.point, p.design);
    ASSERT_TRUE(e.trimmed);
    EXPECT_NEAR(e.drag_N, p.drag_N, 1e-9 * p.drag_N);
    EXPECT_NEAR(e.margin, p.margin, 1e-9);
    // P = D V (fixed thrust: the power at the thrust line).
    EXPECT_NEAR(p.power_W, p.drag_N * 40.0, 1e-9 * p.power_W);
  }
  // The least-drag end is no worse than an independent single-point min_drag design.
  DesignOptions single = f.options;
  single.objective = DesignObjective::min_drag;
  single.required_margin = 0.0;
  const DesignResult d = design_controller(f.model, f.point, single);
  ASSERT_TRUE(d.ok());
  EXPECT_LE(r.front.front().drag_N, d.evaluation.drag_N * 1.005);
  // The last level is the largest reachable margin.
  EXPECT_NEAR(r.front.back().margin, r.max_margin, 1e-12);
  // Morphing pays at this speed: the least-drag design is not the unmorphed shape.
  EXPECT_GT(r.front.front().design.lambda, 0.1);
}

TEST(Pareto, RejectsFewerThanTwoPointsNamingTheOption) {
  const SlowFlight f;
  ParetoOptions po;
  po.points = 1;
  try {
    pareto_front(f.model, f.point, f.options, po);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--points"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace morphfq
