#pragma once
// The elevator actuator of every sampled loop (simulate, validation, the schedule transition):
// a first-order lag with a rate limit and a travel, solved exactly over a sub-step with the
// command held, and the RK4 sub-step of a nonlinear aircraft driven through it.
#include <array>
#include <limits>

#include "morphfq/core/rk4.hpp"

namespace morphfq {

/// de_dot = sat_r((de_cmd - de) / tau), de within [min_rad, max_rad]. The travel is given in
/// the coordinates of the command (absolute, or perturbation about the trim).
struct ElevatorActuator {
  double time_constant_s = 0.0;  ///< tau >= 0, s; 0: no lag (the command reached at rate r)
  double rate_limit_rad_s = std::numeric_limits<double>::infinity();  ///< r > 0; inf: none
  double min_rad = -std::numeric_limits<double>::infinity();          ///< lower travel limit
  double max_rad = std::numeric_limits<double>::infinity();           ///< upper travel limit
};

/// The actuator over one sub-step with the command held.
struct ActuatorStep {
  double end = 0.0;        ///< position at the end of the sub-step
  double mean = 0.0;       ///< mean position over the sub-step
  double peak_rate = 0.0;  ///< largest |rate| within the sub-step, rad/s
  bool rate_limited = false;
  bool position_limited = false;
};

/// The exact path over h seconds from `start` toward `command`: with tau > 0 the actuator moves
/// at the rate limit r until |cmd - de| = r tau, then exponentially; with tau = 0 it moves
/// toward the command at the rate r (instantly when r is infinite). Then the travel clamps the
/// end and mean positions.
ActuatorStep actuator_step(const ElevatorActuator& actuator, double start, double command,
                           double h);

/// The aircraft state [V, alpha, q, theta] and the elevator after one sub-step.
struct ActuatedState {
  std::array<double, 4> x{};
  double elevator = 0.0;
};

/// One sub-step of h seconds of a nonlinear aircraft xdot = f(x, de, t) (f returns
/// std::array<double, 4>) through the actuator, the command held, given the actuator's path
/// over the sub-step (actuator_step, the same coordinates as `elevator` and `command`):
/// while no limit binds and tau > 0, RK4 on [x, de] with de_dot = (de_cmd - de) / tau;
/// otherwise RK4 on x with de held at the path's mean, de ending at the path's end.
template <class Derivative>
ActuatedState actuated_rk4_step(const Derivative& f, const std::array<double, 4>& x,
                                double elevator, double command, const ActuatorStep& path,
                                double time_constant_s, double t, double h) {
  if (time_constant_s > 0.0 && !path.rate_limited && !path.position_limited) {
    using State = std::array<double, 5>;
    const auto augmented = [&](const State& s, double time) {
      const std::array<double, 4> xd = f(std::array<double, 4>{s[0], s[1], s[2], s[3]}, s[4], time);
      return State{xd[0], xd[1], xd[2], xd[3], (command - s[4]) / time_constant_s};
    };
    const State next = rk4_step(augmented, State{x[0], x[1], x[2], x[3], elevator}, t, h);
    return {{next[0], next[1], next[2], next[3]}, next[4]};
  }
  const auto held = [&](const std::array<double, 4>& s, double time) {
    return f(s, path.mean, time);
  };
  return {rk4_step(held, x, t, h), path.end};
}

}  // namespace morphfq
