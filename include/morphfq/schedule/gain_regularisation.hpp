#pragma once
// The tie-break of the min_drag / min_power grid designs' gains stage (docs/schedule.md "The
// gains stage"). The drag depends on the shape alone, so every Level-1 gain set at the designed
// shape is optimal; the gains stage takes the largest design margin. That margin is nearly flat
// in Ki and jumps where the closed-loop mode naming switches pole pairs, so an unregularised
// search wanders to the box bound and to designs that keep their margin at the grid point but
// not half a cell away, where the verification judges the schedule. Its penalty:
//   P(K) = w_n * sum_k max(0, m_floor - m_k(K)) + w_e * sum_i (K_i / K_i,upper)^2,
// m_k the design margin at the points half a grid cell away in +-V and +-h (inside the
// envelope) of what the bilinear schedule flies there: toward an already designed neighbour
// the mean of the candidate (the grid point's shape, gains K) and the neighbour's design, the
// edge midpoint the verification judges; toward a neighbour still to be designed the candidate
// itself (that neighbour's own stage then judges the midpoint). A point that does not trim is
// skipped (the gains cannot change the trim). m_floor = required_margin + margin_reserve; the
// effort sum runs over the structure's feedback gains (GainInfo::effort). The max_margin grid
// designs take the same penalty in their own search (the morphing free: the half-cell points
// fly the candidate's shape; a half-cell point that does not trim is skipped there too).
#include <functional>
#include <vector>

#include "morphfq/control/design.hpp"
#include "morphfq/schedule/schedule.hpp"

namespace morphfq {

/// The points half a grid cell from (V, h) in +V, -V, +h, -h that lie inside the envelope
/// (within 1e-9), with the morphing state (lambda, rho) and the schedule's flight path.
std::vector<OperatingPoint> half_cell_points(const ScheduleOptions& options, double speed_m_s,
                                             double altitude_m, double lambda, double rho);

/// The mean of two designs, every field: what the bilinear schedule flies at the midpoint of
/// the grid edge between them.
DesignPoint midpoint_design(const DesignPoint& a, const DesignPoint& b);

/// P(K) above for the gains stage at `point` (its lambda, rho: the designed shape), weights
/// options.gain_neighbourhood_weight and options.gain_effort_weight; `gains_options` are the
/// stage's design options (requirements, controller, constraints; the category at each
/// half-cell point follows the envelope's region rule); `designed` the grid neighbours already
/// designed (their designs are copied). Each call counts its half-cell evaluations into
/// *evaluations (when not null). `model` must outlive the returned function.
std::function<double(const DesignPoint&)> gain_stage_penalty(
    const AircraftModel& model, const ScheduleOptions& options, const DesignOptions& gains_options,
    const OperatingPoint& point, const std::vector<const SchedulePoint*>& designed,
    int* evaluations);

}  // namespace morphfq
