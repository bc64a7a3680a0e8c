#include "morphfq/robust/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "morphfq/core/error.hpp"
#include "morphfq/model/longitudinal_equations.hpp"
#include "morphfq/robust/plant_tangent.hpp"

namespace morphfq {

namespace {

// One parameter's entry from the margins at x_i = +h and -h (standard coordinates).
ParameterSensitivity central_difference(int parameter, const CandidateEvaluation& plus,
                                        const CandidateEvaluation& minus, double step,
                                        double sigma_per_unit,
                                        const std::array<bool, kRequirementCount>& required) {
  // d m / d sigma = (m(+h) - m(-h)) / (2 h) / sigma_per_unit.
  const double per_sigma = 1.0 / (2.0 * step * sigma_per_unit);
  ParameterSensitivity p;
  p.parameter = parameter;
  const auto mp = requirement_margins(plus), mm = requirement_margins(minus);
  for (std::size_t k = 0; k < mp.size(); ++k) {
    p.per_sigma[k] = required[k] ? (mp[k] - mm[k]) * per_sigma : 0.0;
  }
  p.design_margin_per_sigma = (plus.margin - minus.margin) * per_sigma;
  return p;
}

// Each case a full trim, linearisation and closed-loop judging.
void full_differences(const UncertaintyModel& uncertainty, const DesignOptions& options,
                      const OperatingPoint& point, const DesignPoint& design, double step,
                      SensitivityResult& r) {
  const auto required = required_requirements(options);
  AircraftModel model = uncertainty.nominal();
  std::vector<double> x(static_cast<std::size_t>(uncertainty.dimension()), 0.0);
  const auto margins_at = [&](int i, double value) {
    x[static_cast<std::size_t>(i)] = value;
    uncertainty.apply(x.data(), model);
    x[static_cast<std::size_t>(i)] = 0.0;
    ++r.evaluations;
    return evaluate_candidate(model, options, point, design);
  };
  for (int i = 0; i < uncertainty.dimension(); ++i) {
    const CandidateEvaluation plus = margins_at(i, step), minus = margins_at(i, -step);
    r.parameters.push_back(central_difference(
        i, plus, minus, step, uncertainty.parameters()[static_cast<std::size_t>(i)].sigma_per_unit,
        required));
  }
}

// The judging's inputs that move with the parameters: the 16 entries of A, the 8 of B and
// n_alpha (C and D move only in the nz row, as -(V0/g) times the alphadot row of A and B).
constexpr int kModelCoordinates = 16 + 8 + 1;

// Coordinate k of a tangent.
double coordinate(const PlantTangent& t, int k) {
  if (k < 16) return t.model.A(k / 4, k % 4);
  if (k < 24) return t.model.B((k - 16) / 2, (k - 16) % 2);
  return t.n_alpha_g_per_rad;
}

// The open loop with coordinate k moved by s (and the nz row with the alphadot row).
OpenLoopResult moved(const OpenLoopResult& open, int k, double s) {
  OpenLoopResult m = open;
  const double nz_per_alphadot = -open.point.speed_m_s / kGravity_m_s2;
  if (k < 16) {
    const int r = k / 4, c = k % 4;
    m.model.A(r, c) += s;
    if (r == kAlpha) m.model.C(5, c) += nz_per_alphadot * s;
  } else if (k < 24) {
    const int r = (k - 16) / 2, c = (k - 16) % 2;
    m.model.B(r, c) += s;
    if (r == kAlpha) m.model.D(5, c) += nz_per_alphadot * s;
  } else {
    m.n_alpha_g_per_rad += s;
  }
  return m;
}

// Chain rule: dm/dx_i = sum_k (dm/dM_k) (dM_k/dx_i), with dM/dx_i the exact tangent and the
// judging's gradient dm/dM_k by a central difference of step s_k = h max_i |dM_k/dx_i| (the
// size the +-h perturbation of the most influential parameter gives that coordinate):
// 2 judgings per coordinate that moves at all (at most 50), whatever the parameter count.
// Precondition: plant.open.trim.ok().
void tangent_differences(const UncertaintyModel& uncertainty, const DesignOptions& options,
                         const PlantSensitivity& plant, const DesignPoint& design, double step,
                         SensitivityResult& r) {
  const auto required = required_requirements(options);
  const int n = uncertainty.dimension();
  for (int i = 0; i < n; ++i) {
    r.parameters.push_back({});
    r.parameters.back().parameter = i;
  }
  for (int k = 0; k < kModelCoordinates; ++k) {
    double size = 0.0;
    for (const PlantTangent& t : plant.tangents) size = std::max(size, std::abs(coordinate(t, k)));
    if (size == 0.0) continue;  // the parameters do not move this coordinate
    const double s = step * size;
    const CandidateEvaluation plus = evaluate_linear_candidate(moved(plant.open, k, s), options,
                                                               design);
    const CandidateEvaluation minus = evaluate_linear_candidate(moved(plant.open, k, -s), options,
                                                                design);
    r.evaluations += 2;
    const auto mp = requirement_margins(plus), mm = requirement_margins(minus);
    for (int i = 0; i < n; ++i) {
      const double dM = coordinate(plant.tangents[static_cast<std::size_t>(i)], k);
      if (dM == 0.0) continue;
      // d m / d sigma = (dm/dM_k) (dM_k/dx_i) / sigma_per_unit.
      const double w =
          dM / (2.0 * s * uncertainty.parameters()[static_cast<std::size_t>(i)].sigma_per_unit);
      ParameterSensitivity& p = r.parameters[static_cast<std::size_t>(i)];
      for (std::size_t q = 0; q < mp.size(); ++q) {
        if (required[q]) p.per_sigma[q] += (mp[q] - mm[q]) * w;
      }
      p.design_margin_per_sigma += (plus.margin - minus.margin) * w;
    }
  }
}

// Richardson's extrapolation of central differences at h and h/2, whose error is
// c h^2 + O(h^4): (4 D(h/2) - D(h)) / 3 cancels the h^2 term, entry by entry.
void extrapolate(SensitivityResult& coarse, const SensitivityResult& fine) {
  for (std::size_t i = 0; i < coarse.parameters.size(); ++i) {
    ParameterSensitivity& c = coarse.parameters[i];
    const ParameterSensitivity& f = fine.parameters[i];
    for (std::size_t k = 0; k < c.per_sigma.size(); ++k) {
      c.per_sigma[k] = (4.0 * f.per_sigma[k] - c.per_sigma[k]) / 3.0;
    }
    c.design_margin_per_sigma = (4.0 * f.design_margin_per_sigma - c.design_margin_per_sigma) / 3.0;
  }
  coarse.evaluations += fine.evaluations;
}

// The design margin's rate from the requirements' rates g_k (per sigma), when the nominal
// design margin m is the least required margin m_k (true unless the equivalent-system
// margin, which is not a listed requirement, limits it). m = min_k m_k has a kink wherever
// two margins are equal, as they are at a max-margin design's optimum, so its own central
// difference mixes the one-sided slopes with the margins' curvature (an O(h) error). With
// each m_k to first order, m(+-s) = min_k (m_k +- s g_k) at the step s = h sigma_per_unit (in
// sigma) and the rate is (m(+s) - m(-s)) / (2 s): g_k of the limiting requirement, and at a
// tie the mean of the least and the largest tied g_k, which is what the plain central
// difference tends to as h -> 0. False when the shortcut does not apply.
bool design_margin_from_requirements(const CandidateEvaluation& nominal, double step,
                                     const UncertaintyModel& uncertainty,
                                     const std::array<bool, kRequirementCount>& required,
                                     SensitivityResult& r) {
  if (!nominal.trimmed) return false;
  const auto margins = requirement_margins(nominal);
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < margins.size(); ++k) {
    if (required[k]) least = std::min(least, margins[k]);
  }
  if (least != nominal.margin) return false;
  for (ParameterSensitivity& p : r.parameters) {
    const double s =
        step * uncertainty.parameters()[static_cast<std::size_t>(p.parameter)].sigma_per_unit;
    double plus = std::numeric_limits<double>::infinity(), minus = plus;
    for (std::size_t k = 0; k < margins.size(); ++k) {
      if (!required[k]) continue;
      plus = std::min(plus, margins[k] + s * p.per_sigma[k]);
      minus = std::min(minus, margins[k] - s * p.per_sigma[k]);
    }
    p.design_margin_per_sigma = (plus - minus) / (2.0 * s);
  }
  return true;
}

}  // namespace

std::string_view sensitivity_method_text(SensitivityMethod method) {
  return method == SensitivityMethod::tangent
             ? "exact trim and linear-model tangent by forward-mode AD (implicit function "
               "theorem for the trim), chained with the closed-loop judging's gradient in the "
               "linear model's entries by central differences"
             : "central finite differences in standard coordinates, each case re-trimmed";
}

SensitivityResult margin_sensitivity(const UncertaintyModel& uncertainty,
                                     const DesignOptions& options, const OperatingPoint& point,
                                     const DesignPoint& design, const SensitivityOptions& sens) {
  if (!(sens.step > 0.0 && sens.step <= 1.0)) {
    throw InputError("sensitivity step: must lie in (0, 1]; got " + std::to_string(sens.step));
  }
  // The tangent needs a trimmed nominal; otherwise (and on request) the re-trimmed
  // differences. Either at step h and, for Richardson, h / 2, from one tangent.
  const PlantSensitivity plant =
      sens.method == SensitivityMethod::tangent
          ? plant_sensitivity(uncertainty, point, design.lambda, design.rho)
          : PlantSensitivity{};
  const bool tangent = sens.method == SensitivityMethod::tangent && plant.open.trim.ok();
  const auto differences = [&](double step) {
    SensitivityResult r;
    r.method = tangent ? SensitivityMethod::tangent : SensitivityMethod::finite_difference;
    if (tangent) {
      tangent_differences(uncertainty, options, plant, design, step, r);
    } else {
      full_differences(uncertainty, options, point, design, step, r);
    }
    return r;
  };
  SensitivityResult r = differences(sens.step);
  if (sens.richardson) extrapolate(r, differences(0.5 * sens.step));
  if (sens.design_margin_from_requirements) {
    // The nominal's margins (judging its linear model equals the full evaluation).
    const CandidateEvaluation nominal =
        tangent ? evaluate_linear_candidate(plant.open, options, design)
                : evaluate_candidate(uncertainty.nominal(), options, point, design);
    ++r.evaluations;
    design_margin_from_requirements(nominal, sens.step, uncertainty,
                                    required_requirements(options), r);
  }
  std::stable_sort(r.parameters.begin(), r.parameters.end(),
                   [](const ParameterSensitivity& a, const ParameterSensitivity& b) {
                     return std::abs(a.design_margin_per_sigma) >
                            std::abs(b.design_margin_per_sigma);
                   });
  return r;
}

}  // namespace morphfq
