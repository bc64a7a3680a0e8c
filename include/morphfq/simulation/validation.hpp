#pragma once
// Time-domain validation of a design (MODEL.md section 9): the modes estimated from
// simulated responses against the eigen-analysis, the sampled loop against the continuous
// design, the nonlinear aircraft against the linear one, and the pitch-step figures.
// The JSON report maps these structs 1:1 ("validation": {"passed", "phugoid": {...}, ...}).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "morphfq/analysis/command_response_spec.hpp"
#include "morphfq/analysis/step_info.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/simulation/damping_estimate.hpp"
#include "morphfq/simulation/linear_validity.hpp"
#include "morphfq/simulation/simulation.hpp"

namespace morphfq {

/// Pass marks, stated in every result.
struct ValidationTolerances {
  /// |zeta_sim - zeta_eig| / |zeta_eig| and |wn_sim - wn_eig| / wn_eig, for each mode.
  double mode_relative = 0.02;
  /// max_t |dtheta_nl - dtheta_lin| / max_t |dtheta_lin| for the small alpha perturbation.
  double nonlinear_relative = 0.10;
  /// |zeta_sampled - zeta_continuous| / |zeta_continuous| (and the same for wn) at the
  /// controller's sample time, for each mode.
  double sampled_relative = 0.05;
};

/// One mode: estimated from the simulated response against the eigen-analysis.
struct ModeValidation {
  bool found = false;       ///< the fit has a counterpart of the eigen-analysis mode
  bool oscillatory = true;  ///< the eigen-analysis mode is a complex pair; false: two real
                            ///< roots, compared through wn = sqrt(s1 s2), zeta = -(s1+s2)/(2 wn)
                            ///< (equivalently their decay rates)
  double zeta_sim = 0.0, zeta_eig = 0.0;
  double wn_sim = 0.0, wn_eig = 0.0;  ///< rad/s
  double zeta_error = 0.0;            ///< relative
  double wn_error = 0.0;              ///< relative
  double tolerance = 0.0;             ///< the mode_relative pass mark
  bool passed = false;
  std::string note;
};

/// One alpha perturbation flown on both aircraft with the same sampled loop and limits.
struct PerturbationCase {
  double alpha_perturbation_rad = 0.0;
  /// max_t |dtheta_nl - dtheta_lin| / max_t |dtheta_lin| (the nonlinear run's length).
  double max_deviation = 0.0;
  double max_deviation_alpha = 0.0;             ///< the same for alpha
  double elevator_at_limit_fraction = 0.0;      ///< nonlinear run, fraction of time
  double elevator_rate_limited_fraction = 0.0;  ///< nonlinear run
  bool saturated = false;  ///< the elevator reached its position limit or its command clamped
  bool diverged = false;   ///< non-finite, V <= 0 or |alpha| beyond the validity limit
  bool agrees = false;     ///< !diverged and max_deviation <= tolerance
  double max_abs_alpha_rad = 0.0;  ///< nonlinear, absolute
  std::string status;              ///< the nonlinear run's summary message
};

/// The nonlinear aircraft against the linear one.
struct NonlinearValidation {
  double perturbation_rad = 0.0;  ///< the small perturbation the verdict rests on
  double max_deviation = 0.0;     ///< of that case (see PerturbationCase)
  double max_deviation_alpha = 0.0;
  double tolerance = 0.0;  ///< nonlinear_relative
  bool passed = false;
  /// Increasing perturbations: where the linear verdict stops holding.
  std::vector<PerturbationCase> sweep;
  /// The largest swept perturbation up to which every case agrees (0 when the first fails).
  double agrees_up_to_rad = 0.0;
  std::string message;
};

/// One mode of the sampled loop against the continuous design.
struct SampledModeComparison {
  bool found = false;
  double zeta_continuous = 0.0, zeta_sampled = 0.0;
  double wn_continuous = 0.0, wn_sampled = 0.0;
  double zeta_change = 0.0;  ///< (zeta_sampled - zeta_continuous) / |zeta_continuous|
  double wn_change = 0.0;    ///< (wn_sampled - wn_continuous) / wn_continuous
  bool passed = false;
};

/// The exact discrete closed loop (ZOH plant + velocity-form PID, no limits) against the
/// continuous closed loop: discrete poles z mapped back by s = ln(z)/T, each continuous mode
/// compared with its matched sampled poles (sampled_loop_modes, sampled_loop.hpp). passed exactly when
/// sampled_loop_margin() >= 0 with the same tolerance (the design search's requirement).
struct SampledLoopComparison {
  double sample_time_s = 0.0;
  bool stable = false;                    ///< every |z| < 1
  double spectral_radius = 0.0;           ///< max |z|
  bool has_continuous_equivalent = true;  ///< false when a pole lies on the negative real axis
  SampledModeComparison phugoid, short_period;
  double tolerance = 0.0;  ///< sampled_relative
  bool passed = false;
  std::string message;  ///< says how much damping the sampling costs
  Eigen::VectorXcd discrete_poles;
  Eigen::VectorXcd equivalent_poles;  ///< ln(z)/T
};

/// Compares the sampled loop at `sample_time_s` with the continuous closed loop of the same
/// setup (closed_loop_system + identify_modes). Throws InputError for T <= 0.
SampledLoopComparison compare_sampled_loop(const SimulationSetup& setup, double sample_time_s,
                                           double tolerance = 0.05);

/// The tracking figures of one simulated theta_ref step against
/// requirements.command_response (settling band from it). Percentages of the command; the
/// steady-state error is |theta - theta_ref| at the end of the record.
struct TrackingCheck {
  double step_rad = 0.0;
  StepInfo theta;  ///< step_info of theta with y_final = theta_ref
  double steady_state_error_pct = 0.0;
  /// Past 90 % of the command at some time and within the band at the end of the record.
  bool reaches_command = false;
  bool passed = false;  ///< reaches the command and every required figure within its limit
  std::string message;  ///< what failed, or "meets ..."
};

/// Figures of the theta_ref step on the linear sampled loop with limits.
struct StepResponseValidation {
  bool available = false;  ///< false for a structure without a theta_ref (pitch damper)
  double step_rad = 0.0;
  StepInfo theta;  ///< step_info of theta with y_final = theta_ref
  /// The linear sampled, limited loop at step_rad and the nonlinear one at
  /// nonlinear_step_rad, against requirements.command_response.
  TrackingCheck linear, nonlinear;
  bool passed = true;                  ///< both tracking checks passed (true when not available)
  double peak_elevator_rad = 0.0;      ///< max |Delta de|
  double peak_abs_elevator_rad = 0.0;  ///< max |de| absolute
  double peak_elevator_rate_rad_s = 0.0;
  double elevator_at_limit_fraction = 0.0;
  double elevator_rate_limited_fraction = 0.0;
  /// The share of the samples at which the auto-throttle's command sat on a throttle limit
  /// (idle or full; 0 without the auto-throttle): there the speed loop holds nothing.
  double throttle_saturated_fraction = 0.0;
  /// Where the linear step (step_rad) left the linear model's range (|dV| over 10 % of the
  /// trim speed or |d alpha| over 5 deg, linear_validity.hpp); the tracking figures before
  /// first_exceeded_s are the model's, after it the nonlinear check speaks.
  LinearValidity linear_validity;
  std::string note;
};

/// The checks need the settling band of `requirement` (its figures may all be unset: then a
/// check passes when theta reaches the command).
StepResponseValidation pitch_step_response(const SimulationSetup& setup,
                                           const SimulationOptions& options,
                                           const StepInfoOptions& step = {},
                                           const CommandResponseRequirement& requirement = {},
                                           double nonlinear_step_rad = deg_to_rad(1.0));

/// Runs the swept alpha perturbations on both aircraft (options.spec.scenario is replaced by
/// alpha_disturbance).
NonlinearValidation compare_nonlinear(const SimulationSetup& setup,
                                      const SimulationOptions& options, double perturbation_rad,
                                      const std::vector<double>& sweep_rad, double tolerance);

struct ValidationOptions {
  /// Sample time, sub-step, duration, limits of the simulated runs (the scenario is chosen
  /// by each check).
  SimulationOptions simulation;
  ValidationTolerances tolerances;
  double nonlinear_perturbation_rad = deg_to_rad(1.0);
  std::vector<double> sweep_perturbations_rad = {deg_to_rad(1.0), deg_to_rad(2.0), deg_to_rad(5.0),
                                                 deg_to_rad(10.0)};
  /// Start the fit from the closed-loop eigenvalues instead of the data's matrix pencil
  /// estimate (damping_estimate_test shows the fit recovers from a wrong start).
  bool fit_from_eigenvalues = false;
  StepInfoOptions step;
  /// The tracking requirements the simulated steps must meet (requirements.command_response).
  CommandResponseRequirement command_response;
  double nonlinear_step_rad = deg_to_rad(1.0);  ///< the nonlinear theta_ref step
};

/// The problem's simulation settings, elevator limits and default tolerances.
ValidationOptions validation_options(const Problem& problem);

struct ValidationResult {
  /// phugoid, short_period, nonlinear, sampled_loop and step_response all passed.
  bool passed = false;
  ModeValidation phugoid, short_period;
  NonlinearValidation nonlinear;
  SampledLoopComparison sampled_loop;
  StepResponseValidation step_response;
  ValidationTolerances tolerances;
  /// The fit behind phugoid / short_period: the continuous closed loop's free response to
  /// the alpha perturbation (exact ZOH, the four aircraft states, V scaled by 1/V0).
  DampingFit fit;
  std::string message;  ///< one line: what passed, what failed and by how much
  double time_s = 0.0;
};

/// The time-domain validation the `design` command runs on its result. Throws InputError
/// when the open loop has no trim (open.ok() false) or the options are invalid.
ValidationResult validate_design(const OpenLoopResult& open, const ControllerSpec& controller,
                                 const Gains& gains, const ValidationOptions& options);

}  // namespace morphfq
