#pragma once
// What the synthesised schedule buys over the envelope: the morphing benefit
// (schedule/morphing_benefit.hpp) at every grid point (the designed lambda, rho) and every
// verification point (the fitted, clamped lambda, rho).
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "morphfq/schedule/morphing_benefit.hpp"
#include "morphfq/schedule/schedule.hpp"

namespace morphfq {

struct ScheduleBenefitOptions {
  /// Budget of the unmorphed aircraft's own gain design at each point (lambda = rho = 0, the
  /// region's category, the schedule's design options otherwise). >= 1.
  int unmorphed_design_evaluations = 600;
  /// Budget of the local search from the point's scheduled gains that runs first (at grid
  /// points of unmorphed shape those gains are Level 1 already); the full design above runs
  /// only where it ends without a Level-1 design. 0: the full design everywhere.
  int warm_start_evaluations = 150;
};

struct ScheduleBenefit {
  EnvelopeBenefit grid;          ///< one entry per grid point, in ScheduleResult::points order
  EnvelopeBenefit verification;  ///< one per verification point
};

ScheduleBenefit schedule_benefit(const AircraftModel& model, const ScheduleOptions& options,
                                 const ScheduleResult& result,
                                 const ScheduleBenefitOptions& benefit_options = {});

/// {"grid": {"mean_drag_saving_pct", "max_drag_saving_pct", "mean_power_saving_pct",
/// "max_power_saving_pct", "comparable_points", "morphing_helps", "note", "points": [{"speed_m_s",
/// "altitude_m", "lambda", "rho", "drag_N", "unmorphed_drag_N", "drag_saving_pct",
/// "lift_to_drag", "unmorphed_lift_to_drag", "lift_to_drag_gain_pct", "power_W",
/// "unmorphed_power_W", "power_saving_pct", "throttle", "unmorphed_throttle",
/// "unmorphed_level1", "unmorphed_margin"}]}, "verification": {...the same}}; a figure of a
/// point that does not trim is null.
nlohmann::json schedule_benefit_json(const ScheduleBenefit& benefit);

/// The benefit columns of one point, appended to schedule.csv and verification.csv rows:
/// drag_N,unmorphed_drag_N,drag_saving_pct,lift_to_drag,unmorphed_lift_to_drag,power_W,
/// unmorphed_power_W,power_saving_pct,throttle,unmorphed_throttle,unmorphed_level1.
std::string benefit_csv_header();
std::string benefit_csv_cells(const MorphingBenefit& b);

/// Whitespace data (one gnuplot index block per altitude: V, drag saving %, power saving %)
/// of the grid points, and the script of the saving against V, one curve per altitude.
std::string benefit_plot_data(const ScheduleBenefit& benefit, const ScheduleResult& result);
std::string benefit_gnuplot_script(const std::string& data_path, const std::string& title,
                                   const ScheduleResult& result);

}  // namespace morphfq
