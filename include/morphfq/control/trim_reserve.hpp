#pragma once
// The control travel a trim leaves for the loops that fly from it: the margins of
// requirements.throttle_reserve (the auto-throttle's, or the pilot's, thrust to take off and to
// add) and requirements.elevator_reserve_deg (the attitude loop's elevator for its commands).
// Normalised like every design margin: >= 0 when met, 1 when twice the reserve is left.
#include "morphfq/model/plant.hpp"

namespace morphfq {

/// (min(dt - dt_min, dt_max - dt) - r (dt_max - dt_min)) / (r (dt_max - dt_min)), reserve r in
/// (0, 0.5) of the throttle range, clamped to [-10, 10].
double throttle_reserve_margin(double throttle, const TrimLimits& limits, double reserve);

/// (limit - |de| - r) / r, reserve r > 0 (rad) of the elevator's travel, clamped to [-10, 10].
double elevator_reserve_margin(double elevator_rad, const TrimLimits& limits, double reserve_rad);

}  // namespace morphfq
