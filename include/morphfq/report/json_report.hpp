#pragma once
// Machine-readable reports: the JSON objects the `morphfq` commands print with --json.
// Keys are a public interface (README.md, docs/json.md). Non-finite numbers are written as
// null (e.g. an infinite gain margin: no phase crossover).
#include <nlohmann/json_fwd.hpp>

#include "morphfq/analysis/bandwidth.hpp"
#include "morphfq/analysis/closed_loop_poles.hpp"
#include "morphfq/analysis/dropback.hpp"
#include "morphfq/analysis/modes.hpp"
#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/fit/surface_fit.hpp"
#include "morphfq/model/aero_table.hpp"
#include "morphfq/model/linearize.hpp"

namespace morphfq {

nlohmann::json matrix_json(const Eigen::MatrixXd& matrix);
nlohmann::json eigenvalues_json(const Eigen::VectorXcd& eigenvalues);
/// {"found", "oscillatory", "single_root", "wn_rad_s", "zeta", "period_s", "time_to_half_s",
///  "time_to_double_s", "stable", "roots": [{"re","im"}, ...]} (one root when single_root)
nlohmann::json mode_json(const Mode& mode);
/// {"value", "level", "margin", "required", "requirement", "level1_min", "level1_max"}
nlohmann::json quality_json(const QualityCheck& check);
/// {"level", "margin", "limiting", "checks": {name: quality_json}}
nlohmann::json flying_qualities_json(const FlyingQualities& qualities);
/// {"alpha_rad", "alpha_deg", "elevator_rad", "elevator_deg", "throttle", "thrust_N",
///  "theta_rad", "CL", "CD", "lift_N", "drag_N", "residual_N"}
nlohmann::json trim_json(const Trim& trim);

/// `morphfq fit --json`: {"table", "angle_unit", "points", "coefficients": {"CL0": {"basis",
/// "terms", "values", "stderr", "rmse", "r2", "max_residual", "max_residual_at": {"lambda",
/// "rho"}, "loo_rmse"}, ...}}
nlohmann::json fit_json(const AeroFit& fit, const AeroTable& table);

/// `morphfq analyze --json`: {"condition", "trim", "state_space", "eigenvalues", "modes",
/// "level", "margin", "flying_qualities", "stability_derivatives", "approximations",
/// "routh_hurwitz"}.
nlohmann::json open_loop_json(const OpenLoopResult& result);

/// [{"re", "im", "kind", "oscillatory", "dominant_state", "participation", "aircraft_share",
///   "theta_share", "wn_rad_s", "zeta", "time_constant_s", "time_to_decay_s", "classical",
///   "judged", "met", "margin"}, ...] (a pair once, im >= 0).
nlohmann::json closed_loop_poles_json(const ClosedLoopPoles& poles);
/// {"omega_bw_phase_rad_s", "omega_bw_gain_rad_s", "omega_bw_rad_s", "omega_180_rad_s",
///  "gain_180_db", "tau_p_s", "level", "margin", "required", "input" (path.input),
///  "through_prefilter" (the command prefilter's lag included), "boundaries":
///  {"level1_min_bandwidth_rad_s", "level1_max_phase_delay_s", "level2_...", "confirmed",
///  "source"}}
nlohmann::json bandwidth_json(const BandwidthResult& bandwidth, FlightCategory category,
                              bool required, const CommandPath& path);
/// The figures of a bandwidth_json block read back (null: NaN), so that a caller holding the
/// report (the CLI's Bode plot) does not compute them a second time.
BandwidthResult bandwidth_from_json(const nlohmann::json& block);
/// {"available", "q_ss", "q_peak", "dropback_rad", "dropback_ratio_s", "peak_ratio",
///  "satisfactory", "hold_time_s", "source"}
nlohmann::json dropback_json(const DropbackResult& dropback, const DropbackOptions& options);

/// The command-response figures of a closed loop, added to `report`: "closed_loop":
/// {"poles": [...], "poles_requirement": {"required", "min_zeta", "theta_share_limit",
/// "max_time_constant_s", "met", "margin", "limiting"}}, "bandwidth": {...} and, for
/// pitch_damper, "dropback": {...}. `modes` names the phugoid and short period.
void add_response_analysis_json(nlohmann::json& report, const AircraftLinearModel& aircraft,
                                const ControllerSpec& controller, const Gains& gains,
                                const ModeAnalysis& modes, const RequirementsSpec& requirements);

/// The trim reserves a problem requires (requirements.throttle_reserve, elevator_reserve_deg),
/// judged on `trim`, added to `report`: "throttle_reserve_requirement": {"reserve", "throttle",
/// "margin"} and "elevator_reserve_requirement": {"reserve_deg", "elevator_deg", "margin"}, each
/// only when required.
void add_trim_reserves_json(nlohmann::json& report, const Trim& trim, const TrimLimits& limits,
                            const RequirementsSpec& requirements);

}  // namespace morphfq
