#include "morphfq/simulation/simulation.hpp"
#include "morphfq/io/problem.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <ceres/jet.h>
#include <Eigen/Dense>

#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/model/longitudinal_equations.hpp"
#include "morphfq/simulation/actuator.hpp"
#include "morphfq/simulation/discrete_pid.hpp"

namespace morphfq {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Largest number of plant sub-steps one run may take.
constexpr double kMaxSubSteps = 1.0e8;

// A number in a message: six significant digits, shortest form.
std::string six_digits(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

// A simulated figure in a message: `decimals` after the point ("12.53"), never "-0.00".
std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  const std::string text = buffer;
  return text.find_first_not_of("-0.") == std::string::npos ? text.substr(text[0] == '-') : text;
}

// A time in a message: three significant digits ("0.005", "9.36", "93.6").
std::string time_text(double t_s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", t_s);
  return buffer;
}

[[noreturn]] void invalid(const std::string& field, double value, const std::string& rule) {
  throw InputError("simulation option " + field + ": " + rule + " (got " + six_digits(value) + ")");
}

// ---------------------------------------------------------------------------------------
// Scenario signals (perturbations).

struct Signals {
  Scenario scenario;
  double event_time_s;
  double pitch_step_rad;
  double doublet_amplitude_rad, doublet_half_period_s;
  double gust_speed_m_s, gust_duration_s;

  double theta_ref(double t) const {
    return scenario == Scenario::pitch_step && t >= event_time_s ? pitch_step_rad : 0.0;
  }
  /// Square doublet added to the elevator command: +A over [t0, t0 + h), -A over
  /// [t0 + h, t0 + 2h).
  double doublet(double t) const {
    if (scenario != Scenario::elevator_doublet || t < event_time_s) return 0.0;
    const double s = t - event_time_s;
    if (s < doublet_half_period_s) return doublet_amplitude_rad;
    if (s < 2.0 * doublet_half_period_s) return -doublet_amplitude_rad;
    return 0.0;
  }
  /// 1-cosine vertical gust w_g(t) = W/2 (1 - cos(2 pi (t - t0) / Tg)) over [t0, t0 + Tg].
  double gust_speed(double t) const {
    if (scenario != Scenario::vertical_gust || t < event_time_s) return 0.0;
    const double s = t - event_time_s;
    if (s > gust_duration_s) return 0.0;
    return 0.5 * gust_speed_m_s * (1.0 - std::cos(2.0 * kPi * s / gust_duration_s));
  }
};

Signals make_signals(const SimulationOptions& o) {
  return {o.spec.scenario,
          o.event_time_s,
          o.spec.pitch_step_rad,
          o.spec.doublet_amplitude_rad,
          o.spec.doublet_half_period_s,
          o.spec.gust_speed_m_s,
          o.spec.gust_duration_s};
}

// ---------------------------------------------------------------------------------------
// The sampled controller (perturbation form).

struct Command {
  double elevator = 0.0;  ///< Delta de_cmd
  double throttle = 0.0;  ///< Delta dt
  bool elevator_saturated = false;
  bool throttle_saturated = false;
  bool integration_stopped = false;
};

struct Ranges {
  double elevator_lo, elevator_hi;  ///< perturbation travel
  double throttle_lo, throttle_hi;  ///< perturbation throttle range
  double rate;                      ///< elevator rate limit, rad/s (inf: none)
};

Ranges make_ranges(const SimulationSetup& setup, const SimulationOptions& o) {
  if (!o.apply_limits) return {-kInf, kInf, -kInf, kInf, kInf};
  const double limit = o.elevator.position_limit_rad;
  const double rate = o.elevator.rate_limit_rad_s;
  return {-limit - setup.trim.elevator_rad, limit - setup.trim.elevator_rad, -setup.trim.throttle,
          1.0 - setup.trim.throttle, (rate > 0.0 && std::isfinite(rate)) ? rate : kInf};
}

DiscretePidGains pitch_gains(const SimulationSetup& setup) {
  if (setup.controller.structure == ControllerStructure::pitch_damper) {
    // de = Kq q = -u with u = -Kd q: the damper is the PID with Kd = Kq alone.
    return {0.0, 0.0, setup.gains.Kq};
  }
  return {setup.gains.Kp, setup.gains.Ki, setup.gains.Kd};
}

// The pitch law of analysis/closed_loop.hpp sampled: u = Kp (b theta_f - theta) +
// Ki int(theta_f - theta) - Kd (q - c theta_f_dot), with the prefilter 1/(Tf s + 1) held exactly
// over a sample (theta_f(k+1) = phi theta_f(k) + (1 - phi) theta_ref(k), phi = exp(-T/Tf)) and
// theta_f_dot(k) = (theta_ref(k) - theta_f(k)) / Tf; without the prefilter theta_f = theta_ref
// and c has no path. The pitch damper has b = c = 0 (its law reads q only).
class SampledController {
 public:
  SampledController(const SimulationSetup& setup, const SimulationOptions& o, const Ranges& r)
      : ranges_(r),
        auto_throttle_(setup.controller.auto_throttle),
        pid_(setup.controller.structure == ControllerStructure::pitch_attitude_pid),
        b_(pid_ ? setup.gains.b : 1.0),
        prefilter_rate_(pid_ && setup.gains.Tf_s > 0.0 ? 1.0 / setup.gains.Tf_s : 0.0),
        c_(prefilter_rate_ > 0.0 ? setup.gains.c : 0.0),
        phi_(std::exp(-prefilter_rate_ * o.spec.sample_time_s)),
        pitch_(pitch_gains(setup), {o.spec.sample_time_s, o.anti_windup, -kInf, kInf}),
        speed_({setup.gains.Kp_V, setup.gains.Ki_V, 0.0},
               {o.spec.sample_time_s, o.anti_windup, r.throttle_lo, r.throttle_hi}) {}

  // The loop as if at rest before t = 0; the prefilter starts at the trim reference (a step
  // at t = 0 enters it at the first sample, as in the continuous loop).
  void reset(const Eigen::Vector4d& dx, double theta_ref) {
    theta_filtered_ = 0.0;
    const double reference = prefilter_rate_ > 0.0 ? theta_filtered_ : theta_ref;
    pitch_.reset(b_ * reference - dx[kTheta], dx[kQ]);
    speed_.reset(-dx[kV], 0.0);
  }

  Command update(const Eigen::Vector4d& dx, double theta_ref, double doublet) {
    Command c;
    // de_cmd = -u + doublet within [lo, hi]  <=>  u within [doublet - hi, doublet - lo].
    pitch_.set_output_limits(doublet - ranges_.elevator_hi, doublet - ranges_.elevator_lo);
    const double reference = prefilter_rate_ > 0.0 ? theta_filtered_ : theta_ref;
    const double reference_rate = (theta_ref - theta_filtered_) * prefilter_rate_;
    const DiscretePidOutput p = pitch_.update(b_ * reference - dx[kTheta], reference - dx[kTheta],
                                              dx[kQ] - c_ * reference_rate);
    theta_filtered_ = phi_ * theta_filtered_ + (1.0 - phi_) * theta_ref;
    c.elevator = -p.output + doublet;
    c.elevator_saturated = p.saturated;
    c.integration_stopped = p.integration_stopped;
    if (auto_throttle_) {
      const DiscretePidOutput s = speed_.update(-dx[kV], 0.0);
      c.throttle = s.output;
      c.throttle_saturated = s.saturated;
    }
    return c;
  }

 private:
  Ranges ranges_;
  bool auto_throttle_;
  bool pid_;
  double b_;
  double prefilter_rate_;  // 1/Tf; 0: no prefilter
  double c_;
  double phi_;
  double theta_filtered_ = 0.0;
  DiscretePid pitch_, speed_;
};

// ---------------------------------------------------------------------------------------
// Plants. Both expose: reset(dx0), perturbation(), elevator() (Delta de), nz(dt, t),
// step(cmd, dt, t, h, actuator) -> false when the state left the valid region.

struct Timing {
  int samples;    ///< N: the run records N + 1 instants
  int sub_steps;  ///< per sample
  double sub_step_s;
};

Timing make_timing(const SimulationOptions& o) {
  const double T = o.spec.sample_time_s;
  Timing timing;
  timing.samples = static_cast<int>(std::floor(o.spec.duration_s / T + 1e-9));
  timing.sub_steps = std::max(1, static_cast<int>(std::ceil(T / o.spec.integration_step_s - 1e-9)));
  timing.sub_step_s = T / timing.sub_steps;
  return timing;
}

using Vector5d = Eigen::Matrix<double, 5, 1>;
using Matrix5d = Eigen::Matrix<double, 5, 5>;
using Matrix53d = Eigen::Matrix<double, 5, 3>;
using Matrix43d = Eigen::Matrix<double, 4, 3>;

/// Continuous aircraft + actuator model with inputs [de_cmd, dt, alpha_gust] (tau > 0).
void augmented_model(const SimulationSetup& setup, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  const double tau = setup.controller.actuator_time_constant_s;
  A = Eigen::MatrixXd::Zero(5, 5);
  B = Eigen::MatrixXd::Zero(5, 3);
  A.topLeftCorner(4, 4) = setup.aircraft.A;
  A.block(0, 4, 4, 1) = setup.aircraft.B.col(kElevator);
  A(4, 4) = -1.0 / tau;
  B(4, 0) = 1.0 / tau;
  B.block(0, 1, 4, 1) = setup.aircraft.B.col(kThrottle);
  B.block(0, 2, 4, 1) = setup.gust_input;
}

/// Aircraft alone with inputs [de, dt, alpha_gust].
void aircraft_model(const SimulationSetup& setup, Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  A = setup.aircraft.A;
  B = Eigen::MatrixXd::Zero(4, 3);
  B.leftCols(2) = setup.aircraft.B;
  B.col(2) = setup.gust_input;
}

ZohMatrices sub_step_matrices(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h,
                              DiscretizationMethod method) {
  return method == DiscretizationMethod::zoh ? zoh_matrices(A, B, h) : rk4_matrices(A, B, h);
}

struct LinearPlant {
  bool has_actuator = false;
  Matrix5d Ad5 = Matrix5d::Zero();
  Matrix53d Bd5 = Matrix53d::Zero();
  Eigen::Matrix4d Ad4 = Eigen::Matrix4d::Zero();
  Matrix43d Bd4 = Matrix43d::Zero();
  // The same transitions over a whole sample period T, for periods without a binding limit
  // or a gust (then one step equals the composed sub-steps).
  Matrix5d Ad5_sample = Matrix5d::Zero();
  Matrix53d Bd5_sample = Matrix53d::Zero();
  Eigen::Matrix4d Ad4_sample = Eigen::Matrix4d::Zero();
  Matrix43d Bd4_sample = Matrix43d::Zero();
  Eigen::Matrix<double, 1, 4> c_nz = Eigen::Matrix<double, 1, 4>::Zero();
  double d_nz_elevator = 0.0, d_nz_throttle = 0.0, gust_nz = 0.0;
  double speed_m_s = 0.0;
  Signals signals{};
  // State.
  Vector5d z = Vector5d::Zero();  // [dx, de]; de unused without actuator
  double elevator_without_actuator = 0.0;

  LinearPlant(const SimulationSetup& setup, const SimulationOptions& o, const Timing& timing)
      : signals(make_signals(o)) {
    const auto method = o.linear_integrator;
    const double h = timing.sub_step_s;
    has_actuator = setup.controller.actuator_time_constant_s > 0.0;
    Eigen::MatrixXd A, B;
    if (has_actuator) {
      augmented_model(setup, A, B);
      const ZohMatrices m = sub_step_matrices(A, B, h, method);
      Ad5 = m.Ad;
      Bd5 = m.Bd;
      // The sub-steps composed: x_N = Ad^N x_0 + sum_j Ad^j Bd w.
      Ad5_sample = Matrix5d::Identity();
      for (int j = 0; j < timing.sub_steps; ++j) {
        Bd5_sample = (Ad5 * Bd5_sample + Bd5).eval();
        Ad5_sample = (Ad5 * Ad5_sample).eval();
      }
    }
    aircraft_model(setup, A, B);
    const ZohMatrices m = sub_step_matrices(A, B, h, method);
    Ad4 = m.Ad;
    Bd4 = m.Bd;
    Ad4_sample = Eigen::Matrix4d::Identity();
    for (int j = 0; j < timing.sub_steps; ++j) {
      Bd4_sample = (Ad4 * Bd4_sample + Bd4).eval();
      Ad4_sample = (Ad4 * Ad4_sample).eval();
    }
    c_nz = setup.aircraft.C.row(5);
    d_nz_elevator = setup.aircraft.D(5, kElevator);
    d_nz_throttle = setup.aircraft.D(5, kThrottle);
    gust_nz = setup.gust_nz;
    speed_m_s = setup.point.speed_m_s;
  }

  void reset(const Eigen::Vector4d& dx0) {
    z.setZero();
    z.head<4>() = dx0;
    elevator_without_actuator = 0.0;
  }
  Eigen::Vector4d perturbation() const { return z.head<4>(); }
  double elevator() const { return has_actuator ? z[4] : elevator_without_actuator; }
  /// The linear model's gust angle uses the trim speed.
  double alpha_gust(double t) const { return signals.gust_speed(t) / speed_m_s; }
  double nz(double throttle, double t) const {
    return c_nz * z.head<4>() + d_nz_elevator * elevator() + d_nz_throttle * throttle +
           gust_nz * alpha_gust(t);
  }
  /// One step over the whole period, command and throttle held, for a period without gust
  /// and without a binding limit (the caller checks).
  bool step_sample(double command, double throttle) {
    const Eigen::Vector3d w(command, throttle, 0.0);
    if (has_actuator) {
      const Vector5d next = Ad5_sample * z + Bd5_sample * w;
      z = next;
    } else {
      const Eigen::Vector4d next = Ad4_sample * z.head<4>() + Bd4_sample * w;
      z.head<4>() = next;
      elevator_without_actuator = command;
    }
    return z.allFinite();
  }
  bool step(double command, double throttle, double t, double h, const ActuatorStep& act) {
    const double gust = alpha_gust(t + 0.5 * h);  // held at the sub-step midpoint
    if (has_actuator && !act.rate_limited && !act.position_limited) {
      const Eigen::Vector3d w(command, throttle, gust);
      const Vector5d next = Ad5 * z + Bd5 * w;
      z = next;
    } else {
      const Eigen::Vector3d w(act.mean, throttle, gust);
      const Eigen::Vector4d next = Ad4 * z.head<4>() + Bd4 * w;
      z.head<4>() = next;
      if (has_actuator) {
        z[4] = act.end;
      } else {
        elevator_without_actuator = act.end;
      }
    }
    return z.allFinite();
  }
};

struct NonlinearPlant {
  const PlantParameters* plant = nullptr;
  double density = 0.0;
  std::array<double, 4> trim_x{};
  double trim_elevator = 0.0, trim_throttle = 0.0, trim_nz = 1.0;
  double tau = 0.0;
  double alpha_limit = kInf;
  bool stop_at_validity = true;
  Signals signals{};
  // State (absolute).
  std::array<double, 4> x{};
  double de = 0.0;
  SimulationStatus status = SimulationStatus::completed;
  std::string message;

  NonlinearPlant(const SimulationSetup& setup, const SimulationOptions& o)
      : plant(&setup.plant),
        density(setup.point.density_kg_m3),
        trim_x{setup.point.speed_m_s, setup.trim.alpha_rad, 0.0, setup.trim.theta_rad},
        trim_elevator(setup.trim.elevator_rad),
        trim_throttle(setup.trim.throttle),
        trim_nz(std::cos(setup.point.flight_path_rad)),
        tau(setup.controller.actuator_time_constant_s),
        alpha_limit(setup.plant.limits.alpha_limit_rad),
        stop_at_validity(o.stop_at_validity_limit),
        signals(make_signals(o)) {}

  void reset(const Eigen::Vector4d& dx0) {
    for (int i = 0; i < 4; ++i) x[i] = trim_x[i] + dx0[i];
    de = trim_elevator;
    status = SimulationStatus::completed;
    message.clear();
  }
  Eigen::Vector4d perturbation() const {
    return {x[0] - trim_x[0], x[1] - trim_x[1], x[2] - trim_x[2], x[3] - trim_x[3]};
  }
  double elevator() const { return de - trim_elevator; }
  double alpha_gust_at(const std::array<double, 4>& state, double t) const {
    return signals.gust_speed(t) / state[kV];
  }
  double alpha_gust(double t) const { return alpha_gust_at(x, t); }
  std::array<double, 4> derivative(const std::array<double, 4>& state, double elevator,
                                   double throttle, double t) const {
    return longitudinal_state_derivative(*plant, density, state, {elevator, throttle},
                                         alpha_gust_at(state, t));
  }
  /// Delta nz = V (q - alphadot) / g + cos(gamma) - cos(gamma0).
  double nz(double throttle, double t) const {
    const auto xdot = derivative(x, de, trim_throttle + throttle, t);
    return x[kV] * (x[kQ] - xdot[kAlpha]) / kGravity_m_s2 + std::cos(x[kTheta] - x[kAlpha]) -
           trim_nz;
  }

  bool step(double command, double throttle, double t, double h, const ActuatorStep& act) {
    const double dt = trim_throttle + throttle;
    // The actuator's path and the command are perturbations (Delta de): shifted to absolute.
    ActuatorStep path = act;
    path.end += trim_elevator;
    path.mean += trim_elevator;
    const auto f = [&](const std::array<double, 4>& s, double elevator, double time) {
      return derivative(s, elevator, dt, time);
    };
    const ActuatedState next =
        actuated_rk4_step(f, x, de, trim_elevator + command, path, tau, t, h);
    x = next.x;
    de = next.elevator;
    const bool finite =
        std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); }) &&
        std::isfinite(de);
    if (!finite || x[kV] <= 0.0) {
      status = SimulationStatus::diverged;
      message = !finite ? "the nonlinear state became non-finite at t = " + time_text(t + h) + " s"
                        : "the speed fell to " + fixed(x[kV], 2) +
                              " m/s at t = " + time_text(t + h) + " s";
      return false;
    }
    if (stop_at_validity && std::abs(x[kAlpha]) > alpha_limit) {
      status = SimulationStatus::beyond_validity;
      message = "|alpha| reached " + fixed(rad_to_deg(std::abs(x[kAlpha])), 2) +
                " deg, beyond the validity limit " + six_digits(rad_to_deg(alpha_limit)) +
                " deg, at t = " + time_text(t + h) + " s";
      return false;
    }
    return true;
  }
};

// ---------------------------------------------------------------------------------------
// The loop.

TrimReference make_trim_reference(const SimulationSetup& setup) {
  return {setup.point.speed_m_s,   setup.trim.alpha_rad, setup.trim.theta_rad,
          setup.trim.elevator_rad, setup.trim.throttle,  std::cos(setup.point.flight_path_rad)};
}

Eigen::Vector4d initial_perturbation(const SimulationOptions& o) {
  Eigen::Vector4d dx = Eigen::Vector4d::Zero();
  if (o.spec.scenario == Scenario::alpha_disturbance) dx[kAlpha] = o.spec.alpha_disturbance_rad;
  return dx;
}

// What one run has seen so far: the summary's peaks and counts, and the counts its fractions
// are made of.
struct LoopTally {
  SimulationSummary summary;
  int at_limit_steps = 0, rate_limited_steps = 0;                             ///< sub-steps
  int command_saturated = 0, integrator_stopped = 0, throttle_saturated = 0;  ///< samples
  /// A sub-step whose actuator position ends within kAtLimitTolerance_rad of its travel.
  void count_at_limit(double end, const ElevatorActuator& actuator) {
    at_limit_steps += (end <= actuator.min_rad + kAtLimitTolerance_rad ||
                       end >= actuator.max_rad - kAtLimitTolerance_rad);
  }
  void include_alpha(double alpha_rad) {
    summary.max_abs_alpha_rad = std::max(summary.max_abs_alpha_rad, std::abs(alpha_rad));
  }
};

// What stays fixed over one run.
struct LoopConstants {
  Timing timing;
  Ranges ranges;
  ElevatorActuator actuator;  ///< perturbation travel
  Signals signals;
  double sample_time_s = 0.0;   ///< T
  double trim_alpha_rad = 0.0;  ///< alpha at trim (max |alpha| is absolute)
  double sub_step_decay = 0.0;  ///< exp(-h / tau); 0 without a lag
};

LoopConstants loop_constants(const SimulationSetup& setup, const SimulationOptions& o) {
  LoopConstants k{make_timing(o),       make_ranges(setup, o), {}, make_signals(o),
                  o.spec.sample_time_s, setup.trim.alpha_rad,  0.0};
  const double tau = setup.controller.actuator_time_constant_s;
  k.actuator = {tau, k.ranges.rate, k.ranges.elevator_lo, k.ranges.elevator_hi};
  k.sub_step_decay = tau > 0.0 ? std::exp(-k.timing.sub_step_s / tau) : 0.0;
  return k;
}

// The sampled instant t_k into the history: the state, the elevator and the commands.
template <class Plant>
void record_instant(TimeHistory& hist, LoopTally& tally, const Plant& plant,
                    const SimulationSetup& setup, double t, const Eigen::Vector4d& dx,
                    const Command& c, double theta_ref) {
  const double elevator = plant.elevator();
  hist.t.push_back(t);
  hist.V.push_back(dx[kV]);
  hist.alpha.push_back(dx[kAlpha]);
  hist.q.push_back(dx[kQ]);
  hist.theta.push_back(dx[kTheta]);
  hist.elevator.push_back(elevator);
  hist.elevator_command.push_back(c.elevator);
  hist.throttle.push_back(c.throttle);
  hist.nz.push_back(plant.nz(c.throttle, t));
  hist.theta_ref.push_back(theta_ref);
  hist.alpha_gust.push_back(plant.alpha_gust(t));
  SimulationSummary& summary = tally.summary;
  tally.include_alpha(setup.trim.alpha_rad + dx[kAlpha]);
  summary.peak_elevator_rad = std::max(summary.peak_elevator_rad, std::abs(elevator));
  summary.peak_abs_elevator_rad =
      std::max(summary.peak_abs_elevator_rad, std::abs(setup.trim.elevator_rad + elevator));
}

// The linear plant over a period in which no limit can bind (the first-order actuator
// approaches a command inside its travel monotonically, fastest at the start) and no gust
// acts: one exact step, the composed sub-steps. False when the period does not qualify.
bool fly_period_exactly(LinearPlant& plant, LoopTally& tally, const LoopConstants& k, double t,
                        const Command& c, bool& finite) {
  const ElevatorActuator& actuator = k.actuator;
  const Signals& signals = k.signals;
  const double tau = actuator.time_constant_s;
  const double gap = std::abs(c.elevator - plant.elevator());
  const bool free_actuator = tau > 0.0 ? gap <= actuator.rate_limit_rad_s * tau
                                       : (gap == 0.0 || std::isinf(actuator.rate_limit_rad_s));
  const bool calm = signals.scenario != Scenario::vertical_gust ||
                    t + k.sample_time_s < signals.event_time_s ||
                    t > signals.event_time_s + signals.gust_duration_s;
  if (!free_actuator || !calm) return false;
  SimulationSummary& summary = tally.summary;
  summary.integration_steps += k.timing.sub_steps;
  summary.peak_elevator_rate_rad_s =
      std::max(summary.peak_elevator_rate_rad_s, tau > 0.0 ? gap / tau : (gap > 0.0 ? kInf : 0.0));
  // The actuator position after each sub-step: cmd - (cmd - de0) exp(-j h / tau).
  double distance = c.elevator - plant.elevator();
  for (int j = 0; j < k.timing.sub_steps; ++j) {
    distance *= k.sub_step_decay;
    tally.count_at_limit(c.elevator - distance, actuator);
  }
  finite = plant.step_sample(c.elevator, c.throttle);
  tally.include_alpha(k.trim_alpha_rad + plant.perturbation()[kAlpha]);
  return true;
}

// The plant over [t, t + T) in sub-steps through the actuator; false (with the end time
// set) when the plant left its valid region.
template <class Plant>
bool fly_sub_steps(Plant& plant, LoopTally& tally, const LoopConstants& k, double t,
                   const Command& c, double& end_time) {
  const ElevatorActuator& actuator = k.actuator;
  const double h = k.timing.sub_step_s;
  for (int j = 0; j < k.timing.sub_steps; ++j) {
    const double ts = t + j * h;
    const ActuatorStep act = actuator_step(actuator, plant.elevator(), c.elevator, h);
    SimulationSummary& summary = tally.summary;
    ++summary.integration_steps;
    summary.peak_elevator_rate_rad_s = std::max(summary.peak_elevator_rate_rad_s, act.peak_rate);
    tally.rate_limited_steps += act.rate_limited;
    tally.count_at_limit(act.end, actuator);
    if (!plant.step(c.elevator, c.throttle, ts, h, act)) {
      end_time = ts + h;
      return false;
    }
    tally.include_alpha(k.trim_alpha_rad + plant.perturbation()[kAlpha]);
  }
  return true;
}

// The summary's status, message and fractions once the loop has ended.
template <class Plant>
SimulationSummary finished_summary(const Plant& plant, LoopTally tally, bool running,
                                   double end_time, const SimulationOptions& o,
                                   double alpha_limit_rad) {
  SimulationSummary summary = std::move(tally.summary);
  if constexpr (std::is_same_v<Plant, NonlinearPlant>) {
    summary.status = plant.status;
    summary.message = plant.message;
  } else if (!running) {
    summary.status = SimulationStatus::diverged;
    summary.message = "the linear state became non-finite at t = " + time_text(end_time) + " s";
  }
  if (summary.message.empty()) {
    summary.message = "completed " + six_digits(o.spec.duration_s) + " s";
  }
  summary.end_time_s = end_time;
  summary.alpha_beyond_validity = summary.max_abs_alpha_rad > alpha_limit_rad;
  const double steps = std::max(1, summary.integration_steps);
  const double samples = std::max(1, summary.samples);
  summary.elevator_at_limit_fraction = tally.at_limit_steps / steps;
  summary.elevator_rate_limited_fraction = tally.rate_limited_steps / steps;
  summary.elevator_command_saturated_fraction = tally.command_saturated / samples;
  summary.integrator_stopped_fraction = tally.integrator_stopped / samples;
  summary.throttle_saturated_fraction = tally.throttle_saturated / samples;
  return summary;
}

// The sampled loop: at each t_k the controller samples the plant, the instant is recorded,
// then the plant flies the period with the commands held.
template <class Plant>
void run_loop(Plant& plant, const SimulationSetup& setup, const SimulationOptions& o,
              SimulationResult& result) {
  const auto start = std::chrono::steady_clock::now();
  const LoopConstants k = loop_constants(setup, o);
  const Timing& timing = k.timing;
  const Signals& signals = k.signals;

  result.scenario = o.spec.scenario;
  result.trim = make_trim_reference(setup);
  TimeHistory& hist = result.history;
  hist.clear();
  hist.reserve(static_cast<std::size_t>(timing.samples) + 1);
  LoopTally tally;
  tally.summary.sub_step_s = timing.sub_step_s;

  const Eigen::Vector4d dx0 = initial_perturbation(o);
  plant.reset(dx0);
  SampledController controller(setup, o, k.ranges);
  controller.reset(dx0, signals.theta_ref(0.0));

  bool running = true;
  double end_time = 0.0;
  for (int sample = 0; sample <= timing.samples && running; ++sample) {
    const double t = sample * k.sample_time_s;
    const Eigen::Vector4d dx = plant.perturbation();
    const double theta_ref = signals.theta_ref(t);
    const Command c = controller.update(dx, theta_ref, signals.doublet(t));
    record_instant(hist, tally, plant, setup, t, dx, c, theta_ref);
    end_time = t;
    if (sample == timing.samples) break;
    ++tally.summary.samples;
    tally.command_saturated += c.elevator_saturated;
    tally.integrator_stopped += c.integration_stopped;
    tally.throttle_saturated += c.throttle_saturated;
    if constexpr (std::is_same_v<Plant, LinearPlant>) {
      bool finite = true;
      if (fly_period_exactly(plant, tally, k, t, c, finite)) {
        if (!finite) {
          running = false;
          end_time = t + k.sample_time_s;
        }
        continue;
      }
    }
    running = fly_sub_steps(plant, tally, k, t, c, end_time);
  }
  result.summary = finished_summary(plant, std::move(tally), running, end_time, o,
                                    setup.plant.limits.alpha_limit_rad);
  result.summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

// ---------------------------------------------------------------------------------------

std::string SimulationSummary::one_line() const {
  // The completed run's message already says "completed ...": the status is not repeated.
  const std::string head =
      status == SimulationStatus::completed ? message : to_string(status) + ": " + message;
  char figures[256];
  std::snprintf(figures, sizeof figures,
                "; %d samples; peak |de| %.3g deg, peak |de_dot| %.3g deg/s; elevator at its "
                "limit %.3g %% of the time; %.3g ms",
                samples, rad_to_deg(peak_elevator_rad), rad_to_deg(peak_elevator_rate_rad_s),
                100.0 * elevator_at_limit_fraction, wall_time_s * 1e3);
  if (throttle_saturated_fraction > 0.0) {
    char throttle[96];
    std::snprintf(throttle, sizeof throttle, "; throttle at a limit %.3g %% of the samples",
                  100.0 * throttle_saturated_fraction);
    return head + figures + throttle;
  }
  return head + figures;
}

void TimeHistory::reserve(std::size_t samples) {
  for (auto* v : {&t, &V, &alpha, &q, &theta, &elevator, &elevator_command, &throttle, &nz,
                  &theta_ref, &alpha_gust}) {
    v->reserve(samples);
  }
}

void TimeHistory::clear() {
  for (auto* v : {&t, &V, &alpha, &q, &theta, &elevator, &elevator_command, &throttle, &nz,
                  &theta_ref, &alpha_gust}) {
    v->clear();
  }
}

SimulationSetup make_simulation_setup(const OpenLoopResult& open, const ControllerSpec& controller,
                                      const Gains& gains) {
  if (!open.ok()) {
    throw InputError("simulation: the design point has no trim to fly (" + open.trim.message + ")");
  }
  const double tau = controller.actuator_time_constant_s;
  if (!(tau >= 0.0) || !std::isfinite(tau)) {
    throw InputError(
        "simulation: controller.actuator_time_constant_s must be finite and >= 0 (got " +
        six_digits(tau) + ")");
  }
  SimulationSetup setup;
  setup.aircraft = open.model.state_space();
  setup.plant = open.plant;
  setup.point = open.point;
  setup.trim = open.trim.trim;
  setup.controller = controller;
  setup.gains = gains;

  // Gust column: xdot = -E^-1 F(0, x, u, alpha_gust), so d xdot / d alpha_gust = -E^-1 dF/dag,
  // with E = dF/dxdot in closed form (state_derivative_matrix) and dF/dag by forward-mode AD.
  using Jet1 = ceres::Jet<double, 1>;  // slot: alpha_gust
  const Jet1 zero(0.0);
  const std::array<Jet1, 4> xdot{zero, zero, zero, zero};
  const std::array<Jet1, 4> x{Jet1(setup.point.speed_m_s), Jet1(setup.trim.alpha_rad), zero,
                              Jet1(setup.trim.theta_rad)};
  const std::array<Jet1, 2> u{Jet1(setup.trim.elevator_rad), Jet1(setup.trim.throttle)};
  const std::array<Jet1, 4> r =
      longitudinal_residual(setup.plant, setup.point.density_kg_m3, xdot, x, u, Jet1(0.0, 0));
  const std::array<double, 4> gust_input =
      state_derivative_matrix(setup.plant, setup.point.density_kg_m3, setup.point.speed_m_s)
          .minus_inverse_times({r[0].v[0], r[1].v[0], r[2].v[0], r[3].v[0]});
  for (int i = 0; i < 4; ++i) setup.gust_input[i] = gust_input[i];
  // Delta nz = (V0/g)(dq - dalphadot) - sin(gamma0) dgamma: the gust enters through alphadot.
  setup.gust_nz = -setup.point.speed_m_s / kGravity_m_s2 * setup.gust_input[kAlpha];
  return setup;
}

SimulationOptions simulation_options(const Problem& problem) {
  SimulationOptions o;
  o.spec = problem.simulation;
  o.elevator = problem.elevator;
  return o;
}

void validate(const SimulationOptions& o) {
  const SimulationSpec& s = o.spec;
  if (!(s.duration_s > 0.0) || !std::isfinite(s.duration_s)) {
    invalid("duration_s", s.duration_s, "must be finite and > 0");
  }
  if (!(s.sample_time_s > 0.0) || !std::isfinite(s.sample_time_s)) {
    invalid("sample_time_s", s.sample_time_s, "must be finite and > 0");
  }
  if (s.sample_time_s > s.duration_s) {
    invalid("sample_time_s", s.sample_time_s,
            "must be <= duration_s (" + six_digits(s.duration_s) + ")");
  }
  if (!(s.integration_step_s > 0.0) || !std::isfinite(s.integration_step_s)) {
    invalid("integration_step_s", s.integration_step_s, "must be finite and > 0");
  }
  if (s.duration_s / std::min(s.integration_step_s, s.sample_time_s) > kMaxSubSteps) {
    invalid("integration_step_s", s.integration_step_s,
            "duration_s / integration_step_s must be <= " + six_digits(kMaxSubSteps));
  }
  for (const auto& [name, value] : {std::pair{"alpha_disturbance_rad", s.alpha_disturbance_rad},
                                    std::pair{"pitch_step_rad", s.pitch_step_rad},
                                    std::pair{"doublet_amplitude_rad", s.doublet_amplitude_rad},
                                    std::pair{"gust_speed_m_s", s.gust_speed_m_s}}) {
    if (!std::isfinite(value)) invalid(name, value, "must be finite");
  }
  if (!(s.doublet_half_period_s > 0.0) || !std::isfinite(s.doublet_half_period_s)) {
    invalid("doublet_half_period_s", s.doublet_half_period_s, "must be finite and > 0");
  }
  if (!(s.gust_duration_s > 0.0) || !std::isfinite(s.gust_duration_s)) {
    invalid("gust_duration_s", s.gust_duration_s, "must be finite and > 0");
  }
  if (!(o.event_time_s >= 0.0) || !std::isfinite(o.event_time_s)) {
    invalid("event_time_s", o.event_time_s, "must be finite and >= 0");
  }
  if (o.apply_limits) {
    if (!(o.elevator.position_limit_rad > 0.0)) {
      invalid("elevator.position_limit_rad", o.elevator.position_limit_rad, "must be > 0");
    }
    if (std::isnan(o.elevator.rate_limit_rad_s)) {
      invalid("elevator.rate_limit_rad_s", o.elevator.rate_limit_rad_s,
              "must be a number (<= 0 or infinite for no limit)");
    }
  }
}

// ---------------------------------------------------------------------------------------

struct LinearSimulator::Impl {
  SimulationSetup setup;
  SimulationOptions options;
  LinearPlant plant;
  Impl(const SimulationSetup& s, const SimulationOptions& o)
      : setup(s), options(o), plant(s, o, make_timing(o)) {}
};

LinearSimulator::LinearSimulator(const SimulationSetup& setup, const SimulationOptions& options) {
  validate(options);
  impl_ = new Impl(setup, options);
}
LinearSimulator::~LinearSimulator() { delete impl_; }
LinearSimulator::LinearSimulator(LinearSimulator&& other) noexcept : impl_(other.impl_) {
  other.impl_ = nullptr;
}
LinearSimulator& LinearSimulator::operator=(LinearSimulator&& other) noexcept {
  std::swap(impl_, other.impl_);
  return *this;
}

void LinearSimulator::run(SimulationResult& result) const {
  LinearPlant plant = impl_->plant;  // a copy of fixed-size matrices: no allocation
  result.plant = PlantModel::linear;
  run_loop(plant, impl_->setup, impl_->options, result);
}

SimulationResult LinearSimulator::run() const {
  SimulationResult result;
  run(result);
  return result;
}

SimulationResult simulate_linear(const SimulationSetup& setup, const SimulationOptions& options) {
  return LinearSimulator(setup, options).run();
}

SimulationResult simulate_nonlinear(const SimulationSetup& setup,
                                    const SimulationOptions& options) {
  validate(options);
  NonlinearPlant plant(setup, options);
  SimulationResult result;
  result.plant = PlantModel::nonlinear;
  run_loop(plant, setup, options, result);
  return result;
}

SimulationResult simulate(const SimulationSetup& setup, const SimulationOptions& options,
                          PlantModel plant) {
  return plant == PlantModel::linear ? simulate_linear(setup, options)
                                     : simulate_nonlinear(setup, options);
}

namespace {

// Where the controller's states sit in the sampled closed loop: after the plant's np states
// (the aircraft, then the actuator), the pitch integrator, the speed integrator and the
// prefilter, each present only when the law has it.
struct SampledLoopLayout {
  bool has_actuator = false, pid = false, auto_throttle = false, prefilter = false;
  Eigen::Index np = 0, i_theta = 0, i_speed = 0, i_filter = 0, n = 0;
};

SampledLoopLayout sampled_loop_layout(const SimulationSetup& setup, Eigen::Index np) {
  SampledLoopLayout l;
  l.has_actuator = setup.controller.actuator_time_constant_s > 0.0;
  l.pid = setup.controller.structure == ControllerStructure::pitch_attitude_pid;
  l.auto_throttle = setup.controller.auto_throttle;
  l.prefilter = l.pid && setup.gains.Tf_s > 0.0;
  l.np = np;
  l.i_theta = np;
  l.i_speed = np + (l.pid ? 1 : 0);
  l.i_filter = l.i_speed + (l.auto_throttle ? 1 : 0);
  l.n = l.i_filter + (l.prefilter ? 1 : 0);
  return l;
}

// The elevator command and the throttle as rows over the closed-loop state and the inputs
// [theta_ref, V_ref].
struct SampledLawRows {
  Eigen::RowVectorXd command, throttle;
  Eigen::RowVector2d command_in = Eigen::RowVector2d::Zero(),
                     throttle_in = Eigen::RowVector2d::Zero();
};

SampledLawRows sampled_law_rows(const Gains& g, const SampledLoopLayout& l, double T) {
  SampledLawRows r;
  r.command = Eigen::RowVectorXd::Zero(l.n);
  r.throttle = Eigen::RowVectorXd::Zero(l.n);
  if (l.pid) {
    // u = Kp (b r_f - theta) + Ki T (r_f - theta) + I(k-1) - Kd (q - c (r - r_f)/Tf),
    // de_cmd = -u; r_f = r without the prefilter (then no c term).
    const double kp = g.Kp + g.Ki * T;
    r.command(kTheta) = kp;
    r.command(kQ) = g.Kd;
    r.command(l.i_theta) = -1.0;
    if (l.prefilter) {
      r.command(l.i_filter) = -(g.Kp * g.b + g.Ki * T) + g.Kd * g.c / g.Tf_s;
      r.command_in(0) = -g.Kd * g.c / g.Tf_s;
    } else {
      r.command_in(0) = -(g.Kp * g.b + g.Ki * T);
    }
  } else {
    r.command(kQ) = g.Kq;
  }
  if (l.auto_throttle) {
    // dt = (Kp_V + Ki_V T)(V_ref - V) + J(k-1).
    const double kv = g.Kp_V + g.Ki_V * T;
    r.throttle(kV) = -kv;
    r.throttle(l.i_speed) = 1.0;
    r.throttle_in(1) = kv;
  }
  return r;
}

// The controller's own states: the integrators and the prefilter, rows of A and B (inputs
// [theta_ref, V_ref]).
void add_sampled_law_states(const Gains& g, const SampledLoopLayout& l, double T,
                            Eigen::MatrixXd& A, Eigen::MatrixXd& B) {
  if (l.pid) {
    // I(k) = I(k-1) + Ki T (r_f - theta(k)).
    A(l.i_theta, l.i_theta) = 1.0;
    A(l.i_theta, kTheta) = -g.Ki * T;
    if (l.prefilter) {
      A(l.i_theta, l.i_filter) = g.Ki * T;
    } else {
      B(l.i_theta, 0) = g.Ki * T;
    }
  }
  if (l.prefilter) {
    // r_f(k+1) = phi r_f(k) + (1 - phi) r(k).
    const double phi = std::exp(-T / g.Tf_s);
    A(l.i_filter, l.i_filter) = phi;
    B(l.i_filter, 0) = 1.0 - phi;
  }
  if (l.auto_throttle) {
    // J(k) = J(k-1) + Ki_V T (V_ref - V(k)).
    A(l.i_speed, l.i_speed) = 1.0;
    A(l.i_speed, kV) = -g.Ki_V * T;
    B(l.i_speed, 1) = g.Ki_V * T;
  }
}

void name_sampled_loop(DiscreteStateSpace& d, const SampledLoopLayout& l) {
  d.states = {"V", "alpha", "q", "theta"};
  if (l.has_actuator) d.states.push_back("elevator");
  if (l.pid) d.states.push_back("int_theta_error_times_Ki");
  if (l.auto_throttle) d.states.push_back("int_speed_error_times_Ki_V");
  if (l.prefilter) d.states.push_back("theta_ref_filtered");
  d.inputs = {"theta_ref"};
  if (l.auto_throttle) d.inputs.push_back("V_ref");
  d.outputs = d.states;
}

}  // namespace

namespace {

// The closed-loop transition A (l.n x l.n) and, when `inputs` is given, the input matrix over
// [theta_ref, V_ref] (l.n x 2).
SampledLoopLayout sampled_loop_matrices(const SimulationSetup& setup, double T, Eigen::MatrixXd& A,
                                        Eigen::MatrixXd* inputs) {
  Eigen::MatrixXd Ac, Bc;
  if (setup.controller.actuator_time_constant_s > 0.0) {
    augmented_model(setup, Ac, Bc);
  } else {
    aircraft_model(setup, Ac, Bc);
  }
  const ZohMatrices plant = zoh_matrices(Ac, Bc.leftCols(2), T);  // [de(_cmd), dt]
  const SampledLoopLayout l = sampled_loop_layout(setup, plant.Ad.rows());
  const SampledLawRows law = sampled_law_rows(setup.gains, l, T);
  A = Eigen::MatrixXd::Zero(l.n, l.n);
  A.topLeftCorner(l.np, l.np) = plant.Ad;
  A.topRows(l.np) += plant.Bd.col(0) * law.command + plant.Bd.col(1) * law.throttle;
  Eigen::MatrixXd Bfull = Eigen::MatrixXd::Zero(l.n, 2);
  if (inputs) {
    Bfull.topRows(l.np) = plant.Bd.col(0) * law.command_in + plant.Bd.col(1) * law.throttle_in;
  }
  add_sampled_law_states(setup.gains, l, T, A, Bfull);
  if (inputs) *inputs = std::move(Bfull);
  return l;
}

}  // namespace

DiscreteStateSpace sampled_closed_loop(const SimulationSetup& setup, double sample_time_s) {
  DiscreteStateSpace d;
  d.sample_time_s = sample_time_s;
  Eigen::MatrixXd Bfull;
  const SampledLoopLayout l = sampled_loop_matrices(setup, sample_time_s, d.A, &Bfull);
  const Eigen::Index m = l.auto_throttle ? 2 : 1;
  d.B = Bfull.leftCols(m);
  d.C = Eigen::MatrixXd::Identity(l.n, l.n);
  d.D = Eigen::MatrixXd::Zero(l.n, m);
  name_sampled_loop(d, l);
  return d;
}

Eigen::MatrixXd sampled_closed_loop_transition(const SimulationSetup& setup,
                                               double sample_time_s) {
  Eigen::MatrixXd A;
  sampled_loop_matrices(setup, sample_time_s, A, nullptr);
  return A;
}

}  // namespace morphfq
