#pragma once
// Reports of a morphing schedule (`morphfq schedule`): the JSON object, CSV tables and
// gnuplot scripts. docs/schedule.md describes every key and column.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "morphfq/schedule/morphing_benefit.hpp"
#include "morphfq/schedule/schedule.hpp"

namespace morphfq {

/// {"grid", "points": [{"speed_m_s", "altitude_m", "category", "lambda", "rho", "gains": {...},
///  "level", "margin", "feasible", "limiting", "requirement", "requirement_text", "start",
///  "evaluations", "trim"}], "level1_points", "fit": {...}, "verification": {"points", "refinement",
///  "failures": [{"speed_m_s", "altitude_m", "level", "requirement", ...}], "clamped_points",
///  "min_margin", "min_margin_at", "passed"}, "transition": {...}, "passed", "message", "threads",
///  "evaluations", "design_time_s", "time_s"}. Non-finite numbers are null.
nlohmann::json schedule_json(const ScheduleResult& result, const ScheduleOptions& options);

/// The grid designs, one row per point: speed_m_s,altitude_m,category,feasible,level,margin,
/// limiting,requirement,start,evaluations,lambda,rho,<gains>,alpha_deg,elevator_deg,throttle.
/// With `benefit` (one entry per grid point, schedule/schedule_benefit.hpp), the benefit
/// columns follow.
std::string schedule_points_csv(const ScheduleResult& result,
                                const EnvelopeBenefit* benefit = nullptr);

/// One row per fitted quantity: quantity,lower,upper,rmse,max_residual,max_residual_speed_m_s,
/// max_residual_altitude_m,<one column per term>.
std::string schedule_fit_csv(const ScheduleFit& fit);

/// The bilinear schedule's table (envelope.schedule: bilinear): one row per grid node,
/// speed_m_s,altitude_m,<one column per scheduled quantity>, speeds fastest. Bilinear
/// interpolation of these values within each grid cell, then clamping to the quantity's bounds
/// (schedule_fit.csv lower, upper), is the schedule flown. Empty for the polynomial form.
std::string schedule_table_csv(const ScheduleFit& fit);

/// One row per verification point: speed_m_s,altitude_m,on_grid,category,feasible,level,
/// margin,clamped,requirement,lambda,rho,<gains>.
/// With `benefit` (one entry per verification point), the benefit columns follow.
std::string verification_csv(const ScheduleResult& result,
                             const EnvelopeBenefit* benefit = nullptr);

/// The transition's time history: t_s,speed_ref_m_s,speed_m_s,alpha_deg,alpha_trim_deg,
/// q_deg_s,theta_deg,theta_ref_deg,elevator_deg,throttle,lambda,lambda_command,rho,
/// rho_command,<gains>.
std::string transition_csv(const TransitionResult& transition);

/// Whitespace data files for the schedule plot, one gnuplot index block per altitude:
/// grid designs (V, quantities..., margin), the fitted curves at grid altitudes (V, quantities...)
/// and the verification margins (V, margin) at the verification altitudes.
std::string schedule_grid_plot_data(const ScheduleResult& result);
std::string schedule_fit_plot_data(const ScheduleResult& result, int samples_per_curve = 101);
std::string schedule_verification_plot_data(const ScheduleResult& result);

/// Multiplot of every scheduled quantity against V (fitted curves, grid designs as points)
/// and of the margin (verification curves, grid designs as points), one colour per altitude.
/// The paths are absolute paths of the three data files above.
std::string schedule_gnuplot_script(const ScheduleResult& result, const std::string& grid_path,
                                    const std::string& fit_path,
                                    const std::string& verification_path, const std::string& title);

/// Multiplot of the transition's time history read from transition_csv() at `csv_path`. The
/// morphing panel says "nothing morphs" when lambda and rho (actual and commanded) each spread
/// less than 0.001 over the flight, and names the one that stays when only one does.
std::string transition_gnuplot_script(const TransitionResult& transition,
                                      const std::string& csv_path, const std::string& title);

}  // namespace morphfq
