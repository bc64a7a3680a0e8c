#include "morphfq/robust/requirement_margins.hpp"

namespace morphfq {

namespace {
constexpr double kUntrimmedMargin = -10.0;
static_assert(kRequirementNames[kCommandRequirementFirst] == kCommandMarginNames[0] &&
              kRequirementNames[kCommandRequirementFirst + kCommandMarginCount - 1] ==
                  kCommandMarginNames[kCommandMarginCount - 1]);
}  // namespace

std::array<bool, kRequirementCount> required_requirements(const DesignOptions& options) {
  const bool frequency = options.requirements.category != FlightCategory::B;
  const bool loop = options.require_loop_margins;
  const CommandResponseRequirement& c = options.requirements.command_response;
  const bool tracks = options.controller.structure == ControllerStructure::pitch_attitude_pid;
  return {true,
          true,
          true,
          frequency,
          true,
          loop,
          loop,
          tracks && c.settling_time_s.has_value(),
          tracks && c.overshoot_pct.has_value(),
          tracks && c.rise_time_s.has_value(),
          tracks && c.steady_state_error_pct.has_value(),
          options.requirements.bandwidth,
          options.requirements.closed_loop_poles.required,
          options.requirements.sampled_loop_tolerance.has_value(),
          options.requirements.throttle_reserve.has_value(),
          options.requirements.elevator_reserve_rad.has_value()};
}

std::array<double, kRequirementCount> requirement_margins(const CandidateEvaluation& e) {
  std::array<double, kRequirementCount> m{};
  if (!e.trimmed) {
    m.fill(kUntrimmedMargin);
    return m;
  }
  for (int i = 0; i < 4; ++i) m[static_cast<std::size_t>(i)] = e.quality_margins[i];
  m[4] = e.decay_margin;
  m[5] = e.gain_margin_normalised;
  m[6] = e.phase_margin_normalised;
  for (int k = 0; k < kCommandMarginCount; ++k) {
    m[static_cast<std::size_t>(kCommandRequirementFirst + k)] = e.command_margins[k];
  }
  m[11] = e.bandwidth_margin;
  m[12] = e.pole_margin;
  m[13] = e.sampled_loop_margin;
  m[14] = e.throttle_margin;
  m[15] = e.elevator_margin;
  return m;
}

std::string_view failed_requirement(const CandidateEvaluation& e, const DesignOptions& options) {
  if (!e.trimmed) return "trim";
  if (e.feasible) return "";
  const auto margins = requirement_margins(e);
  const auto required = required_requirements(options);
  std::size_t worst = kRequirementCount;
  for (std::size_t i = 0; i < margins.size(); ++i) {
    if (required[i] && margins[i] < 0.0 &&
        (worst == kRequirementCount || margins[i] < margins[worst])) {
      worst = i;
    }
  }
  if (worst == kRequirementCount) return e.stable ? "level" : "decay_rate";
  return kRequirementNames[worst];
}

}  // namespace morphfq
