#include "morphfq/schedule/verification_repair.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>

#include "morphfq/analysis/loes.hpp"

namespace morphfq {

std::vector<std::pair<int, int>> repair_corners(const Verification& verification,
                                                const ScheduleOptions& o) {
  const EnvelopeSpec& e = o.envelope;
  const int r = verification.refinement;
  const int nv = (e.speed_points - 1) * r + 1;
  // Ordered by (altitude index, speed index): the grid's altitude-major order.
  std::set<std::pair<int, int>> corners;
  for (std::size_t k = 0; k < verification.points.size(); ++k) {
    if (verification.points[k].feasible) continue;
    const int iv = static_cast<int>(k) % nv, ih = static_cast<int>(k) / nv;
    const int i0 = iv / r, j0 = ih / r;
    const int i1 = iv % r == 0 ? i0 : i0 + 1, j1 = ih % r == 0 ? j0 : j0 + 1;
    for (int j : {j0, j1}) {
      for (int i : {i0, i1}) corners.insert({j, i});
    }
  }
  std::vector<std::pair<int, int>> result;
  for (const auto& [j, i] : corners) result.emplace_back(i, j);
  return result;
}

std::function<double(const DesignPoint&)> repair_penalty(
    const AircraftModel& model, const ScheduleOptions& o, const ScheduleFit& fit, int i, int j,
    const DesignPoint& current, const AircraftModel& own_model, const DesignOptions& own_options,
    const OperatingPoint& own_point, int* evaluations) {
  // The verification points of the cells around (i, j), each with the corner's bilinear
  // weight, what the schedule flies there now and how the verification judges it.
  struct Neighbour {
    OperatingPoint point;
    DesignOptions options;
    DesignPoint flown;
    double weight = 0.0;
    std::optional<LoesParameters> loes;  // the last candidate's fit here: the next one's start
  };
  const int r = o.verification_refinement;
  const VerificationAxes axes = verification_axes(o);
  const std::vector<double>& speeds = axes.speeds_m_s;
  const std::vector<double>& altitudes = axes.altitudes_m;
  const int nv = static_cast<int>(speeds.size()), nh = static_cast<int>(altitudes.size());
  std::vector<Neighbour> neighbours;
  for (int dj = -(r - 1); dj <= r - 1; ++dj) {
    for (int di = -(r - 1); di <= r - 1; ++di) {
      const int iv = i * r + di, ih = j * r + dj;
      if ((di == 0 && dj == 0) || iv < 0 || iv >= nv || ih < 0 || ih >= nh) continue;
      const double weight = (1.0 - std::abs(di) / static_cast<double>(r)) *
                            (1.0 - std::abs(dj) / static_cast<double>(r));
      Neighbour n;
      n.point = schedule_operating_point(o, speeds[iv], altitudes[ih]);
      n.options = schedule_point_options(o, speeds[iv]);
      n.flown = fit.evaluate(speeds[iv], altitudes[ih]);
      n.weight = weight;
      neighbours.push_back(std::move(n));
    }
  }
  std::vector<std::string> gains;  // the scheduled gains (the shape is held)
  for (const ScheduledQuantity& q : fit.quantities) {
    if (q.name != "lambda" && q.name != "rho" && q.lower != q.upper) gains.push_back(q.name);
  }
  const double floor = o.design.required_margin + o.envelope.margin_reserve;
  DesignOptions own = own_options;
  own.extra_penalty = nullptr;
  own.anchor.reset();
  own.anchor_weight = 0.0;
  return [&model, &own_model, own = std::move(own), own_point, neighbours = std::move(neighbours),
          gains = std::move(gains), current, floor, evaluations,
          own_loes = std::optional<LoesParameters>{}](const DesignPoint& candidate) mutable {
    double shortfall = 0.0;
    const CandidateEvaluation self =
        evaluate_candidate(own_model, own, own_point, candidate, &own_loes);
    if (self.trimmed) shortfall += std::max(0.0, floor - self.margin);
    for (Neighbour& n : neighbours) {
      // Bilinear in the corner values: the schedule moves by weight * (K - K_current).
      DesignPoint flown = n.flown;
      for (const std::string& g : gains) {
        scheduled_value(flown, g) +=
            n.weight * (scheduled_value(candidate, g) - scheduled_value(current, g));
      }
      const CandidateEvaluation c = evaluate_candidate(model, n.options, n.point, flown, &n.loes);
      if (c.trimmed) shortfall += std::max(0.0, floor - c.margin);
    }
    if (evaluations) *evaluations += 1 + static_cast<int>(neighbours.size());
    return kRepairWeight * shortfall;
  };
}

}  // namespace morphfq
