#pragma once
// Morphing schedule synthesis over a flight envelope (MODEL.md section 10, docs/schedule.md):
// the design at every (V, h) grid point by continuation with a smoothness term, the schedule
// (lambda, rho, gains) fitted as smooth functions of (V, h) with Ceres, its verification at
// off-grid points, and a nonlinear transition flown along it with rate-limited morphing.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "morphfq/control/design.hpp"
#include "morphfq/control/gains_at_bounds.hpp"  // kPinnedTolerance
#include "morphfq/core/units.hpp"
#include "morphfq/schedule/envelope_spec.hpp"
#include "morphfq/schedule/schedule_fit.hpp"
#include "morphfq/simulation/simulation.hpp"

namespace morphfq {

struct Problem;  // morphfq/io/problem.hpp

/// The transition flown along the fitted schedule: a throttle-driven change of speed at one
/// altitude while the morphing actuators follow the schedule at their rate limit.
struct TransitionOptions {
  bool enabled = true;
  /// Altitude of the transition, m; default: the grid altitude nearest the middle of the
  /// envelope's altitude range. Must lie in the envelope's altitude range.
  std::optional<double> altitude_m;
  /// Start and end speeds, m/s; default: the envelope's lowest and highest grid speeds.
  /// Both must lie in the envelope's speed range.
  std::optional<double> speed_start_m_s, speed_end_m_s;
  double acceleration_m_s2 = 0.5;     ///< slope of the speed-reference ramp, > 0
  double settle_time_s = 60.0;        ///< flown after the ramp ends, >= 0
  double sample_time_s = 0.02;        ///< controller sample time T, > 0
  double integration_step_s = 0.005;  ///< RK4 sub-step (rounded down to divide T), > 0
  /// Speed loop: throttle = trim throttle at V_ref + Kp_V e_V + Ki_V int(e_V). With an
  /// auto-throttle in the controller the scheduled Kp_V, Ki_V are used; otherwise these.
  double speed_kp_1_m_s = 0.05;   ///< 1/(m/s), >= 0
  double speed_ki_1_m_s2 = 0.01;  ///< 1/(m s), >= 0
  ElevatorLimits elevator;        ///< position and rate limits of the elevator actuator
  /// The transition passes when it completes (no divergence, alpha within its validity
  /// limit), max |alpha - alpha_trim(V)| <= alpha_tolerance_rad and the final
  /// |V - V_end| <= final_speed_tolerance_m_s.
  double alpha_tolerance_rad = deg_to_rad(2.0);
  double final_speed_tolerance_m_s = 1.0;
};

/// Settings of the synthesis. Build with schedule_options_from_problem() and change fields.
struct ScheduleOptions {
  EnvelopeSpec envelope;  ///< ranges, grid, smoothness weight, morphing rate limit, regions
  /// The design at each grid point (objective, structure, bounds, constraints, algorithms).
  /// Its requirements.category is replaced per point by the envelope's region rule, its
  /// initial / anchor / anchor_weight / max_evaluations by the continuation.
  DesignOptions design;
  double flight_path_rad = 0.0;  ///< gamma0 at every grid point
  /// Morphing state of the first design's start, and the fixed state under
  /// design.fix_morphing (the problem's flight_condition lambda, rho).
  double lambda = 0.0, rho = 0.0;
  /// Continuation (docs/schedule.md): the first grid point is designed from scratch (global +
  /// local, first_point_evaluations), every other one by a local polish from the better of
  /// its designed neighbours (lower speed, lower altitude) with the smoothness anchor at their
  /// mean (continuation_evaluations), falling back to a global search when that polish
  /// finds no feasible design. false: every point from scratch, without anchor
  /// (independent designs, for comparison).
  bool continuation = true;
  int first_point_evaluations = 1500;  ///< >= 1
  /// The grid designs' tie-break (schedule/gain_regularisation.hpp; min_drag / min_power: in
  /// the gains stage, max_margin: in the grid design itself): the weight on the margin
  /// shortfall below required_margin + margin_reserve half a grid cell away (0: off), >= 0,
  /// and the weight on the gain effort sum (K / K_upper)^2 (0: off), >= 0. The defaults keep
  /// problems/morphing_min_drag.yaml and the default problem off their Ki box (but for 2 of
  /// the default's 45 grid points) and verifying (docs/schedule.md "The gains stage").
  double gain_neighbourhood_weight = 0.5;
  double gain_effort_weight = 0.2;
  int continuation_evaluations = 250;  ///< >= 1
  int threads = 1;                     ///< worker threads (>= 1); the result does not depend on it
  int fit_degree = 2;  ///< total degree of the fitted polynomials in normalised (V, h), [0, 6]
  /// Verification grid: each grid cell split into this many intervals per axis (2: the grid
  /// points, the edge midpoints and the cell midpoints), [1, 20].
  int verification_refinement = 2;
  /// The verification repair of a bilinear schedule (verification_repair.hpp): at most this
  /// many rounds of re-designing the gains at the corners of failing verification points,
  /// each kept only when the verification improves, [0, 10] (0: off).
  int repair_rounds = 3;
  TransitionOptions transition;
  /// Called after each grid point with (points done, total), from the worker thread that
  /// finished it, serialised by a lock. May be empty.
  std::function<void(int, int)> progress;
};

/// The problem's envelope, design, controller and requirements sections; elevator limits
/// and flight path from the problem.
ScheduleOptions schedule_options_from_problem(const Problem& problem);

/// Checks every field (and the design options); throws InputError naming the field
/// (envelope.* / schedule.* / transition.*), the value and the rule.
void validate(const ScheduleOptions& options);

/// The category the envelope rule gives a speed: approach_category below approach_speed_m_s
/// (when set), else `cruise`.
FlightCategory envelope_category(const EnvelopeSpec& envelope, FlightCategory cruise,
                                 double speed_m_s);

/// The operating point at (V, h): ISA density, the options' flight path, lambda and rho.
OperatingPoint schedule_operating_point(const ScheduleOptions& options, double speed_m_s,
                                        double altitude_m);

/// The design options at a speed: the envelope region's category, no warm start, no anchor.
DesignOptions schedule_point_options(const ScheduleOptions& options, double speed_m_s);

/// What a grid point's search works with: the aircraft and schedule_point_options, and for
/// min_drag / min_power the margin reserve r = envelope.margin_reserve (design margin >=
/// required_margin + r, trim within (1 - r) of the elevator limit). The single-point check
/// designs its independent points with the same, so that it compares like with like.
struct GridDesignSetup {
  AircraftModel model;
  DesignOptions options;
};
GridDesignSetup grid_design_setup(const AircraftModel& model, const ScheduleOptions& options,
                                  double speed_m_s);

/// One designed grid point.
struct SchedulePoint {
  int speed_index = 0, altitude_index = 0;
  double speed_m_s = 0.0, altitude_m = 0.0, density_kg_m3 = 0.0;
  FlightCategory category = FlightCategory::B;
  DesignPoint design;     ///< the designed lambda, rho and gains
  bool feasible = false;  ///< a Level-1 design meeting every constraint
  int level = 4;          ///< FQ level of the design (4: worse than Level 3)
  double margin = 0.0;    ///< design margin (design.hpp); NaN when the design does not trim
  std::string limiting;   ///< what sets the margin
  /// When not feasible: the requirement it misses ("trim", "stability", an FQ check name,
  /// "loop_margins", "required_margin") and its rule with what was reached.
  std::string failed_requirement, failed_requirement_text;
  /// "global" (from scratch), "continuation" (local polish from a neighbour) or
  /// "continuation+global" (the polish failed; a global search followed); "+repair" appended
  /// when the verification repair re-designed its gains.
  std::string start;
  /// Designed gains at a bound of the search (within kPinnedTolerance of the bound range):
  /// the optimum may lie beyond it.
  std::vector<std::string> pinned_gains;
  int evaluations = 0;
  double penalised = 0.0;  ///< the search's penalised objective at the design (with anchor)
  bool trimmed = false;
  Trim trim;
  StateSpace open_loop;           ///< A (4 x 4), B (4 x 2) at the design; empty when untrimmed
  Eigen::MatrixXd closed_loop_A;  ///< n x n closed-loop A (closed_loop.hpp state order)
  std::vector<std::string> closed_loop_states;
};

/// A scheduled quantity and its bounds: the fitted value is clamped into [lower, upper].
struct ScheduledQuantity {
  std::string name;  ///< "lambda", "rho", "Kp", "Ki", "Kd", "Kq", "Kp_V", "Ki_V"
  double lower = 0.0, upper = 0.0;
};

/// The gains of `design` that options.design searched (not fixed) and that lie at a bound.
std::vector<std::string> pinned_gains(const DesignPoint& design, const ScheduleOptions& options);

/// The value of a scheduled quantity (by its ScheduledQuantity name) in a design, and a
/// reference to it. Both throw std::invalid_argument for an unknown name.
double scheduled_value(const DesignPoint& design, const std::string& name);
double& scheduled_value(DesignPoint& design, const std::string& name);

/// The schedule as functions of the normalised variables v = (V - speed_offset)/speed_scale
/// and h = (altitude - altitude_offset)/altitude_scale (each in [0, 1] over the envelope; a
/// scale is 1 when its range is a single value).
struct ScheduleFit {
  bool ok = false;
  std::string message;  ///< why there is no fit (too few Level-1 points, ...)
  /// What evaluate() flies. polynomial: the surfaces. bilinear: the grid designs (`table`)
  /// interpolated bilinearly in each grid cell; the surfaces are still fitted and reported
  /// (their residuals say how far one smooth polynomial is from the designs).
  ScheduleForm form = ScheduleForm::polynomial;
  std::vector<double> grid_speeds_m_s, grid_altitudes_m;  ///< bilinear: the grid
  /// bilinear: per quantity, its designed value at every grid point (altitude-major).
  std::vector<std::vector<double>> table;
  int degree = 2;
  int points_used = 0;  ///< the feasible grid points the surfaces were fitted to
  double speed_offset_m_s = 0.0, speed_scale_m_s = 1.0;
  double altitude_offset_m = 0.0, altitude_scale_m = 1.0;
  std::vector<std::string> terms;  ///< monomials in v and h, shared by all surfaces
  std::vector<ScheduledQuantity> quantities;
  std::vector<PolynomialFit2D> surfaces;  ///< one per quantity
  Gains base_gains;  ///< the gains the structure does not use (design.controller.gains)
  /// Per quantity: (V, h) of its largest residual.
  std::vector<double> max_residual_speed_m_s, max_residual_altitude_m;

  /// The scheduled design at (V, h) (the surfaces or the bilinear interpolation, by form; a
  /// point outside the grid takes its nearest cell), each quantity clamped into its bounds; `clamped`
  /// (optional) receives the names of those the clamp moved by more than 1e-6 of their
  /// bound range (smaller moves are rounding of a fit through values at a bound).
  /// Precondition: ok.
  DesignPoint evaluate(double speed_m_s, double altitude_m,
                       std::vector<std::string>* clamped = nullptr) const;
};

/// The fitted schedule evaluated at one verification point.
struct VerificationPoint {
  double speed_m_s = 0.0, altitude_m = 0.0;
  FlightCategory category = FlightCategory::B;
  bool on_grid = false;              ///< a grid point (the fit, not the design, is evaluated)
  DesignPoint scheduled;             ///< the clamped fitted values
  std::vector<std::string> clamped;  ///< quantities the clamp changed
  bool feasible = false;             ///< meets every design constraint (Level 1, stable, margins)
  int level = 4;
  double margin = 0.0;  ///< design margin; NaN when the scheduled design does not trim
  std::string requirement, requirement_text;  ///< the failed one, when not feasible
};

struct Verification {
  bool ran = false;  ///< false when there is no fit
  int refinement = 2;
  std::vector<VerificationPoint> points;
  int failures = 0;
  int clamped_points = 0;
  double min_margin = 0.0;    ///< smallest margin of the points that trim
  int min_margin_index = -1;  ///< -1: no point trims
  bool passed() const { return ran && failures == 0; }
};

/// Samples of the transition at the controller instants t_k = k T, absolute values.
struct TransitionHistory {
  std::vector<double> t, speed_ref_m_s, speed_m_s, alpha_rad, alpha_trim_rad, q_rad_s, theta_rad,
      theta_ref_rad, elevator_rad, throttle, lambda, lambda_command, rho, rho_command;
  std::vector<std::vector<double>> gains;  ///< per scheduled gain (TransitionResult::gain_names)
  std::size_t size() const { return t.size(); }
};

struct TransitionResult {
  bool ran = false;
  std::string message;
  double altitude_m = 0.0, speed_start_m_s = 0.0, speed_end_m_s = 0.0, duration_s = 0.0;
  SimulationStatus status = SimulationStatus::completed;
  double max_alpha_deviation_rad = 0.0;  ///< max |alpha - alpha_trim(V, lambda, rho)|
  double max_abs_q_rad_s = 0.0;
  double final_speed_error_m_s = 0.0;  ///< V(end) - speed_end
  double max_lambda_rate_1_s = 0.0, max_rho_rate_1_s = 0.0;
  double elevator_saturated_fraction = 0.0;  ///< of the samples, command at the travel limit
  double throttle_saturated_fraction = 0.0;
  int trim_failures = 0;  ///< samples where the reference trim failed (the last one was held)
  std::vector<std::string> gain_names;
  TransitionHistory history;
  bool diverged() const { return status != SimulationStatus::completed; }
  bool passed = false;  ///< see TransitionOptions
};

/// What the verification repair did (ScheduleOptions::repair_rounds).
struct ScheduleRepair {
  int rounds = 0;                  ///< rounds kept (each improved the verification)
  int points = 0;                  ///< grid designs whose gains a kept round re-designed
  int failures_before = 0;         ///< verification failures before the first round
  double min_margin_before = 0.0;  ///< the verification's smallest margin before it
  int evaluations = 0;             ///< candidate evaluations of every round, kept or not
  double time_s = 0.0;
  bool ran() const { return evaluations > 0; }
};

struct ScheduleResult {
  std::vector<double> speeds_m_s, altitudes_m;  ///< the grid
  /// Altitude-major: index = altitude_index * speeds + speed_index.
  std::vector<SchedulePoint> points;
  ScheduleFit fit;
  Verification verification;  ///< of the schedule flown (after the repair, when it ran)
  ScheduleRepair repair;
  TransitionResult transition;
  bool transition_enabled = true;  ///< options.transition.enabled
  int threads = 1;
  /// Wall time of the grid designs, the fit, the verification, the transition and in all.
  /// (repair.time_s is counted in verification_time_s.)
  double design_time_s = 0.0, fit_time_s = 0.0, verification_time_s = 0.0, transition_time_s = 0.0,
         total_time_s = 0.0;
  int evaluations = 0;  ///< candidate evaluations of the grid designs

  const SchedulePoint& at(int speed_index, int altitude_index) const {
    return points[static_cast<std::size_t>(altitude_index) * speeds_m_s.size() +
                  static_cast<std::size_t>(speed_index)];
  }
  int feasible_points() const;
  /// Every grid point has a Level-1 design, the verification passed and the transition
  /// (when enabled) passed.
  bool passed() const;
  /// One line: how many points are Level 1, verification failures, transition verdict.
  std::string summary() const;
};

/// The grid of the envelope: n values from lower to upper (n = 1: the lower end).
std::vector<double> envelope_axis(double lower, double upper, int n);

/// The verification's finer grid: each grid cell split into verification_refinement intervals
/// per axis, (speed_points - 1) r + 1 speeds and (altitude_points - 1) r + 1 altitudes; point
/// k of Verification::points is (speeds[k % speeds.size()], altitudes[k / speeds.size()]).
struct VerificationAxes {
  std::vector<double> speeds_m_s, altitudes_m;
};
VerificationAxes verification_axes(const ScheduleOptions& o);

/// Designs every grid point (continuation, threads), fits the schedule, verifies it and
/// flies the transition. Validates the options (InputError). Physics never throws: a grid
/// point without a Level-1 design, a missing fit or a diverged transition is in the result.
ScheduleResult synthesize_schedule(const AircraftModel& model, const ScheduleOptions& options);

/// Only the grid designs (the first stage of synthesize_schedule).
std::vector<SchedulePoint> design_schedule_grid(const AircraftModel& model,
                                                const ScheduleOptions& options);

/// Fits the feasible grid points (the second stage).
ScheduleFit fit_schedule(const std::vector<SchedulePoint>& points, const ScheduleOptions& options);

/// Evaluates the fit on the refined grid (the third stage).
Verification verify_schedule(const AircraftModel& model, const ScheduleFit& fit,
                             const ScheduleOptions& options);

/// The verification repair (verification_repair.hpp, options.repair_rounds) of the fitted
/// and verified `result` (the third stage's end): replaces result.points, fit and
/// verification by the repaired ones when a round improved the verification, and fills
/// result.repair. Does nothing but record the verification when it passed, the fit is not
/// bilinear or repair_rounds is 0.
void repair_schedule(const AircraftModel& model, const ScheduleOptions& options,
                     ScheduleResult& result);

/// Flies the transition along the fit (the fourth stage). Precondition: fit.ok.
TransitionResult simulate_transition(const AircraftModel& model, const ScheduleFit& fit,
                                     const ScheduleOptions& options);

/// Sum over neighbouring grid pairs of |d lambda| + |d rho| + sum_gains |d K| / (K_upper -
/// K_lower) (each gain normalised by its bound range): how far the schedule jumps.
double schedule_roughness(const std::vector<SchedulePoint>& points, int speeds, int altitudes,
                          const ScheduleOptions& options);

}  // namespace morphfq
