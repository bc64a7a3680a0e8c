#include "morphfq/simulation/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace morphfq {

ActuatorStep actuator_step(const ElevatorActuator& actuator, double start, double command,
                           double h) {
  const double tau = actuator.time_constant_s, rate = actuator.rate_limit_rad_s;
  const double lo = actuator.min_rad, hi = actuator.max_rad;
  ActuatorStep a;
  const double distance = command - start;
  const double sign = distance >= 0.0 ? 1.0 : -1.0;
  const double gap = std::abs(distance);
  if (tau > 0.0) {
    if (gap <= rate * tau) {
      const double decay = std::exp(-h / tau);
      a.end = command - distance * decay;
      a.mean = command - distance * (tau / h) * (1.0 - decay);
      a.peak_rate = gap / tau;
    } else {
      a.rate_limited = true;
      a.peak_rate = rate;
      const double ramp_time = (gap - rate * tau) / rate;
      if (ramp_time >= h) {
        a.end = start + sign * rate * h;
        a.mean = start + 0.5 * sign * rate * h;
      } else {
        const double remaining = h - ramp_time;
        const double decay = std::exp(-remaining / tau);
        const double left = sign * rate * tau;  // command - position when the ramp ends
        const double ramp_end = command - left;
        a.end = command - left * decay;
        a.mean = (0.5 * (start + ramp_end) * ramp_time +
                  (command * remaining - left * tau * (1.0 - decay))) /
                 h;
      }
    }
  } else if (std::isinf(rate) || gap <= 0.0) {
    a.end = a.mean = command;
    a.peak_rate = gap > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
  } else {
    a.peak_rate = rate;
    const double reach_time = gap / rate;
    if (reach_time >= h) {
      a.rate_limited = true;
      a.end = start + sign * rate * h;
      a.mean = start + 0.5 * sign * rate * h;
    } else {
      a.end = command;
      a.mean = (0.5 * (start + command) * reach_time + command * (h - reach_time)) / h;
    }
  }
  if (a.end < lo || a.end > hi) {
    a.position_limited = true;
    a.end = std::clamp(a.end, lo, hi);
    a.mean = std::clamp(a.mean, lo, hi);
  }
  return a;
}

}  // namespace morphfq
