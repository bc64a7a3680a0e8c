#pragma once
// MIL-F-8785C flight phase category and aircraft class.
#include <optional>
#include <string>
#include <string_view>

#include "morphfq/analysis/command_response_spec.hpp"
#include "morphfq/core/enum_names.hpp"

namespace morphfq {

/// A: rapid manoeuvring / precision tracking; B: gradual manoeuvring (cruise, climb);
/// C: terminal phases (take-off, approach, landing).
enum class FlightCategory { A, B, C };
/// I small light; II medium; III large heavy; IV highly manoeuvrable.
enum class AircraftClass { I, II, III, IV };

inline constexpr EnumNames<FlightCategory, 3> kFlightCategoryNames{"flight category",
                                                                   {{
                                                                       {FlightCategory::A, "A"},
                                                                       {FlightCategory::B, "B"},
                                                                       {FlightCategory::C, "C"},
                                                                   }}};
inline std::string to_string(FlightCategory value) { return kFlightCategoryNames.name(value); }
/// Throws InputError naming the valid names.
inline FlightCategory flight_category_from_string(std::string_view text) {
  return kFlightCategoryNames.from_name(text);
}
inline constexpr EnumNames<AircraftClass, 4> kAircraftClassNames{"aircraft class",
                                                                 {{
                                                                     {AircraftClass::I, "I"},
                                                                     {AircraftClass::II, "II"},
                                                                     {AircraftClass::III, "III"},
                                                                     {AircraftClass::IV, "IV"},
                                                                 }}};
inline std::string to_string(AircraftClass value) { return kAircraftClassNames.name(value); }
/// Throws InputError naming the valid names.
inline AircraftClass aircraft_class_from_string(std::string_view text) {
  return kAircraftClassNames.from_name(text);
}

/// The requirement on the closed-loop modes other than the phugoid and short period
/// (problem keys `requirements.closed_loop_poles.*`; analysis/closed_loop_poles.hpp).
struct ClosedLoopPoleRequirement {
  /// A design constraint when true (set by giving the section in the problem file); the
  /// poles are judged and reported either way.
  bool required = false;
  /// An oscillatory pair other than the phugoid and short period needs zeta >= this, [0, 1].
  double min_zeta = 0.35;
  /// A real root other than those that carries more than this share of the theta command
  /// response (residue share, [0, 1)) ...
  double theta_share_limit = 0.05;
  /// ... needs a time constant 1/|Re s| at most this, s (> 0).
  double max_time_constant_s = 5.0;
};

/// The flying-quality requirement: MIL-F-8785C flight-phase category and aircraft class.
struct RequirementsSpec {
  FlightCategory category = FlightCategory::B;
  AircraftClass aircraft_class = AircraftClass::I;
  CommandResponseRequirement command_response;  ///< requirements.command_response
  ClosedLoopPoleRequirement closed_loop_poles;
  /// `requirements.bandwidth: true`: the MIL-STD-1797A pitch-attitude bandwidth and phase
  /// delay must be Level 1 for the category (a design constraint; analysis/bandwidth.hpp).
  bool bandwidth = false;
  /// The closed loop must also be Level 1 by its low-order equivalent system (LOES fit,
  /// analysis/equivalent_system.hpp; problem key requirements.equivalent_system).
  bool equivalent_system = false;
  /// requirements.equivalent_system_band_rad_s [lower, upper]: the LOES fit band of analyze,
  /// design and the search (MIL-STD-1797A's 0.1-10 rad/s unless given; narrow it when the
  /// phugoid lies inside the band, docs/equivalent-systems.md).
  double equivalent_system_band_lower_rad_s = 0.1;
  double equivalent_system_band_upper_rad_s = 10.0;
  /// requirements.sampled_loop_tolerance, in (0, 1): the loop sampled at the controller's
  /// sample time (simulation.sample_time_s; exact ZOH plant, discrete PID) must keep the
  /// short period's and the phugoid's zeta and wn within this fraction of the continuous
  /// design's (simulation/sampled_loop.hpp; a design constraint whose margin joins the design
  /// margin, and the validation's sampled-loop tolerance). Unset: not required, and the
  /// validation keeps its default 0.05.
  std::optional<double> sampled_loop_tolerance;
  /// requirements.throttle_reserve, in (0, 0.5): the trim throttle must leave at least this
  /// fraction of the throttle range free on each side (throttle_min + r (max - min) <= dt <=
  /// throttle_max - r (max - min)), so that the auto-throttle (or the pilot) can still take
  /// thrust off and add it. Margin (min(dt - min, max - dt) - r (max - min)) / (r (max - min)),
  /// a design constraint whose margin joins the design margin. No standard gives the value: it
  /// is the designer's (docs/trim-reserves.md). Unset: not required.
  std::optional<double> throttle_reserve;
  /// requirements.elevator_reserve_deg, in (0, 60) deg (held in rad): the trim elevator must
  /// leave at least this much of its travel (|de| <= limit - r), for the attitude loop's
  /// commands. Margin (limit - |de| - r) / r, a design constraint like throttle_reserve. The
  /// value is the designer's (e.g. the peak elevator per degree of command times the largest
  /// command). Unset: not required.
  std::optional<double> elevator_reserve_rad;
};

}  // namespace morphfq
