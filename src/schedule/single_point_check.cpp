#include "morphfq/schedule/single_point_check.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/json_number.hpp"
#include "morphfq/control/design.hpp"

namespace morphfq {

using nlohmann::json;

namespace {

using detail::number;  // non-finite as null

double objective_of(const CandidateEvaluation& e, DesignObjective objective) {
  return objective == DesignObjective::min_power ? e.power_W : e.drag_N;
}

// An independent design's objective and margin (NaN when it does not trim).
struct IndependentDesign {
  DesignPoint design;
  bool feasible = false;
  double objective = NAN, margin = NAN;
};

IndependentDesign design_independently(const AircraftModel& model, const OperatingPoint& point,
                                       const DesignOptions& options) {
  const DesignResult r = design_controller(model, point, options);
  IndependentDesign d;
  d.design = r.design;
  d.feasible = r.feasible;
  if (r.evaluation.trimmed) {
    d.objective = objective_of(r.evaluation, options.objective);
    d.margin = r.margin;
  }
  return d;
}

// 100 (J_grid / J_other - 1) when both are Level-1 designs.
double excess_over(bool grid_feasible, double grid, bool other_feasible, double other) {
  return grid_feasible && other_feasible ? 100.0 * (grid / other - 1.0) : NAN;
}

SinglePointComparison compare_point(const AircraftModel& model, const ScheduleOptions& o,
                                    const SchedulePoint& g, double tolerance_pct) {
  SinglePointComparison c;
  c.speed_m_s = g.speed_m_s;
  c.altitude_m = g.altitude_m;
  const OperatingPoint point = schedule_operating_point(o, g.speed_m_s, g.altitude_m);
  const GridDesignSetup reserved = grid_design_setup(model, o, g.speed_m_s);
  const IndependentDesign single = design_independently(reserved.model, point, reserved.options);
  // Without the reserve: a local search (the continuation's budget) from the reserved design,
  // which meets the looser constraints already; the least-drag shape is unimodal in lambda on
  // these aircraft, so the polish reaches the unreserved optimum.
  IndependentDesign unreserved = single;
  if (o.envelope.margin_reserve > 0.0) {
    DesignOptions loose = schedule_point_options(o, g.speed_m_s);
    loose.initial = single.design;
    loose.algorithm = "none";
    if (loose.local == "none") loose.local = "LN_COBYLA";
    loose.max_evaluations = o.continuation_evaluations;
    unreserved = design_independently(model, point, loose);
  }
  const CandidateEvaluation grid =
      evaluate_candidate(reserved.model, reserved.options, point, g.design);
  c.grid = g.design;
  c.grid_feasible = g.feasible;
  c.grid_objective = grid.trimmed ? objective_of(grid, o.design.objective) : NAN;
  c.grid_margin = grid.trimmed ? grid.margin : NAN;
  c.single = single.design;
  c.single_feasible = single.feasible;
  c.single_objective = single.objective;
  c.single_margin = single.margin;
  c.unreserved = unreserved.design;
  c.unreserved_feasible = unreserved.feasible;
  c.unreserved_objective = unreserved.objective;
  c.unreserved_margin = unreserved.margin;
  c.excess_pct =
      excess_over(c.grid_feasible, c.grid_objective, c.single_feasible, c.single_objective);
  c.reserve_cost_pct =
      excess_over(c.grid_feasible, c.grid_objective, c.unreserved_feasible, c.unreserved_objective);
  c.passed = c.grid_feasible && (!c.single_feasible || c.excess_pct <= tolerance_pct);
  return c;
}

}  // namespace

int SinglePointCheck::failures() const {
  return static_cast<int>(std::count_if(points.begin(), points.end(),
                                        [](const SinglePointComparison& c) { return !c.passed; }));
}

std::string SinglePointCheck::summary() const {
  char buffer[256];
  if (!ran) return "single-point check not run (only for the min_drag and min_power objectives)";
  const SinglePointComparison* worst = nullptr;
  for (const SinglePointComparison& c : points) {
    if (!worst || c.excess_pct > worst->excess_pct) worst = &c;
  }
  std::snprintf(buffer, sizeof buffer,
                "grid designs within %.3g %% of independent single-point %s designs at %d of %zu "
                "checked points",
                tolerance_pct, objective.c_str(), static_cast<int>(points.size()) - failures(),
                points.size());
  std::string s = buffer;
  if (worst && std::isfinite(worst->excess_pct)) {
    std::snprintf(buffer, sizeof buffer, " (worst %+.2f %% at %.1f m/s, %.0f m)", worst->excess_pct,
                  worst->speed_m_s, worst->altitude_m);
    s += buffer;
  }
  const SinglePointComparison* costliest = nullptr;
  for (const SinglePointComparison& c : points) {
    if (std::isfinite(c.reserve_cost_pct) &&
        (!costliest || c.reserve_cost_pct > costliest->reserve_cost_pct))
      costliest = &c;
  }
  if (costliest && costliest->reserve_cost_pct > 0.005) {
    std::snprintf(buffer, sizeof buffer,
                  "; the margin reserve costs at most %+.2f %% against designs without it (%.1f "
                  "m/s, %.0f m)",
                  costliest->reserve_cost_pct, costliest->speed_m_s, costliest->altitude_m);
    s += buffer;
  }
  return s;
}

std::vector<std::pair<int, int>> single_point_check_indices(int speeds, int altitudes) {
  std::vector<std::pair<int, int>> k{{0, 0},
                                     {speeds - 1, 0},
                                     {0, altitudes - 1},
                                     {speeds - 1, altitudes - 1},
                                     {speeds / 2, altitudes / 2}};
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}

SinglePointCheck check_single_point(const AircraftModel& model, const ScheduleOptions& o,
                                    const ScheduleResult& result,
                                    const SinglePointCheckOptions& options) {
  SinglePointCheck check;
  check.tolerance_pct = options.tolerance_pct;
  if (!performance_objective(o.design.objective) || result.points.empty()) return check;
  const auto started = std::chrono::steady_clock::now();
  check.ran = true;
  check.objective = to_string(o.design.objective);
  const int nv = static_cast<int>(result.speeds_m_s.size());
  const int nh = static_cast<int>(result.altitudes_m.size());
  for (const auto& [i, j] : single_point_check_indices(nv, nh)) {
    check.points.push_back(compare_point(model, o, result.at(i, j), options.tolerance_pct));
  }
  check.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return check;
}

json single_point_check_json(const SinglePointCheck& check) {
  json points = json::array();
  for (const SinglePointComparison& c : check.points) {
    const auto side = [](const DesignPoint& p, bool feasible, double objective, double margin) {
      return json{{"lambda", p.lambda},
                  {"rho", p.rho},
                  {"objective", number(objective)},
                  {"margin", number(margin)},
                  {"feasible", feasible}};
    };
    points.push_back(
        {{"speed_m_s", c.speed_m_s},
         {"altitude_m", c.altitude_m},
         {"grid", side(c.grid, c.grid_feasible, c.grid_objective, c.grid_margin)},
         {"single", side(c.single, c.single_feasible, c.single_objective, c.single_margin)},
         {"unreserved",
          side(c.unreserved, c.unreserved_feasible, c.unreserved_objective, c.unreserved_margin)},
         {"excess_pct", number(c.excess_pct)},
         {"reserve_cost_pct", number(c.reserve_cost_pct)},
         {"passed", c.passed}});
  }
  return {{"ran", check.ran},
          {"objective", check.ran ? json(check.objective) : json(nullptr)},
          {"tolerance_pct", check.tolerance_pct},
          {"passed", check.passed()},
          {"failures", check.failures()},
          {"summary", check.summary()},
          {"points", points}};
}

}  // namespace morphfq
