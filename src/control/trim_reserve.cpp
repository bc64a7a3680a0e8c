#include "morphfq/control/trim_reserve.hpp"

#include <algorithm>
#include <cmath>

namespace morphfq {

namespace {
constexpr double kReserveMarginClamp = 10.0;
double clamp_reserve_margin(double m) {
  return std::isnan(m) ? -kReserveMarginClamp
                       : std::clamp(m, -kReserveMarginClamp, kReserveMarginClamp);
}
}  // namespace

double throttle_reserve_margin(double throttle, const TrimLimits& limits, double reserve) {
  const double kept = reserve * (limits.throttle_max - limits.throttle_min);
  const double room = std::min(throttle - limits.throttle_min, limits.throttle_max - throttle);
  return clamp_reserve_margin((room - kept) / kept);
}

double elevator_reserve_margin(double elevator_rad, const TrimLimits& limits, double reserve_rad) {
  const double room = limits.elevator_limit_rad - std::abs(elevator_rad);
  return clamp_reserve_margin((room - reserve_rad) / reserve_rad);
}

}  // namespace morphfq
