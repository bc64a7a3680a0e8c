#pragma once
// Is the schedule's grid design as good as a design made for that one condition? At a few
// grid points an independent single-point design (from scratch, the problem's own search and
// budget, no neighbours, no smoothness, the same margin reserve as the grid designs) is
// compared with the grid design on the objective. What the reserve itself costs is reported
// beside it: the grid design against an independent design without the reserve.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "morphfq/schedule/schedule.hpp"

namespace morphfq {

struct SinglePointCheckOptions {
  /// A grid design passes when its objective is at most (1 + tolerance_pct / 100) times the
  /// single-point design's (min_drag: drag; min_power: power required). > 0.
  double tolerance_pct = 0.5;
};

struct SinglePointComparison {
  double speed_m_s = 0.0, altitude_m = 0.0;
  /// The grid design, the independent one with the grid designs' margin reserve
  /// (grid_design_setup) and one without it (required_margin, the full elevator travel: a
  /// local search from `single`, continuation_evaluations; `single` itself when
  /// envelope.margin_reserve is 0).
  DesignPoint grid, single, unreserved;
  bool grid_feasible = false, single_feasible = false, unreserved_feasible = false;
  /// N (min_drag) or W (min_power); NaN when the design does not trim.
  double grid_objective = 0.0, single_objective = 0.0, unreserved_objective = 0.0;
  double grid_margin = 0.0, single_margin = 0.0, unreserved_margin = 0.0;
  /// 100 (grid / single - 1): how much worse the grid design is (negative: better).
  double excess_pct = 0.0;
  /// 100 (grid / unreserved - 1): what the margin reserve costs here (NaN without a Level-1
  /// unreserved design). Reported, not judged: the reserve is the price of a schedule that
  /// verifies between the grid points.
  double reserve_cost_pct = 0.0;
  /// The grid design is Level 1 and within the tolerance (or the single-point design found
  /// no Level-1 design at all).
  bool passed = false;
};

struct SinglePointCheck {
  bool ran = false;       ///< only for min_drag and min_power
  std::string objective;  ///< "min_drag" / "min_power"
  double tolerance_pct = 0.5;
  std::vector<SinglePointComparison> points;
  double time_s = 0.0;
  int failures() const;
  bool passed() const { return !ran || failures() == 0; }
  /// One line: "grid designs within 0.5 % of independent single-point min_drag designs at 5 of
  /// 5 checked points (worst +0.12 % at 60 m/s, 2000 m); the margin reserve costs at most
  /// +0.97 % (40 m/s, 0 m)"; "not run ..." for other objectives.
  std::string summary() const;
};

/// The checked grid points: the four corners of the grid and its centre (duplicates removed).
std::vector<std::pair<int, int>> single_point_check_indices(int speeds, int altitudes);

/// Designs each checked point independently with options.design (the region's category, its
/// algorithm, local polish and max_evaluations), with and without the margin reserve, and
/// compares. Not run (ran false) unless the objective is min_drag or min_power.
SinglePointCheck check_single_point(const AircraftModel& model, const ScheduleOptions& options,
                                    const ScheduleResult& result,
                                    const SinglePointCheckOptions& check = {});

/// {"ran", "objective", "tolerance_pct", "passed", "failures", "summary", "points": [{"speed_m_s",
/// "altitude_m", "grid": {"lambda", "rho", "objective", "margin", "feasible"}, "single": {...},
/// "unreserved": {...}, "excess_pct", "reserve_cost_pct", "passed"}]}; a figure without a
/// trimmed design is null.
nlohmann::json single_point_check_json(const SinglePointCheck& check);

}  // namespace morphfq
