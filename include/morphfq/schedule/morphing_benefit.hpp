#pragma once
// What morphing buys over the envelope: the scheduled aircraft's trim drag, L/D, power and
// throttle against the unmorphed aircraft (lambda = rho = 0) flying with its own Level-1 gains.
#include <optional>
#include <string>
#include <vector>

#include "morphfq/control/design.hpp"
#include "morphfq/model/trim_performance.hpp"

namespace morphfq {

/// One flight condition.
struct MorphingBenefit {
  double speed_m_s = 0.0, altitude_m = 0.0;
  TrimPerformance morphed;    ///< at the scheduled (lambda, rho)
  TrimPerformance unmorphed;  ///< at lambda = rho = 0
  /// The unmorphed aircraft's own gain design (fix_morphing at 0, 0): is it Level 1 there?
  bool unmorphed_level1 = false;
  double unmorphed_margin = 0.0;
  /// Whether the scheduled (morphed) aircraft meets every requirement there (the caller's
  /// verdict: the grid design's or the verification's `feasible`).
  bool morphed_level1 = false;
  /// 100 (unmorphed - morphed) / unmorphed for drag and power; 100 (morphed - unmorphed) /
  /// unmorphed for L/D. Zero when either does not trim (then `comparable` is false).
  double drag_saving_pct = 0.0, power_saving_pct = 0.0, lift_to_drag_gain_pct = 0.0;
  bool comparable = false;
};

/// A cheap start for the unmorphed aircraft's gain design: a local search (design.local) from
/// `gains` with this budget; only when it ends without a Level-1 design does the full search
/// (design.algorithm, design.max_evaluations) run.
struct UnmorphedWarmStart {
  Gains gains;
  int evaluations = 150;  ///< >= 1
};

/// The benefit at `point` of flying (lambda, rho) instead of the unmorphed shape. `design`
/// gives the requirements and search settings of the unmorphed aircraft's gain design
/// (its morphing is fixed at 0, 0; its budget is kept). The drag, power and throttle figures
/// depend on the trims only; the gain design decides unmorphed_level1 and unmorphed_margin.
MorphingBenefit morphing_benefit(const AircraftModel& model, const OperatingPoint& point,
                                 double lambda, double rho, const DesignOptions& design,
                                 const std::optional<UnmorphedWarmStart>& warm_start = {});

/// The envelope summary of a set of conditions.
struct EnvelopeBenefit {
  std::vector<MorphingBenefit> points;
  int comparable_points = 0;
  /// Points where the morphed aircraft meets every requirement and the unmorphed one, with
  /// its own gains, does not (or does not trim): there morphing is what makes the design.
  int enabling_points = 0;
  double mean_drag_saving_pct = 0.0, max_drag_saving_pct = 0.0;
  double mean_power_saving_pct = 0.0, max_power_saving_pct = 0.0;
  /// False when no comparable point saves more than 0.05 % drag: lambda = rho = 0 is (near)
  /// optimal everywhere and morphing does not pay in drag over this envelope.
  bool morphing_helps = false;
  std::string note;  ///< one line for the summary: the drag and power
  /// With enabling_points > 0, one more line: at how many points only morphing meets the
  /// requirements (else empty).
  std::string enabling_note;
};

EnvelopeBenefit summarise_benefit(std::vector<MorphingBenefit> points);

}  // namespace morphfq
