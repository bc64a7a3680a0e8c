#pragma once
// The airspeed's answer to the commands of the pitch-attitude loop, exact (from the
// eigen-decomposition of the closed loop, no time stepping), for reports: how much speed a
// theta_ref step costs, and with the auto-throttle how the speed follows its own reference.
#include <limits>

#include "morphfq/analysis/command_response.hpp"
#include "morphfq/core/state_space.hpp"

namespace morphfq {

struct SpeedResponse {
  bool computed = false;  ///< false: the closed loop has no steady state or is not diagonalisable
  /// After a theta_ref step, per degree of command (m/s per deg): V - V0 where |V - V0| is
  /// largest over the response (found on 4000 points up to five times the slowest time
  /// constant, the exponentials advanced by one product a point, then polished to the
  /// extremum, a root of V', by bisection; or its final value), and V(t -> inf) - V0.
  double peak_speed_change_m_s_per_deg = std::numeric_limits<double>::quiet_NaN();
  double final_speed_change_m_s_per_deg = std::numeric_limits<double>::quiet_NaN();
  /// When that largest change occurs; +inf when it is the final value (V approaches it).
  double peak_time_s = std::numeric_limits<double>::quiet_NaN();
  /// The loop has a speed reference (the auto-throttle): `speed_step` holds the figures of V
  /// after a unit V_ref step (rise, settling, overshoot, steady-state error; its "elevator"
  /// figures are V's own peak) in the settling band of the command response.
  bool speed_command = false;
  CommandResponse speed_step;
};

/// The speed response of `closed_loop` (closed_loop.hpp: input 0 theta_ref, input 1 V_ref
/// when `speed_command`), state `speed_state` the airspeed perturbation (m/s; theta_ref in rad).
SpeedResponse speed_response(const StateSpace& closed_loop, int speed_state, bool speed_command,
                             double settling_band_pct = 2.0);

}  // namespace morphfq
