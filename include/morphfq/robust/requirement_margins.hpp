#pragma once
// The margins of every requirement a design is judged by, named, from one candidate
// evaluation: what the Monte Carlo, the worst-case search and the sensitivity look at.
#include <array>
#include <string_view>

#include "morphfq/control/design.hpp"

namespace morphfq {

inline constexpr int kRequirementCount = 16;
/// FQ checks (FlyingQualities order), the closed-loop decay rate, the loop margins, the
/// command-response figures (command_response_margins order), the bandwidth, the
/// closed-loop poles, the sampled loop and the trim's throttle and elevator reserves.
inline constexpr std::array<std::string_view, kRequirementCount> kRequirementNames = {
    "phugoid_damping",
    "short_period_damping",
    "cap",
    "short_period_frequency",
    "decay_rate",
    "gain_margin",
    "phase_margin",
    "settling_time",
    "overshoot",
    "rise_time",
    "steady_state_error",
    "bandwidth",
    "closed_loop_poles",
    "sampled_loop",
    "throttle_reserve",
    "elevator_reserve"};
/// Where the command-response figures start in kRequirementNames.
inline constexpr int kCommandRequirementFirst = 7;

/// Which requirements the options ask for: the minimum short-period frequency only in
/// categories A and C (MIL-F-8785C sets none for B), the loop margins when
/// require_loop_margins, each command-response figure given in requirements.command_response
/// (pitch_attitude_pid: the law with a theta_ref), requirements.bandwidth,
/// requirements.closed_loop_poles, requirements.sampled_loop_tolerance,
/// requirements.throttle_reserve and requirements.elevator_reserve_deg when given.
std::array<bool, kRequirementCount> required_requirements(const DesignOptions& options);

/// The normalised margins (>= 0: met) in kRequirementNames order, as design.hpp defines them
/// (clamped to [-10, 10]); all -10 when the candidate does not trim.
std::array<double, kRequirementCount> requirement_margins(const CandidateEvaluation& e);

/// The requirement a candidate fails ("trim", or the name of its smallest required margin
/// below 0), or "" when it meets every requirement.
std::string_view failed_requirement(const CandidateEvaluation& e, const DesignOptions& options);

}  // namespace morphfq
