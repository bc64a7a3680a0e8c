#include "morphfq/schedule/morphing_benefit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace morphfq {

namespace {

// Savings below this share are the search's tolerance, not a benefit.
constexpr double kNoBenefitPct = 0.05;

double saving_pct(double unmorphed, double morphed) {
  return 100.0 * (unmorphed - morphed) / unmorphed;
}

// The unmorphed aircraft's own gain design at lambda = rho = 0: the local search from the
// warm start when it finds a Level-1 design, else the full search.
DesignResult unmorphed_design(const AircraftModel& model, const OperatingPoint& point,
                              const DesignOptions& design,
                              const std::optional<UnmorphedWarmStart>& warm_start) {
  DesignOptions own = design;
  own.fix_morphing = true;
  own.fix_gains = false;
  own.initial.reset();
  own.anchor.reset();
  own.anchor_weight = 0.0;
  OperatingPoint unmorphed_point = point;
  unmorphed_point.lambda = 0.0;
  unmorphed_point.rho = 0.0;
  if (warm_start) {
    DesignOptions local = own;
    local.initial = DesignPoint{0.0, 0.0, warm_start->gains};
    local.algorithm = "none";
    if (local.local == "none") local.local = "LN_COBYLA";
    local.max_evaluations = warm_start->evaluations;
    DesignResult r = design_controller(model, unmorphed_point, local);
    if (r.feasible) return r;
  }
  return design_controller(model, unmorphed_point, own);
}

}  // namespace

MorphingBenefit morphing_benefit(const AircraftModel& model, const OperatingPoint& point,
                                 double lambda, double rho, const DesignOptions& design,
                                 const std::optional<UnmorphedWarmStart>& warm_start) {
  MorphingBenefit b;
  b.speed_m_s = point.speed_m_s;
  b.altitude_m = point.altitude_m;
  b.morphed = trim_performance(model, point, lambda, rho);
  b.unmorphed = trim_performance(model, point, 0.0, 0.0);
  if (b.unmorphed.trimmed) {
    const DesignResult r = unmorphed_design(model, point, design, warm_start);
    b.unmorphed_level1 = r.feasible;
    b.unmorphed_margin = r.margin;
  }
  b.comparable = b.morphed.trimmed && b.unmorphed.trimmed;
  if (b.comparable) {
    b.drag_saving_pct = saving_pct(b.unmorphed.drag_N, b.morphed.drag_N);
    b.power_saving_pct = saving_pct(b.unmorphed.power_required_W, b.morphed.power_required_W);
    b.lift_to_drag_gain_pct = -saving_pct(b.unmorphed.lift_to_drag, b.morphed.lift_to_drag);
  }
  return b;
}

EnvelopeBenefit summarise_benefit(std::vector<MorphingBenefit> points) {
  EnvelopeBenefit e;
  e.points = std::move(points);
  for (const MorphingBenefit& b : e.points) {
    if (b.morphed_level1 && !b.unmorphed_level1) ++e.enabling_points;
    if (!b.comparable) continue;
    ++e.comparable_points;
    e.mean_drag_saving_pct += b.drag_saving_pct;
    e.mean_power_saving_pct += b.power_saving_pct;
    e.max_drag_saving_pct = std::max(e.max_drag_saving_pct, b.drag_saving_pct);
    e.max_power_saving_pct = std::max(e.max_power_saving_pct, b.power_saving_pct);
  }
  if (e.comparable_points > 0) {
    e.mean_drag_saving_pct /= e.comparable_points;
    e.mean_power_saving_pct /= e.comparable_points;
  }
  e.morphing_helps = e.max_drag_saving_pct > kNoBenefitPct;
  char line[200];
  if (e.points.empty()) {
    std::snprintf(line, sizeof line, "no points to compare (no schedule to fly there)");
  } else if (e.comparable_points == 0) {
    std::snprintf(line, sizeof line, "no point trims both morphed and unmorphed: no comparison");
  } else if (!e.morphing_helps && e.mean_drag_saving_pct < -kNoBenefitPct) {
    // The scheduled shape is never the least-drag one: it is scheduled for something else
    // (the margin, the throttle reserve).
    std::snprintf(line, sizeof line,
                  "morphing saves no drag here (largest saving %.2f %%): the scheduled shape "
                  "costs %.2f %% drag and %.2f %% power on average over %d points",
                  e.max_drag_saving_pct, -e.mean_drag_saving_pct, -e.mean_power_saving_pct,
                  e.comparable_points);
  } else if (!e.morphing_helps) {
    std::snprintf(line, sizeof line,
                  "morphing does not pay in drag here: lambda = rho = 0 is (near) optimal at all "
                  "%d points (largest saving %.2f %%)",
                  e.comparable_points, e.max_drag_saving_pct);
  } else if (std::abs(e.mean_drag_saving_pct) < 0.005) {
    // Both signs over the envelope, and no mean to speak of.
    std::snprintf(line, sizeof line,
                  "morphing changes the drag by less than 0.01 %% on average (saves at most "
                  "%.2f %% at one point) over %d points",
                  e.max_drag_saving_pct, e.comparable_points);
  } else if (e.mean_drag_saving_pct < 0.0) {
    // Somewhere it saves, on average it costs: the shape is scheduled for something else
    // (with max_margin: the margin).
    std::snprintf(line, sizeof line,
                  "morphing costs %.2f %% drag on average (saves at most %.2f %% at one point) "
                  "and %.2f %% power over %d points",
                  -e.mean_drag_saving_pct, e.max_drag_saving_pct, -e.mean_power_saving_pct,
                  e.comparable_points);
  } else {
    // Two decimals below 1 %, so that a small saving does not print as 0.0.
    const int d = e.max_drag_saving_pct < 1.0 ? 2 : 1;
    std::snprintf(line, sizeof line,
                  "morphing saves %.*f %% drag on average (at most %.*f %%) and %.*f %% power "
                  "(at most %.*f %%) over %d points",
                  d, e.mean_drag_saving_pct, d, e.max_drag_saving_pct, d,
                  e.mean_power_saving_pct, d, e.max_power_saving_pct, e.comparable_points);
  }
  e.note = line;
  if (e.enabling_points > 0) {
    // Where only the morphed aircraft meets the requirements, its drag is the price of that.
    std::snprintf(line, sizeof line,
                  "morphing is what meets every requirement at %d of %d points (the unmorphed "
                  "aircraft, with its own gains, misses one there or does not trim)",
                  e.enabling_points, static_cast<int>(e.points.size()));
    e.enabling_note = line;
  }
  return e;
}

}  // namespace morphfq
