#include "morphfq/schedule/schedule.hpp"
#include "morphfq/io/problem.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/not_a_number.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/model/atmosphere.hpp"
#include "morphfq/model/longitudinal_equations.hpp"
#include "morphfq/model/trim.hpp"
#include "morphfq/schedule/gain_regularisation.hpp"
#include "morphfq/schedule/verification_repair.hpp"
#include "morphfq/simulation/actuator.hpp"
#include "morphfq/simulation/discrete_pid.hpp"

namespace morphfq {

namespace {

using Clock = std::chrono::steady_clock;

// A fitted value counts as clamped when the clamp moves it by more than this fraction of its
// bound range: a least-squares fit through values at a bound reproduces them only to ~1e-7.
constexpr double kClampTolerance = 1e-6;
// Limits that keep a mistyped option from running for hours.
constexpr int kMaxThreads = 256;
constexpr int kMaxFitDegree = 6;
constexpr int kMaxRefinement = 20;
constexpr int kMaxRepairRounds = 10;
constexpr double kMaxTransitionSamples = 1e6;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string format(const char* pattern, double a, double b = 0.0, double c = 0.0) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, pattern, a, b, c);
  return buffer;
}

// ---------------------------------------------------------------------------------------
// Scheduled quantities.

// The gains the structure uses, in the design's order (the gain table's), without the
// reference-path terms (b, c, Tf_s) that the bounds hold fixed: nothing to schedule.
std::vector<GainInfo> structure_gains(const ControllerSpec& controller) {
  std::vector<GainInfo> gains;
  for (const GainInfo& g : kGainTable) {
    const GainBounds& b = controller.*(g.bounds);
    if (!g.effort && b.lower == b.upper) continue;
    if (gain_in_use(g, controller)) gains.push_back(g);
  }
  return gains;
}

// lambda, rho, then the structure's gains, with the bounds the design searched (a fixed
// quantity has lower == upper == its fixed value).
std::vector<ScheduledQuantity> scheduled_quantities(const ScheduleOptions& o) {
  const DesignOptions& d = o.design;
  std::vector<ScheduledQuantity> q;
  if (d.fix_morphing) {
    q.push_back({"lambda", o.lambda, o.lambda});
    q.push_back({"rho", o.rho, o.rho});
  } else {
    q.push_back({"lambda", d.lambda_lower, d.lambda_upper});
    q.push_back({"rho", d.rho_lower, d.rho_upper});
  }
  for (const GainInfo& g : structure_gains(d.controller)) {
    const GainBounds& b = d.controller.*(g.bounds);
    const double fixed = d.controller.gains.*(g.gain);
    if (d.fix_gains) {
      q.push_back({std::string(g.name), fixed, fixed});
    } else {
      q.push_back({std::string(g.name), b.lower, b.upper});
    }
  }
  return q;
}

// The scheduled quantity `name` of a design (const or not).
template <typename Point>
auto& quantity_slot(Point& p, const std::string& name) {
  if (name == "lambda") return p.lambda;
  if (name == "rho") return p.rho;
  if (const GainInfo* g = find_gain(name)) return p.gains.*(g->gain);
  throw std::invalid_argument("schedule: unknown scheduled quantity '" + name + "'");
}

// ---------------------------------------------------------------------------------------
// Parallel loops.

// Runs work(k) for k in [0, count) on up to `threads` threads; the first exception is
// rethrown after all threads joined. Which thread runs which k does not matter: every work
// item writes only its own result.
template <typename Work>
void for_each_parallel(int count, int threads, const Work& work) {
  threads = std::min(threads, count);
  if (threads <= 1) {
    for (int k = 0; k < count; ++k) work(k);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads));
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      try {
        for (int k = next++; k < count; k = next++) work(k);
      } catch (...) {
        errors[static_cast<std::size_t>(t)] = std::current_exception();
        next = count;
      }
    });
  }
  for (std::thread& thread : pool) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

// ---------------------------------------------------------------------------------------
// Grid designs.

// The global algorithm of a search from scratch, and the local one of a polish.
std::string global_algorithm(const DesignOptions& d) {
  return d.algorithm == "none" ? std::string("GN_DIRECT_L") : d.algorithm;
}
std::string local_algorithm(const DesignOptions& d) {
  return d.local == "none" ? std::string("LN_COBYLA") : d.local;
}

void fill_point(SchedulePoint& s, const DesignResult& r) {
  s.design = r.design;
  s.feasible = r.feasible;
  s.level = r.best_level;
  s.trimmed = r.open_loop.ok();
  s.margin = s.trimmed ? r.margin : kNaN;  // no trim, no margin (failed_requirement says why)
  s.limiting = r.limiting;
  s.failed_requirement = r.failed_requirement;
  s.failed_requirement_text = r.failed_requirement_text;
  s.penalised = r.evaluation.penalised;
  s.trim = r.open_loop.trim.trim;
  if (s.trimmed) {
    s.open_loop = r.open_loop.model.state_space();
    s.closed_loop_A = r.closed_loop.system.A;
    s.closed_loop_states = r.closed_loop.system.states;
  } else {
    s.open_loop = StateSpace{};
    s.closed_loop_A.resize(0, 0);
    s.closed_loop_states.clear();
  }
}

// True when `a` is the better design result: feasible first, then the lower penalised value.
bool better(const DesignResult& a, const DesignResult& b) {
  if (a.feasible != b.feasible) return a.feasible;
  return a.evaluation.penalised < b.evaluation.penalised;
}

// A gains stage's options: `base` with the largest design margin as objective, the morphing
// fixed at `initial`'s, and a local polish from `initial` on the continuation's budget.
DesignOptions gains_stage_options(DesignOptions base, const DesignPoint& initial,
                                  const ScheduleOptions& o) {
  base.objective = DesignObjective::max_margin;
  base.fix_morphing = true;
  base.initial = initial;
  base.algorithm = "none";
  base.local = local_algorithm(o.design);
  base.max_evaluations = o.continuation_evaluations;
  return base;
}

// min_drag / min_power: the objective depends on the morphing state only (the trim), so
// every Level-1 gain set at the least-drag shape is optimal. Of those the schedule takes the
// gains of the largest design margin (a local max_margin search over the gains at the
// designed lambda, rho, anchored at the neighbours' gains): a schedule fitted through them
// keeps its margin between the grid points, where gains on the margin floor would not. The
// tie-break (gain_regularisation.hpp) keeps the margin half a cell away and the gains small;
// the stage's result replaces the shape's gains when it keeps the grid floor and scores no
// worse by the stage's own penalised objective.
DesignResult most_margin_gains(const AircraftModel& model, const ScheduleOptions& o,
                               const OperatingPoint& base, DesignResult shape,
                               const DesignPoint& anchor, double anchor_weight,
                               const std::vector<const SchedulePoint*>& designed,
                               int& evaluations) {
  OperatingPoint point = base;
  point.lambda = shape.design.lambda;
  point.rho = shape.design.rho;
  DesignOptions g =
      gains_stage_options(schedule_point_options(o, point.speed_m_s), shape.design, o);
  if (anchor_weight > 0.0) {
    g.anchor = anchor;
    g.anchor_weight = anchor_weight;
  }
  g.extra_penalty = gain_stage_penalty(model, o, g, point, designed, &evaluations);
  DesignResult gains = design_controller(model, point, g);
  evaluations += gains.optimizer.evaluations;
  const double floor = o.design.required_margin + o.envelope.margin_reserve;
  const double shape_value = evaluate_candidate(model, g, point, shape.design).penalised;
  if (!gains.feasible || gains.margin < floor || gains.evaluation.penalised > shape_value) {
    return shape;
  }
  // Reported as the performance design it is (objective, drag) with the better gains.
  gains.objective = shape.objective;
  gains.evaluation.objective = shape.evaluation.objective;
  return gains;
}

// Whether the gains stage can finish a shape design: a feasible one, or one that trims and
// misses only the margin floor (the local search can end a round-off below it at a corner of
// the envelope), which the gains stage may lift; it keeps the shape when it cannot.
bool gains_can_finish(const DesignResult& shape) {
  return shape.feasible ||
         (shape.open_loop.ok() && shape.failed_requirement == "required_margin");
}

// A second continuation start for min_drag / min_power, tried when the first ends without a
// Level-1 design: the margin is flat in some gains (Ki), so the gains stage can carry a gain
// from the neighbour to where it no longer keeps the margin here. First the gains of the most
// margin at the warm start's shape (a local max_margin search with the morphing fixed), then
// the least-drag shape again from them.
DesignResult restart_with_new_gains(const AircraftModel& model, const OperatingPoint& point,
                                    const DesignOptions& continuation, int& evaluations) {
  OperatingPoint shape = point;
  shape.lambda = continuation.initial->lambda;
  shape.rho = continuation.initial->rho;
  DesignOptions g = continuation;
  g.objective = DesignObjective::max_margin;
  g.fix_morphing = true;
  const DesignResult gains = design_controller(model, shape, g);
  evaluations += gains.optimizer.evaluations;
  DesignOptions again = continuation;
  again.initial = gains.design;
  DesignResult result = design_controller(model, point, again);
  evaluations += result.optimizer.evaluations;
  return result;
}

// The continuation's start from the designed neighbours: the warm start (the neighbour design
// that does best here; ties: the first, lower speed) and the smoothness anchor with its weight.
struct ContinuationStart {
  DesignPoint initial, anchor;
  double anchor_weight = 0.0;
};

ContinuationStart continuation_start(const AircraftModel& model, const ScheduleOptions& o,
                                     const DesignOptions& d, const OperatingPoint& point,
                                     const std::vector<const SchedulePoint*>& usable) {
  ContinuationStart start{usable.front()->design, usable.front()->design, 0.0};
  double best = std::numeric_limits<double>::infinity();
  for (const SchedulePoint* n : usable) {
    const double value = evaluate_candidate(model, d, point, n->design).penalised;
    if (value < best) {
      best = value;
      start.initial = n->design;
    }
  }
  // Smoothness: w * sum_n ||u - u_n||^2 = (w * count) * ||u - mean||^2 + constant (u are the
  // normalised design variables, an affine map of the values, so the mean carries over).
  if (usable.size() > 1) {
    for (const ScheduledQuantity& q : scheduled_quantities(o)) {
      double sum = 0.0;
      for (const SchedulePoint* n : usable) sum += scheduled_value(n->design, q.name);
      scheduled_value(start.anchor, q.name) = sum / static_cast<double>(usable.size());
    }
  }
  start.anchor_weight = o.envelope.smoothness_weight * static_cast<double>(usable.size());
  return start;
}

// A grid design. max_margin: the margin is the design's own objective, so the gains stage's
// tie-break (gain_regularisation.hpp) is its extra penalty, the morphing free (the half-cell
// points fly the candidate's shape): without it Ki walks to its box bound and neighbouring
// designs end on either side of the mode-naming switches (docs/schedule.md). The first grid
// point (no designed neighbour) is designed without it and then polished locally with it. The
// tie-broken design is kept when it is Level 1 with margin >= required_margin + margin_reserve
// at the grid point, else the design without it (on a coarse grid the half-cell points are
// far and hard to keep). min_drag / min_power: the plain design (their gains stage carries
// the tie-break).
DesignResult grid_design(const AircraftModel& model, const ScheduleOptions& o, DesignOptions d,
                         const OperatingPoint& point,
                         const std::vector<const SchedulePoint*>& designed, int& evaluations) {
  const auto plain_design = [&](const DesignOptions& options) {
    DesignResult r = design_controller(model, point, options);
    evaluations += r.optimizer.evaluations;
    return r;
  };
  if (performance_objective(o.design.objective)) return plain_design(d);
  std::optional<DesignResult> plain;
  if (designed.empty()) {
    plain = plain_design(d);
    if (!plain->feasible) return *plain;
    d.initial = plain->design;
    d.algorithm = "none";
    d.local = local_algorithm(o.design);
    d.max_evaluations = o.continuation_evaluations;
  }
  int half_cell_evaluations = 0;
  DesignOptions tie_break = d;
  tie_break.extra_penalty =
      gain_stage_penalty(model, o, tie_break, point, designed, &half_cell_evaluations);
  DesignResult tie_broken = design_controller(model, point, tie_break);
  evaluations += tie_broken.optimizer.evaluations + half_cell_evaluations;
  if (tie_broken.feasible &&
      tie_broken.margin >= o.design.required_margin + o.envelope.margin_reserve) {
    return tie_broken;
  }
  if (!plain) plain = plain_design(d);
  return better(*plain, tie_broken) ? *plain : tie_broken;
}

// Designs one grid point. `neighbours` are the already designed lower-speed and
// lower-altitude neighbours (continuation); empty: from scratch.
SchedulePoint design_grid_point(const AircraftModel& aircraft, const ScheduleOptions& o, int i,
                                int j, double speed_m_s, double altitude_m,
                                const std::vector<const SchedulePoint*>& neighbours) {
  GridDesignSetup setup = grid_design_setup(aircraft, o, speed_m_s);
  const AircraftModel& model = setup.model;
  DesignOptions& d = setup.options;
  SchedulePoint s;
  s.speed_index = i;
  s.altitude_index = j;
  s.speed_m_s = speed_m_s;
  s.altitude_m = altitude_m;
  const OperatingPoint point = schedule_operating_point(o, speed_m_s, altitude_m);
  s.density_kg_m3 = point.density_kg_m3;
  s.category = d.requirements.category;

  std::vector<const SchedulePoint*> usable;
  for (const SchedulePoint* n : neighbours) {
    if (n && n->feasible) usable.push_back(n);
  }
  if (usable.empty()) {
    d.algorithm = global_algorithm(o.design);
    d.max_evaluations = o.first_point_evaluations;
    s.start = "global";
    DesignResult result = grid_design(model, o, d, point, usable, s.evaluations);
    if (performance_objective(o.design.objective) && gains_can_finish(result)) {
      const DesignPoint own = result.design;  // no neighbours: nothing to anchor to
      result = most_margin_gains(model, o, point, std::move(result), own, 0.0, {}, s.evaluations);
    }
    fill_point(s, result);
    s.pinned_gains = pinned_gains(s.design, o);
    return s;
  }

  const auto [initial, anchor, anchor_weight] = continuation_start(model, o, d, point, usable);
  const bool performance = performance_objective(o.design.objective);
  d.initial = initial;
  // A performance objective sets the morphing state: a smoothness anchor on it would hold the
  // schedule at the neighbour's shape against the drag (its penalty is orders of magnitude
  // larger than the scaled drag differences), so only the gains stage below is anchored.
  if (!performance) {
    d.anchor = anchor;
    d.anchor_weight = anchor_weight;
  }
  d.algorithm = "none";
  d.local = local_algorithm(o.design);
  d.max_evaluations = o.continuation_evaluations;
  s.start = "continuation";
  DesignResult result = grid_design(model, o, d, point, usable, s.evaluations);
  if (!result.feasible && performance) {
    DesignResult restarted = restart_with_new_gains(model, point, d, s.evaluations);
    if (better(restarted, result)) result = std::move(restarted);
    s.start = "continuation+gains";
  }
  if (!result.feasible) {
    d.algorithm = global_algorithm(o.design);
    d.max_evaluations = o.first_point_evaluations;
    DesignResult global = grid_design(model, o, d, point, usable, s.evaluations);
    if (better(global, result)) result = std::move(global);
    s.start = "continuation+global";
  }
  if (performance && gains_can_finish(result)) {
    result =
        most_margin_gains(model, o, point, std::move(result), anchor, anchor_weight, usable,
                          s.evaluations);
  }
  fill_point(s, result);
  s.pinned_gains = pinned_gains(s.design, o);
  return s;
}

// ---------------------------------------------------------------------------------------
// Verification.

// The requirement a candidate fails and its rule, with what was reached.
void explain_candidate(const CandidateEvaluation& e, const AircraftModel& model,
                       const DesignOptions& d, const OperatingPoint& base, std::string& name,
                       std::string& text) {
  OperatingPoint point = base;
  point.lambda = e.point.lambda;
  point.rho = e.point.rho;
  if (!e.trimmed) {
    name = "trim";
    text = trim_aircraft(model.at(point.lambda, point.rho), point).message;
    return;
  }
  if (!e.stable) {
    name = "stability";
    // |Re| below 1e-9 1/s is the rounding of a pole at s = 0: printed as 0.
    text = format("every closed-loop eigenvalue with Re <= -%.4g 1/s; slowest Re = %.4g 1/s",
                  d.min_decay_rate_1_s, std::abs(e.max_real_part) < 1e-9 ? 0.0 : e.max_real_part);
    return;
  }
  if (!e.level1) {
    const OpenLoopResult open = evaluate_open_loop(model, point, d.requirements);
    const ClosedLoopResult cl =
        evaluate_closed_loop(open, d.controller, e.point.gains, d.requirements);
    const QualityCheck* worst = nullptr;
    for (const QualityCheck* c : cl.qualities.required()) {
      if (c->level > 1 && (!worst || c->margin < worst->margin)) worst = c;
    }
    if (worst) {
      name = worst->name;
      text = worst->requirement() + format("; got %.4g (Level %.0f)", worst->value, worst->level);
      return;
    }
  }
  if (!e.loop_margins_met) {
    name = "loop_margins";
    text = format(
               "|GM| >= %.3g dB and |PM| >= %.3g deg at the elevator actuator input "
               "(MIL-F-9490D); got GM %.3g dB",
               d.min_gain_margin_db, d.min_phase_margin_deg, e.gain_margin_db) +
           format(", PM %.3g deg", e.phase_margin_deg);
    return;
  }
  if (auto further = further_requirement_failure(e, d, "got")) {
    std::tie(name, text) = *further;
    return;
  }
  name = "required_margin";
  text = format(
      "design margin >= %.3g (design.required_margin: the smallest normalised margin "
      "over every requirement); got %.4g",
      d.required_margin, e.margin);
}

// ---------------------------------------------------------------------------------------
// Transition.

// The augmented state [V, alpha, q, theta, elevator] of the transition.
using TransitionState = std::array<double, 5>;

// One sub-step of the transition through the simulation's elevator actuator (the command
// and throttle held): actuator_step gives its exact path, actuated_rk4_step flies the aircraft
// (RK4) on it.
TransitionState transition_step(const PlantParameters& plant, double density,
                                const TransitionState& z, double elevator_command, double throttle,
                                const ElevatorActuator& actuator, double h) {
  const auto f = [&](const std::array<double, 4>& x, double elevator, double) {
    return longitudinal_state_derivative(plant, density, x, {elevator, throttle});
  };
  const ActuatorStep path = actuator_step(actuator, z[4], elevator_command, h);
  const ActuatedState next = actuated_rk4_step(f, {z[0], z[1], z[2], z[3]}, z[4], elevator_command,
                                               path, actuator.time_constant_s, 0.0, h);
  return {next.x[0], next.x[1], next.x[2], next.x[3], next.elevator};
}

// A sampled PI(D) whose gains change every sample: one DiscretePid given the current gains
// (set_gains: the integral, already times Ki, is kept) and output limits before each sample;
// the first sample starts it from its own error and rate, so there is no first-sample step.
class ScheduledPid {
 public:
  explicit ScheduledPid(double sample_time_s) : pid_({}, DiscretePidOptions{sample_time_s}) {}

  DiscretePidOutput update(const DiscretePidGains& gains, double error, double rate,
                           double output_min, double output_max) {
    pid_.set_gains(gains);
    pid_.set_output_limits(output_min, output_max);
    if (!started_) pid_.reset(error, rate, 0.0);
    started_ = true;
    return pid_.update(error, rate);
  }

 private:
  DiscretePid pid_;
  bool started_ = false;
};

double default_transition_altitude(const ScheduleOptions& o) {
  const EnvelopeSpec& e = o.envelope;
  const std::vector<double> altitudes =
      envelope_axis(e.altitude_min_m, e.altitude_max_m, e.altitude_points);
  const double middle = 0.5 * (e.altitude_min_m + e.altitude_max_m);
  double best = altitudes.front();
  for (double h : altitudes) {
    if (std::abs(h - middle) < std::abs(best - middle) - 1e-9) best = h;
  }
  return best;
}

bool within(double value, double lower, double upper) {
  return value >= lower - 1e-9 && value <= upper + 1e-9;
}

}  // namespace

// -----------------------------------------------------------------------------------------

OperatingPoint schedule_operating_point(const ScheduleOptions& o, double speed_m_s,
                                        double altitude_m) {
  OperatingPoint p;
  p.speed_m_s = speed_m_s;
  p.altitude_m = altitude_m;
  p.flight_path_rad = o.flight_path_rad;
  p.lambda = o.lambda;
  p.rho = o.rho;
  p.density_kg_m3 = isa_troposphere(altitude_m).density_kg_m3;
  return p;
}

DesignOptions schedule_point_options(const ScheduleOptions& o, double speed_m_s) {
  DesignOptions d = o.design;
  d.requirements.category =
      envelope_category(o.envelope, o.design.requirements.category, speed_m_s);
  d.initial.reset();
  d.anchor.reset();
  d.anchor_weight = 0.0;
  return d;
}

GridDesignSetup grid_design_setup(const AircraftModel& model, const ScheduleOptions& o,
                                  double speed_m_s) {
  GridDesignSetup setup{model, schedule_point_options(o, speed_m_s)};
  if (!performance_objective(o.design.objective)) return setup;
  // The margin above the floor: the verification judges the schedule against required_margin
  // alone. The reserve on the trim travel: the least-drag shape often trims near the elevator
  // limit (large span at low speed), and the schedule between two such designs would need a
  // little more elevator than either.
  setup.options.required_margin += o.envelope.margin_reserve;
  setup.model.limits.elevator_limit_rad *= 1.0 - o.envelope.margin_reserve;
  return setup;
}

std::vector<std::string> pinned_gains(const DesignPoint& design, const ScheduleOptions& o) {
  std::vector<std::string> pinned;
  for (const GainAtBound& g : gains_at_bounds(design, o.design)) pinned.push_back(g.gain);
  return pinned;
}

double& scheduled_value(DesignPoint& design, const std::string& name) {
  return quantity_slot(design, name);
}

double scheduled_value(const DesignPoint& design, const std::string& name) {
  return quantity_slot(design, name);
}

FlightCategory envelope_category(const EnvelopeSpec& envelope, FlightCategory cruise,
                                 double speed_m_s) {
  if (envelope.approach_speed_m_s && speed_m_s < *envelope.approach_speed_m_s) {
    return envelope.approach_category;
  }
  return cruise;
}

VerificationAxes verification_axes(const ScheduleOptions& o) {
  const EnvelopeSpec& e = o.envelope;
  const int r = o.verification_refinement;
  return {envelope_axis(e.speed_min_m_s, e.speed_max_m_s, (e.speed_points - 1) * r + 1),
          envelope_axis(e.altitude_min_m, e.altitude_max_m, (e.altitude_points - 1) * r + 1)};
}

std::vector<double> envelope_axis(double lower, double upper, int n) {
  std::vector<double> axis(static_cast<std::size_t>(std::max(n, 1)), lower);
  for (int k = 1; k < n; ++k) {
    axis[static_cast<std::size_t>(k)] = lower + (upper - lower) * k / (n - 1);
  }
  if (n > 1) axis.back() = upper;
  return axis;
}

ScheduleOptions schedule_options_from_problem(const Problem& problem) {
  ScheduleOptions o;
  o.envelope = problem.envelope;
  o.design = design_options_from_problem(problem);
  o.flight_path_rad = problem.flight_condition.flight_path_rad;
  o.lambda = problem.flight_condition.lambda;
  o.rho = problem.flight_condition.rho;
  o.transition.elevator = problem.elevator;
  o.transition.sample_time_s = problem.simulation.sample_time_s;
  o.transition.integration_step_s = problem.simulation.integration_step_s;
  return o;
}

namespace {

// The rule a field breaks: InputError naming the field, the value and the rule.
[[noreturn]] void fail_schedule_field(const std::string& field, double value,
                                      const std::string& rule) {
  throw InputError(field + ": " + rule + " (got " + format("%.6g", value) + ")");
}

// Every envelope.* field.
void validate_envelope(const EnvelopeSpec& e) {
  const auto fail = fail_schedule_field;
  if (!(e.speed_min_m_s > 0.0) || !std::isfinite(e.speed_min_m_s)) {
    fail("envelope.speed_range_m_s lower", e.speed_min_m_s, "must be a finite speed > 0");
  }
  if (!std::isfinite(e.speed_max_m_s) || e.speed_max_m_s < e.speed_min_m_s) {
    fail("envelope.speed_range_m_s upper", e.speed_max_m_s,
         "must be finite and >= the lower speed");
  }
  if (!(e.altitude_min_m >= 0.0 && e.altitude_max_m <= kIsaTropopause_m)) {
    fail("envelope.altitude_range_m", e.altitude_min_m < 0.0 ? e.altitude_min_m : e.altitude_max_m,
         "must lie within the ISA troposphere [0, 11000] m");
  }
  if (e.altitude_max_m < e.altitude_min_m) {
    fail("envelope.altitude_range_m upper", e.altitude_max_m, "must be >= the lower altitude");
  }
  if (e.speed_points < 1 || e.speed_points > 101)
    fail("envelope.grid speeds", e.speed_points, "must lie in [1, 101]");
  if (e.altitude_points < 1 || e.altitude_points > 101) {
    fail("envelope.grid altitudes", e.altitude_points, "must lie in [1, 101]");
  }
  if (!(e.smoothness_weight >= 0.0) || !std::isfinite(e.smoothness_weight)) {
    fail("envelope.smoothness_weight", e.smoothness_weight, "must be a finite number >= 0");
  }
  if (!(e.morphing_rate_limit_1_s > 0.0) || !std::isfinite(e.morphing_rate_limit_1_s)) {
    fail("envelope.morphing_rate_limit_1_s", e.morphing_rate_limit_1_s,
         "must be a finite number > 0");
  }
  if (!(e.margin_reserve >= 0.0 && e.margin_reserve <= 1.0)) {
    fail("envelope.margin_reserve", e.margin_reserve, "must lie in [0, 1]");
  }
  if (e.approach_speed_m_s &&
      !(*e.approach_speed_m_s > 0.0 && std::isfinite(*e.approach_speed_m_s))) {
    fail("envelope.approach_speed_m_s", *e.approach_speed_m_s, "must be a finite speed > 0");
  }
}

// Every transition.* field (only checked when the transition is flown).
void validate_transition(const TransitionOptions& t, const EnvelopeSpec& e) {
  const auto fail = fail_schedule_field;
  if (t.altitude_m && !within(*t.altitude_m, e.altitude_min_m, e.altitude_max_m)) {
    fail("transition.altitude_m", *t.altitude_m,
         "must lie in the envelope's altitude range " +
             format("[%g, %g] m", e.altitude_min_m, e.altitude_max_m));
  }
  for (const auto& [field, speed] : {std::pair{"transition.speed_start_m_s", t.speed_start_m_s},
                                     std::pair{"transition.speed_end_m_s", t.speed_end_m_s}}) {
    if (speed && !within(*speed, e.speed_min_m_s, e.speed_max_m_s)) {
      fail(field, *speed,
           "must lie in the envelope's speed range " +
               format("[%g, %g] m/s", e.speed_min_m_s, e.speed_max_m_s));
    }
  }
  if (!(t.acceleration_m_s2 > 0.0) || !std::isfinite(t.acceleration_m_s2)) {
    fail("transition.acceleration_m_s2", t.acceleration_m_s2, "must be a finite number > 0");
  }
  if (!(t.settle_time_s >= 0.0) || !std::isfinite(t.settle_time_s)) {
    fail("transition.settle_time_s", t.settle_time_s, "must be a finite number >= 0");
  }
  if (!(t.sample_time_s > 0.0) || !std::isfinite(t.sample_time_s)) {
    fail("transition.sample_time_s", t.sample_time_s, "must be a finite number > 0");
  }
  if (!(t.integration_step_s > 0.0) || !std::isfinite(t.integration_step_s)) {
    fail("transition.integration_step_s", t.integration_step_s, "must be a finite number > 0");
  }
  const double ramp = (e.speed_max_m_s - e.speed_min_m_s) / t.acceleration_m_s2;
  if ((ramp + t.settle_time_s) / t.sample_time_s > kMaxTransitionSamples) {
    fail("transition.sample_time_s", t.sample_time_s,
         "gives more than 1e6 samples over the transition; use a longer sample time, a larger "
         "acceleration or a shorter settle time");
  }
  if (!(t.speed_kp_1_m_s >= 0.0) || !std::isfinite(t.speed_kp_1_m_s)) {
    fail("transition.speed_kp_1_m_s", t.speed_kp_1_m_s, "must be a finite number >= 0");
  }
  if (!(t.speed_ki_1_m_s2 >= 0.0) || !std::isfinite(t.speed_ki_1_m_s2)) {
    fail("transition.speed_ki_1_m_s2", t.speed_ki_1_m_s2, "must be a finite number >= 0");
  }
  if (!(t.elevator.position_limit_rad > 0.0) || !std::isfinite(t.elevator.position_limit_rad)) {
    fail("transition.elevator.position_limit_rad", t.elevator.position_limit_rad,
         "must be a finite angle > 0");
  }
  if (std::isnan(t.elevator.rate_limit_rad_s)) {
    fail("transition.elevator.rate_limit_rad_s", t.elevator.rate_limit_rad_s, "must be a number");
  }
  if (!(t.alpha_tolerance_rad > 0.0) || !std::isfinite(t.alpha_tolerance_rad)) {
    fail("transition.alpha_tolerance_rad", t.alpha_tolerance_rad, "must be a finite angle > 0");
  }
  if (!(t.final_speed_tolerance_m_s > 0.0) || !std::isfinite(t.final_speed_tolerance_m_s)) {
    fail("transition.final_speed_tolerance_m_s", t.final_speed_tolerance_m_s,
         "must be a finite number > 0");
  }
}

}  // namespace

void validate(const ScheduleOptions& o) {
  const auto fail = fail_schedule_field;
  validate_envelope(o.envelope);
  if (!std::isfinite(o.flight_path_rad) || std::abs(o.flight_path_rad) >= 0.5 * kPi) {
    fail("flight_condition.flight_path", o.flight_path_rad,
         "must be a finite angle within (-90, 90) deg");
  }
  if (!(o.lambda >= 0.0 && o.lambda <= 1.0))
    fail("flight_condition.lambda", o.lambda, "must lie in [0, 1]");
  if (!(o.rho >= 0.0 && o.rho <= 1.0)) fail("flight_condition.rho", o.rho, "must lie in [0, 1]");
  validate(o.design);
  if (o.first_point_evaluations < 1) {
    fail("schedule.first_point_evaluations", o.first_point_evaluations, "must be >= 1");
  }
  if (o.continuation_evaluations < 1) {
    fail("schedule.continuation_evaluations", o.continuation_evaluations, "must be >= 1");
  }
  if (!(o.gain_neighbourhood_weight >= 0.0) || !std::isfinite(o.gain_neighbourhood_weight)) {
    fail("schedule.gain_neighbourhood_weight", o.gain_neighbourhood_weight,
         "must be a finite number >= 0");
  }
  if (!(o.gain_effort_weight >= 0.0) || !std::isfinite(o.gain_effort_weight)) {
    fail("schedule.gain_effort_weight", o.gain_effort_weight, "must be a finite number >= 0");
  }
  if (o.threads < 1 || o.threads > kMaxThreads)
    fail("schedule.threads (--jobs)", o.threads, "must lie in [1, 256]");
  if (o.fit_degree < 0 || o.fit_degree > kMaxFitDegree)
    fail("schedule.fit_degree", o.fit_degree, "must lie in [0, 6]");
  if (o.verification_refinement < 1 || o.verification_refinement > kMaxRefinement) {
    fail("schedule.verification_refinement", o.verification_refinement, "must lie in [1, 20]");
  }
  if (o.repair_rounds < 0 || o.repair_rounds > kMaxRepairRounds) {
    fail("schedule.repair_rounds", o.repair_rounds, "must lie in [0, 10]");
  }
  if (o.transition.enabled) validate_transition(o.transition, o.envelope);
}

std::vector<SchedulePoint> design_schedule_grid(const AircraftModel& model,
                                                const ScheduleOptions& o) {
  validate(o);
  const EnvelopeSpec& e = o.envelope;
  const std::vector<double> speeds =
      envelope_axis(e.speed_min_m_s, e.speed_max_m_s, e.speed_points);
  const std::vector<double> altitudes =
      envelope_axis(e.altitude_min_m, e.altitude_max_m, e.altitude_points);
  const int nv = e.speed_points, nh = e.altitude_points;
  std::vector<SchedulePoint> points(static_cast<std::size_t>(nv) * static_cast<std::size_t>(nh));
  const auto index = [nv](int i, int j) { return static_cast<std::size_t>(j) * nv + i; };

  std::mutex progress_lock;
  int done = 0;
  const auto report = [&] {
    if (!o.progress) return;
    std::lock_guard<std::mutex> lock(progress_lock);
    o.progress(++done, nv * nh);
  };

  if (!o.continuation) {
    for_each_parallel(nv * nh, o.threads, [&](int k) {
      const int i = k % nv, j = k / nv;
      points[index(i, j)] = design_grid_point(model, o, i, j, speeds[i], altitudes[j], {});
      report();
    });
    return points;
  }
  // Wavefront: the points of anti-diagonal i + j = d depend only on diagonal d - 1 (their
  // lower-speed and lower-altitude neighbours), so each diagonal runs in parallel and the
  // result is the same for any number of threads.
  for (int d = 0; d <= nv + nh - 2; ++d) {
    std::vector<std::pair<int, int>> diagonal;
    for (int j = 0; j < nh; ++j) {
      const int i = d - j;
      if (i >= 0 && i < nv) diagonal.emplace_back(i, j);
    }
    for_each_parallel(static_cast<int>(diagonal.size()), o.threads, [&](int k) {
      const auto [i, j] = diagonal[static_cast<std::size_t>(k)];
      std::vector<const SchedulePoint*> neighbours;
      if (i > 0) neighbours.push_back(&points[index(i - 1, j)]);
      if (j > 0) neighbours.push_back(&points[index(i, j - 1)]);
      points[index(i, j)] = design_grid_point(model, o, i, j, speeds[i], altitudes[j], neighbours);
      report();
    });
  }
  return points;
}

DesignPoint ScheduleFit::evaluate(double speed_m_s, double altitude_m,
                                  std::vector<std::string>* clamped) const {
  const double v = (speed_m_s - speed_offset_m_s) / speed_scale_m_s;
  const double a = (altitude_m - altitude_offset_m) / altitude_scale_m;
  DesignPoint p;
  p.gains = base_gains;
  if (clamped) clamped->clear();
  // Bilinear: the cell [V_i, V_i+1] x [h_j, h_j+1] holding (V, h) and the local coordinates
  // s, t in [0, 1]: z = (1-s)(1-t) z_ij + s(1-t) z_i+1,j + (1-s)t z_i,j+1 + st z_i+1,j+1.
  const auto cell = [](const std::vector<double>& axis, double x, std::size_t& i, double& s) {
    i = 0;
    s = 0.0;
    if (axis.size() < 2) return;
    const auto upper = std::upper_bound(axis.begin() + 1, axis.end() - 1, x);
    i = static_cast<std::size_t>(upper - axis.begin()) - 1;
    s = std::clamp((x - axis[i]) / (axis[i + 1] - axis[i]), 0.0, 1.0);
  };
  std::size_t i = 0, j = 0, i1 = 0, j1 = 0;
  double sv = 0.0, th = 0.0;
  const std::size_t nv = grid_speeds_m_s.size();
  if (form == ScheduleForm::bilinear) {
    cell(grid_speeds_m_s, speed_m_s, i, sv);
    cell(grid_altitudes_m, altitude_m, j, th);
    i1 = std::min(i + 1, nv - 1);
    j1 = std::min(j + 1, grid_altitudes_m.size() - 1);
  }
  for (std::size_t k = 0; k < quantities.size(); ++k) {
    const ScheduledQuantity& q = quantities[k];
    double raw = 0.0;
    if (form == ScheduleForm::bilinear) {
      const std::vector<double>& z = table[k];
      raw = (1 - sv) * (1 - th) * z[j * nv + i] + sv * (1 - th) * z[j * nv + i1] +
            (1 - sv) * th * z[j1 * nv + i] + sv * th * z[j1 * nv + i1];
    } else {
      raw = surfaces[k](v, a);
    }
    const double value = std::clamp(raw, q.lower, q.upper);
    if (clamped && std::abs(raw - value) > kClampTolerance * (q.upper - q.lower))
      clamped->push_back(q.name);
    scheduled_value(p, q.name) = value;
  }
  return p;
}

ScheduleFit fit_schedule(const std::vector<SchedulePoint>& points, const ScheduleOptions& o) {
  const EnvelopeSpec& e = o.envelope;
  ScheduleFit fit;
  fit.degree = o.fit_degree;
  fit.speed_offset_m_s = e.speed_min_m_s;
  fit.speed_scale_m_s = e.speed_max_m_s > e.speed_min_m_s ? e.speed_max_m_s - e.speed_min_m_s : 1.0;
  fit.altitude_offset_m = e.altitude_min_m;
  fit.altitude_scale_m =
      e.altitude_max_m > e.altitude_min_m ? e.altitude_max_m - e.altitude_min_m : 1.0;
  fit.quantities = scheduled_quantities(o);
  fit.base_gains = o.design.controller.gains;

  std::vector<double> v, a;
  std::vector<const SchedulePoint*> used;
  for (const SchedulePoint& p : points) {
    if (!p.feasible) continue;
    used.push_back(&p);
    v.push_back((p.speed_m_s - fit.speed_offset_m_s) / fit.speed_scale_m_s);
    a.push_back((p.altitude_m - fit.altitude_offset_m) / fit.altitude_scale_m);
  }
  fit.points_used = static_cast<int>(used.size());
  if (used.empty()) {
    fit.message = "no grid point has a Level-1 design: there is nothing to fit";
    return fit;
  }
  try {
    for (const ScheduledQuantity& q : fit.quantities) {
      std::vector<double> z;
      z.reserve(used.size());
      for (const SchedulePoint* p : used) z.push_back(scheduled_value(p->design, q.name));
      PolynomialFit2D surface = fit_polynomial_2d(v, a, z, o.fit_degree);
      const SchedulePoint* worst = used[static_cast<std::size_t>(surface.max_residual_index)];
      fit.max_residual_speed_m_s.push_back(worst->speed_m_s);
      fit.max_residual_altitude_m.push_back(worst->altitude_m);
      fit.surfaces.push_back(std::move(surface));
    }
  } catch (const InputError& error) {
    fit.surfaces.clear();
    fit.message =
        std::string("the Level-1 grid points do not determine the schedule: ") + error.what();
    return fit;
  }
  fit.terms = fit.surfaces.front().basis.term_names("v", "h");
  if (e.schedule == ScheduleForm::bilinear) {
    // Interpolation needs a design at every node of the grid.
    if (used.size() != points.size()) {
      fit.message = format(
          "the bilinear schedule needs a Level-1 design at every grid point; "
          "%.0f of %.0f have one",
          static_cast<double>(used.size()), static_cast<double>(points.size()));
      return fit;
    }
    fit.form = ScheduleForm::bilinear;
    fit.grid_speeds_m_s = envelope_axis(e.speed_min_m_s, e.speed_max_m_s, e.speed_points);
    fit.grid_altitudes_m = envelope_axis(e.altitude_min_m, e.altitude_max_m, e.altitude_points);
    for (const ScheduledQuantity& q : fit.quantities) {
      std::vector<double> z;
      for (const SchedulePoint& p : points) z.push_back(scheduled_value(p.design, q.name));
      fit.table.push_back(std::move(z));
    }
  }
  fit.ok = true;
  fit.message =
      format("%.0f quantities fitted to %.0f Level-1 grid points",
             static_cast<double>(fit.quantities.size()), static_cast<double>(fit.points_used)) +
      (fit.form == ScheduleForm::bilinear
           ? "; the schedule flown interpolates the grid designs bilinearly"
           : "");
  return fit;
}

Verification verify_schedule(const AircraftModel& model, const ScheduleFit& fit,
                             const ScheduleOptions& o) {
  Verification result;
  result.refinement = o.verification_refinement;
  if (!fit.ok) return result;
  result.ran = true;
  const int r = o.verification_refinement;
  const VerificationAxes axes = verification_axes(o);
  const std::vector<double>& speeds = axes.speeds_m_s;
  const std::vector<double>& altitudes = axes.altitudes_m;
  const int nv = static_cast<int>(speeds.size()), nh = static_cast<int>(altitudes.size());
  result.points.resize(static_cast<std::size_t>(nv) * static_cast<std::size_t>(nh));
  for_each_parallel(nv * nh, o.threads, [&](int k) {
    const int i = k % nv, j = k / nv;
    VerificationPoint& p = result.points[static_cast<std::size_t>(k)];
    p.speed_m_s = speeds[i];
    p.altitude_m = altitudes[j];
    p.on_grid = i % r == 0 && j % r == 0;
    const DesignOptions d = schedule_point_options(o, p.speed_m_s);
    p.category = d.requirements.category;
    p.scheduled = fit.evaluate(p.speed_m_s, p.altitude_m, &p.clamped);
    const OperatingPoint point = schedule_operating_point(o, p.speed_m_s, p.altitude_m);
    const CandidateEvaluation c = evaluate_candidate(model, d, point, p.scheduled);
    p.feasible = c.feasible;
    p.level = c.level;
    p.margin = c.trimmed ? c.margin : kNaN;  // no trim, no margin (requirement says why)
    if (!p.feasible) explain_candidate(c, model, d, point, p.requirement, p.requirement_text);
  });
  for (std::size_t k = 0; k < result.points.size(); ++k) {
    const VerificationPoint& p = result.points[k];
    if (!p.feasible) ++result.failures;
    if (!p.clamped.empty()) ++result.clamped_points;
    if (std::isfinite(p.margin) && (result.min_margin_index < 0 || p.margin < result.min_margin)) {
      result.min_margin = p.margin;
      result.min_margin_index = static_cast<int>(k);
    }
  }
  return result;
}

namespace {

// The fixed quantities of one transition run: its timing, the actuator, the gains the
// structure schedules and the operating point the speeds and morphing states vary.
struct TransitionSetup {
  double sample_time_s = 0.0;  ///< T
  int samples = 0;
  int sub_steps = 1;
  double sub_step_s = 0.0;    ///< h = T / sub_steps
  double direction = 1.0;     ///< +1 accelerating, -1 decelerating
  ElevatorActuator actuator;  ///< absolute elevator, travel +-position limit
  std::vector<GainInfo> gain_slots;
  OperatingPoint base;

  OperatingPoint operating(double speed, double lambda, double rho) const {
    OperatingPoint p = base;
    p.speed_m_s = speed;
    p.lambda = lambda;
    p.rho = rho;
    return p;
  }
};

TransitionSetup transition_setup(const ScheduleOptions& o, TransitionResult& r) {
  const TransitionOptions& t = o.transition;
  const EnvelopeSpec& e = o.envelope;
  r.altitude_m = t.altitude_m ? *t.altitude_m : default_transition_altitude(o);
  const std::vector<double> speeds =
      envelope_axis(e.speed_min_m_s, e.speed_max_m_s, e.speed_points);
  r.speed_start_m_s = t.speed_start_m_s ? *t.speed_start_m_s : speeds.front();
  r.speed_end_m_s = t.speed_end_m_s ? *t.speed_end_m_s : speeds.back();
  const double ramp_s = std::abs(r.speed_end_m_s - r.speed_start_m_s) / t.acceleration_m_s2;
  r.duration_s = ramp_s + t.settle_time_s;

  TransitionSetup setup;
  setup.sample_time_s = t.sample_time_s;
  setup.samples = static_cast<int>(std::lround(r.duration_s / t.sample_time_s));
  setup.sub_steps =
      std::max(1, static_cast<int>(std::ceil(t.sample_time_s / t.integration_step_s - 1e-9)));
  setup.sub_step_s = t.sample_time_s / setup.sub_steps;
  setup.direction = r.speed_end_m_s >= r.speed_start_m_s ? 1.0 : -1.0;
  setup.actuator.time_constant_s = o.design.controller.actuator_time_constant_s;
  setup.actuator.min_rad = -t.elevator.position_limit_rad;
  setup.actuator.max_rad = t.elevator.position_limit_rad;
  if (t.elevator.rate_limit_rad_s > 0.0)
    setup.actuator.rate_limit_rad_s = t.elevator.rate_limit_rad_s;
  setup.gain_slots = structure_gains(o.design.controller);
  setup.base = schedule_operating_point(o, r.speed_start_m_s, r.altitude_m);
  for (const GainInfo& g : setup.gain_slots) r.gain_names.emplace_back(g.name);
  r.history.gains.resize(setup.gain_slots.size());
  return setup;
}

// The sampled control law at one sample (perturbation laws of closed_loop.hpp about the
// reference trim):
//   pid:    de = de_trim - u, u = Kp e_theta + I - Kd q, the travel limit bounding u;
//   damper: de = de_trim + Kq q, clamped to the travel;
//   speed:  dt = dt_trim + Kp_V e_V + I_V, within [0, 1].
struct TransitionCommand {
  double elevator_rad = 0.0;
  double throttle = 0.0;
  bool elevator_saturated = false;
  bool throttle_saturated = false;
};

class TransitionControl {
 public:
  TransitionControl(const ScheduleOptions& o, double sample_time_s)
      : controller_(o.design.controller),
        transition_(o.transition),
        pitch_(sample_time_s),
        speed_(sample_time_s) {}

  TransitionCommand update(const DesignPoint& scheduled, const Trim& reference,
                           const TransitionState& z, double speed_ref, double limit) {
    TransitionCommand c;
    const Gains& g = scheduled.gains;
    if (controller_.structure == ControllerStructure::pitch_attitude_pid) {
      const DiscretePidOutput u =
          pitch_.update(DiscretePidGains{g.Kp, g.Ki, g.Kd}, reference.theta_rad - z[3], z[2],
                        reference.elevator_rad - limit, reference.elevator_rad + limit);
      c.elevator_rad = reference.elevator_rad - u.output;
      c.elevator_saturated = u.saturated;
    } else {
      const double unlimited = reference.elevator_rad + g.Kq * z[2];
      c.elevator_rad = std::clamp(unlimited, -limit, limit);
      c.elevator_saturated = c.elevator_rad != unlimited;
    }
    const bool scheduled_speed_loop = controller_.auto_throttle;
    const DiscretePidGains speed_gains{scheduled_speed_loop ? g.Kp_V : transition_.speed_kp_1_m_s,
                                       scheduled_speed_loop ? g.Ki_V : transition_.speed_ki_1_m_s2,
                                       0.0};
    const DiscretePidOutput w = speed_.update(speed_gains, speed_ref - z[0], 0.0,
                                              -reference.throttle, 1.0 - reference.throttle);
    c.throttle = reference.throttle + w.output;
    c.throttle_saturated = w.saturated;
    return c;
  }

 private:
  const ControllerSpec& controller_;
  const TransitionOptions& transition_;
  ScheduledPid pitch_, speed_;
};

void record_sample(TransitionResult& r, const TransitionSetup& setup, double time, double speed_ref,
                   const TransitionState& z, double alpha_trim, const Trim& reference,
                   double throttle, double lambda, double rho, const DesignPoint& scheduled) {
  TransitionHistory& hist = r.history;
  const double limit = setup.actuator.max_rad;
  hist.t.push_back(time);
  hist.speed_ref_m_s.push_back(speed_ref);
  hist.speed_m_s.push_back(z[0]);
  hist.alpha_rad.push_back(z[1]);
  hist.alpha_trim_rad.push_back(alpha_trim);
  hist.q_rad_s.push_back(z[2]);
  hist.theta_rad.push_back(z[3]);
  hist.theta_ref_rad.push_back(reference.theta_rad);
  hist.elevator_rad.push_back(std::clamp(z[4], -limit, limit));
  hist.throttle.push_back(throttle);
  hist.lambda.push_back(lambda);
  hist.lambda_command.push_back(scheduled.lambda);
  hist.rho.push_back(rho);
  hist.rho_command.push_back(scheduled.rho);
  for (std::size_t g = 0; g < setup.gain_slots.size(); ++g) {
    hist.gains[g].push_back(scheduled.gains.*(setup.gain_slots[g].gain));
  }
}

// The plant over [t_k, t_k+1): morphing actuators at their rate limit toward the schedule
// (piecewise constant over each sub-step), RK4 on the aircraft and elevator. False, with the
// status and message set, when the state diverges or alpha passes its validity limit.
bool fly_period(const AircraftModel& model, const TransitionSetup& setup, double rate_limit,
                double time, const DesignPoint& scheduled, const TransitionCommand& command,
                TransitionState& z, double& lambda, double& rho, TransitionResult& r) {
  const double h = setup.sub_step_s;
  const double alpha_limit = model.limits.alpha_limit_rad;
  for (int s = 0; s < setup.sub_steps; ++s) {
    lambda += std::clamp(scheduled.lambda - lambda, -rate_limit * h, rate_limit * h);
    rho += std::clamp(scheduled.rho - rho, -rate_limit * h, rate_limit * h);
    z = transition_step(model.at(lambda, rho), setup.base.density_kg_m3, z, command.elevator_rad,
                        command.throttle, setup.actuator, h);
    const bool finite = std::all_of(z.begin(), z.end(), [](double x) { return std::isfinite(x); });
    if (!finite || z[0] <= 0.0) {
      r.status = SimulationStatus::diverged;
      r.message = format("the transition diverged at t = %.2f s", time + (s + 1) * h);
      return false;
    }
    if (std::abs(z[1]) > alpha_limit) {
      r.status = SimulationStatus::beyond_validity;
      r.message = format("|alpha| = %.2f deg passed the validity limit %.2f deg at t = %.2f s",
                         rad_to_deg(std::abs(z[1])), rad_to_deg(alpha_limit), time + (s + 1) * h);
      return false;
    }
  }
  return true;
}

void finish_transition(TransitionResult& r, const TransitionOptions& t, const TransitionState& z,
                       int elevator_saturated, int throttle_saturated) {
  const std::size_t n = r.history.size();
  r.final_speed_error_m_s = r.status == SimulationStatus::completed ? z[0] - r.speed_end_m_s : kNaN;
  r.elevator_saturated_fraction = n ? static_cast<double>(elevator_saturated) / n : 0.0;
  r.throttle_saturated_fraction = n ? static_cast<double>(throttle_saturated) / n : 0.0;
  r.passed = r.status == SimulationStatus::completed &&
             r.max_alpha_deviation_rad <= t.alpha_tolerance_rad &&
             std::abs(r.final_speed_error_m_s) <= t.final_speed_tolerance_m_s;
  if (r.status == SimulationStatus::completed) {
    r.message =
        format("%.1f -> %.1f m/s at %.0f m: ", r.speed_start_m_s, r.speed_end_m_s, r.altitude_m) +
        format("max |alpha - alpha_trim| %.3f deg, max |q| %.3f deg/s, ",
               rad_to_deg(r.max_alpha_deviation_rad), rad_to_deg(r.max_abs_q_rad_s)) +
        format("final speed error %.3f m/s", r.final_speed_error_m_s) +
        (r.passed ? "" : " (beyond the tolerances)");
  }
}

}  // namespace

TransitionResult simulate_transition(const AircraftModel& model, const ScheduleFit& fit,
                                     const ScheduleOptions& o) {
  const TransitionOptions& t = o.transition;
  TransitionResult r;
  r.ran = true;
  const TransitionSetup setup = transition_setup(o, r);
  const double T = setup.sample_time_s;

  // Start: trimmed at the start speed in the scheduled morphing state.
  const DesignPoint start = fit.evaluate(r.speed_start_m_s, r.altitude_m);
  double lambda = start.lambda, rho = start.rho;
  const TrimResult start_trim =
      trim_aircraft(model.at(lambda, rho), setup.operating(r.speed_start_m_s, lambda, rho));
  if (!start_trim.ok()) {
    r.status = SimulationStatus::diverged;
    r.message = "the transition cannot start: no trim at " +
                format("%.1f m/s, %.0f m: ", r.speed_start_m_s, r.altitude_m) + start_trim.message;
    return r;
  }
  TransitionState z{r.speed_start_m_s, start_trim.trim.alpha_rad, 0.0, start_trim.trim.theta_rad,
                    start_trim.trim.elevator_rad};
  Trim reference = start_trim.trim;
  TransitionControl control(o, T);
  int elevator_saturated = 0, throttle_saturated = 0;
  double previous_lambda = lambda, previous_rho = rho;

  for (int k = 0; k <= setup.samples; ++k) {
    const double time = k * T;
    const double speed_ref =
        r.speed_start_m_s +
        setup.direction *
            std::min(t.acceleration_m_s2 * time, std::abs(r.speed_end_m_s - r.speed_start_m_s));
    const DesignPoint scheduled = fit.evaluate(z[0], r.altitude_m);
    const PlantParameters plant = model.at(lambda, rho);
    const TrimResult ref = trim_aircraft(plant, setup.operating(speed_ref, lambda, rho));
    if (ref.ok()) {
      reference = ref.trim;
    } else {
      ++r.trim_failures;
    }
    const TrimResult here = trim_aircraft(plant, setup.operating(z[0], lambda, rho));
    const double alpha_trim = here.ok() ? here.trim.alpha_rad : reference.alpha_rad;
    if (!here.ok()) ++r.trim_failures;

    const TransitionCommand command =
        control.update(scheduled, reference, z, speed_ref, setup.actuator.max_rad);
    if (command.elevator_saturated) ++elevator_saturated;
    if (command.throttle_saturated) ++throttle_saturated;

    record_sample(r, setup, time, speed_ref, z, alpha_trim, reference, command.throttle, lambda,
                  rho, scheduled);
    if (here.ok())
      r.max_alpha_deviation_rad = std::max(r.max_alpha_deviation_rad, std::abs(z[1] - alpha_trim));
    r.max_abs_q_rad_s = std::max(r.max_abs_q_rad_s, std::abs(z[2]));
    if (k > 0) {
      r.max_lambda_rate_1_s =
          std::max(r.max_lambda_rate_1_s, std::abs(lambda - previous_lambda) / T);
      r.max_rho_rate_1_s = std::max(r.max_rho_rate_1_s, std::abs(rho - previous_rho) / T);
    }
    previous_lambda = lambda;
    previous_rho = rho;
    if (k == setup.samples) break;
    if (!fly_period(model, setup, o.envelope.morphing_rate_limit_1_s, time, scheduled, command, z,
                    lambda, rho, r)) {
      break;
    }
  }
  finish_transition(r, t, z, elevator_saturated, throttle_saturated);
  return r;
}

double schedule_roughness(const std::vector<SchedulePoint>& points, int speeds, int altitudes,
                          const ScheduleOptions& o) {
  const std::vector<ScheduledQuantity> quantities = scheduled_quantities(o);
  const auto jump = [&](const SchedulePoint& a, const SchedulePoint& b) {
    if (!a.feasible || !b.feasible) return 0.0;
    double sum = 0.0;
    for (const ScheduledQuantity& q : quantities) {
      const bool gain = q.name != "lambda" && q.name != "rho";
      const double range = q.upper - q.lower;
      if (gain && !(range > 0.0)) continue;
      const double d =
          std::abs(scheduled_value(a.design, q.name) - scheduled_value(b.design, q.name));
      sum += gain ? d / range : d;
    }
    return sum;
  };
  const auto at = [&](int i, int j) -> const SchedulePoint& {
    return points[static_cast<std::size_t>(j) * speeds + i];
  };
  double total = 0.0;
  for (int j = 0; j < altitudes; ++j) {
    for (int i = 0; i < speeds; ++i) {
      if (i + 1 < speeds) total += jump(at(i, j), at(i + 1, j));
      if (j + 1 < altitudes) total += jump(at(i, j), at(i, j + 1));
    }
  }
  return total;
}

int ScheduleResult::feasible_points() const {
  return static_cast<int>(std::count_if(points.begin(), points.end(),
                                        [](const SchedulePoint& p) { return p.feasible; }));
}

bool ScheduleResult::passed() const {
  return feasible_points() == static_cast<int>(points.size()) && verification.passed() &&
         (!transition_enabled || transition.passed);
}

std::string ScheduleResult::summary() const {
  std::string s = format("%.0f of %.0f grid points Level 1", static_cast<double>(feasible_points()),
                         static_cast<double>(points.size()));
  if (!fit.ok) return s + "; no schedule fit: " + fit.message;
  s +=
      format("; verification: %.0f of %.0f points fail", static_cast<double>(verification.failures),
             static_cast<double>(verification.points.size()));
  if (transition_enabled) {
    s += "; transition " + std::string(transition.passed ? "passed" : "failed") + " (" +
         transition.message + ")";
  }
  return s;
}

namespace {

// Puts a repaired design into grid point s (its evaluations and start kept, "+repair"
// appended once).
void replace_design(SchedulePoint& s, const DesignResult& repaired, const ScheduleOptions& o) {
  const int kept_evaluations = s.evaluations;
  const std::string start = s.start;
  fill_point(s, repaired);
  s.evaluations = kept_evaluations;
  s.start = start.ends_with("+repair") ? start : start + "+repair";
  s.pinned_gains = pinned_gains(s.design, o);
}

// Re-designs the gains of grid point s (the shape held) by the repair's gains stage
// (verification_repair.hpp) against `fit`, the schedule flown now. True when the new gains
// lower the repair penalty and pass as the verification judges the grid point.
bool repair_grid_point(const AircraftModel& model, const ScheduleOptions& o,
                       const ScheduleFit& fit, const std::vector<const SchedulePoint*>& adjacent,
                       SchedulePoint& s, int& evaluations) {
  const GridDesignSetup setup = grid_design_setup(model, o, s.speed_m_s);
  OperatingPoint point = schedule_operating_point(o, s.speed_m_s, s.altitude_m);
  point.lambda = s.design.lambda;
  point.rho = s.design.rho;
  DesignOptions g = gains_stage_options(setup.options, s.design, o);
  const auto penalty = repair_penalty(model, o, fit, s.speed_index, s.altitude_index, s.design,
                                      setup.model, g, point, &evaluations);
  g.extra_penalty = penalty;
  // Starts: the present gains, then each adjacent grid design's gains on this shape (the
  // failing points often lie between two gain families that a local search does not cross).
  std::vector<DesignPoint> starts = {s.design};
  for (const SchedulePoint* n : adjacent) {
    DesignPoint start = n->design;
    start.lambda = s.design.lambda;
    start.rho = s.design.rho;
    starts.push_back(start);
  }
  // A re-design must pass as the verification judges the grid point (the reserve is the
  // penalty's: the grid designs sit on required_margin + reserve, a polish a round-off below).
  // The verification's aircraft at `point` (a candidate flies its own lambda, rho).
  const DesignOptions verification = schedule_point_options(o, s.speed_m_s);
  std::optional<DesignResult> best;
  double best_penalty = penalty(s.design);
  for (const DesignPoint& start : starts) {
    g.initial = start;
    DesignResult repaired = design_controller(setup.model, point, g);
    evaluations += repaired.optimizer.evaluations;
    if (!evaluate_candidate(model, verification, point, repaired.design).feasible) {
      continue;
    }
    const double value = penalty(repaired.design);
    if (value < best_penalty) {
      best_penalty = value;
      best = std::move(repaired);
    }
  }
  if (!best) return false;
  replace_design(s, *best, o);
  return true;
}

}  // namespace

// Each round re-designs the corners of the failing points one after another (each seeing the
// ones before), refits and re-verifies; a round is kept when it leaves fewer failures, or as
// many with a larger smallest margin, else the repair stops.
void repair_schedule(const AircraftModel& model, const ScheduleOptions& o, ScheduleResult& r) {
  const auto started = Clock::now();
  ScheduleRepair& repair = r.repair;
  repair = ScheduleRepair{};
  repair.failures_before = r.verification.failures;
  repair.min_margin_before = r.verification.min_margin;
  const int nv = o.envelope.speed_points;
  std::set<int> repaired_points;
  for (int round = 0; round < o.repair_rounds; ++round) {
    if (!r.fit.ok || r.fit.form != ScheduleForm::bilinear || r.verification.passed()) break;
    std::vector<SchedulePoint> points = r.points;
    ScheduleFit fit = r.fit;
    std::vector<int> changed;
    for (const auto& [i, j] : repair_corners(r.verification, o)) {
      const int k = j * nv + i;
      SchedulePoint& s = points[static_cast<std::size_t>(k)];
      std::vector<const SchedulePoint*> adjacent;
      for (const auto& [di, dj] : {std::pair{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
        const int ni = i + di, nj = j + dj;
        if (ni < 0 || ni >= nv || nj < 0 || nj >= o.envelope.altitude_points) continue;
        adjacent.push_back(&points[static_cast<std::size_t>(nj * nv + ni)]);
      }
      if (!s.feasible || !repair_grid_point(model, o, fit, adjacent, s, repair.evaluations)) {
        continue;
      }
      for (std::size_t q = 0; q < fit.quantities.size(); ++q) {
        fit.table[q][static_cast<std::size_t>(k)] =
            scheduled_value(s.design, fit.quantities[q].name);
      }
      changed.push_back(k);
    }
    if (changed.empty()) break;
    ScheduleFit refitted = fit_schedule(points, o);
    Verification verified = verify_schedule(model, refitted, o);
    const bool better_verification =
        verified.failures < r.verification.failures ||
        (verified.failures == r.verification.failures &&
         verified.min_margin > r.verification.min_margin);
    if (!better_verification) break;
    r.points = std::move(points);
    r.fit = std::move(refitted);
    r.verification = std::move(verified);
    ++repair.rounds;
    repaired_points.insert(changed.begin(), changed.end());
  }
  repair.points = static_cast<int>(repaired_points.size());
  repair.time_s = seconds_since(started);
}

ScheduleResult synthesize_schedule(const AircraftModel& model, const ScheduleOptions& o) {
  validate(o);
  const auto started = Clock::now();
  ScheduleResult result;
  const EnvelopeSpec& e = o.envelope;
  result.speeds_m_s = envelope_axis(e.speed_min_m_s, e.speed_max_m_s, e.speed_points);
  result.altitudes_m = envelope_axis(e.altitude_min_m, e.altitude_max_m, e.altitude_points);
  result.threads = o.threads;
  result.transition_enabled = o.transition.enabled;
  result.points = design_schedule_grid(model, o);
  result.design_time_s = seconds_since(started);
  for (const SchedulePoint& p : result.points) result.evaluations += p.evaluations;
  auto stage = Clock::now();
  result.fit = fit_schedule(result.points, o);
  result.fit_time_s = seconds_since(stage);
  stage = Clock::now();
  result.verification = verify_schedule(model, result.fit, o);
  repair_schedule(model, o, result);
  result.verification_time_s = seconds_since(stage);
  stage = Clock::now();
  if (o.transition.enabled && result.fit.ok) {
    result.transition = simulate_transition(model, result.fit, o);
  } else if (o.transition.enabled) {
    result.transition.message = "not flown: " + result.fit.message;
  }
  result.transition_time_s = seconds_since(stage);
  result.total_time_s = seconds_since(started);
  return result;
}

}  // namespace morphfq
