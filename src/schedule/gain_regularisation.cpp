#include "morphfq/schedule/gain_regularisation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <utility>

#include "morphfq/analysis/loes.hpp"

namespace morphfq {

std::vector<OperatingPoint> half_cell_points(const ScheduleOptions& o, double speed_m_s,
                                             double altitude_m, double lambda, double rho) {
  const EnvelopeSpec& e = o.envelope;
  const auto half_cell = [](double lower, double upper, int points) {
    return points > 1 ? 0.5 * (upper - lower) / (points - 1) : 0.0;
  };
  const double dv = half_cell(e.speed_min_m_s, e.speed_max_m_s, e.speed_points);
  const double dh = half_cell(e.altitude_min_m, e.altitude_max_m, e.altitude_points);
  const std::array<std::pair<double, double>, 4> offsets = {
      {{dv, 0.0}, {-dv, 0.0}, {0.0, dh}, {0.0, -dh}}};
  std::vector<OperatingPoint> points;
  for (const auto& [offset_v, offset_h] : offsets) {
    if (offset_v == 0.0 && offset_h == 0.0) continue;  // a one-point axis
    const double v = speed_m_s + offset_v, h = altitude_m + offset_h;
    if (v < e.speed_min_m_s - 1e-9 || v > e.speed_max_m_s + 1e-9) continue;
    if (h < e.altitude_min_m - 1e-9 || h > e.altitude_max_m + 1e-9) continue;
    OperatingPoint p = schedule_operating_point(o, v, h);
    p.lambda = lambda;
    p.rho = rho;
    points.push_back(p);
  }
  return points;
}

DesignPoint midpoint_design(const DesignPoint& a, const DesignPoint& b) {
  DesignPoint m = a;
  m.lambda = 0.5 * (a.lambda + b.lambda);
  m.rho = 0.5 * (a.rho + b.rho);
  for (const GainInfo& g : kGainTable) {
    m.gains.*(g.gain) = 0.5 * (a.gains.*(g.gain) + b.gains.*(g.gain));
  }
  return m;
}

std::function<double(const DesignPoint&)> gain_stage_penalty(
    const AircraftModel& model, const ScheduleOptions& o, const DesignOptions& gains_options,
    const OperatingPoint& point, const std::vector<const SchedulePoint*>& designed,
    int* evaluations) {
  // The half-cell points with the options judging each (its region's category; no penalty of
  // their own) and the designed neighbour across that edge, if any.
  struct Neighbour {
    OperatingPoint point;
    DesignOptions options;
    std::optional<DesignPoint> across;
    // The LOES fit of the last candidate judged here (requirements.equivalent_system): the
    // next one's start, as in the design search.
    std::optional<LoesParameters> loes;
  };
  std::vector<Neighbour> neighbours;
  if (o.gain_neighbourhood_weight > 0.0) {
    for (const OperatingPoint& p :
         half_cell_points(o, point.speed_m_s, point.altitude_m, point.lambda, point.rho)) {
      DesignOptions d = gains_options;
      d.extra_penalty = nullptr;
      d.requirements.category =
          envelope_category(o.envelope, o.design.requirements.category, p.speed_m_s);
      std::optional<DesignPoint> across;
      for (const SchedulePoint* n : designed) {
        if (std::abs(0.5 * (n->speed_m_s + point.speed_m_s) - p.speed_m_s) < 1e-6 &&
            std::abs(0.5 * (n->altitude_m + point.altitude_m) - p.altitude_m) < 1e-6) {
          across = n->design;
        }
      }
      neighbours.push_back({p, std::move(d), across, std::nullopt});
    }
  }
  std::vector<std::pair<GainInfo, double>> effort;  // feedback gain, its |bound| scale
  if (o.gain_effort_weight > 0.0) {
    for (const GainInfo& g : kGainTable) {
      const GainBounds& b = gains_options.controller.*(g.bounds);
      const double scale = std::max(std::abs(b.lower), std::abs(b.upper));
      if (g.effort && b.lower != b.upper && scale > 0.0 &&
          gain_in_use(g, gains_options.controller)) {
        effort.emplace_back(g, scale);
      }
    }
  }
  const double floor = o.design.required_margin + o.envelope.margin_reserve;
  const double w_n = o.gain_neighbourhood_weight, w_e = o.gain_effort_weight;
  return [&model, neighbours = std::move(neighbours), effort = std::move(effort), floor, w_n, w_e,
          evaluations](const DesignPoint& candidate) mutable {
    double penalty = 0.0;
    for (Neighbour& n : neighbours) {
      const DesignPoint flown = n.across ? midpoint_design(candidate, *n.across) : candidate;
      const CandidateEvaluation e = evaluate_candidate(model, n.options, n.point, flown, &n.loes);
      if (evaluations) ++*evaluations;
      if (e.trimmed) penalty += w_n * std::max(0.0, floor - e.margin);
    }
    for (const auto& [g, scale] : effort) {
      const double r = candidate.gains.*(g.gain) / scale;
      penalty += w_e * r * r;
    }
    return penalty;
  };
}

}  // namespace morphfq
