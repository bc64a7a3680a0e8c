#pragma once
// Sensitivity of each requirement's margin to each uncertain parameter.
//
// Default (tangent): the trim's derivative (implicit function theorem) and the linear model's
// derivatives dA, dB, dC, dD, dn_alpha with respect to each standard coordinate are exact, by
// nested forward-mode AD through the longitudinal equations (robust/plant_tangent.hpp). The
// closed-loop judging (mode identification, loop margins, step figures, clamps) is not
// differentiable code: its gradient in the linear model's moving entries (A, B, n_alpha; the
// nz row of C, D follows A, B) is a central difference, 2 judgings per entry (at most 50, no
// re-trim), chained with the exact tangents: dm/dx_i = sum_k dm/dM_k dM_k/dx_i. By default
// the differences are taken at h and h/2 and Richardson-extrapolated, and the design margin's
// rate comes from the requirements' rates (the design margin, their minimum, has a kink where
// two of them tie, as at a max-margin optimum).
// finite_difference: the former method, each case a full trim, linearisation and judging of
// the aircraft at x = +-h e_i, 2 per coordinate (also the fallback when the nominal does not
// trim).
#include <array>
#include <string_view>
#include <vector>

#include "morphfq/control/design.hpp"
#include "morphfq/robust/requirement_margins.hpp"
#include "morphfq/robust/uncertainty.hpp"

namespace morphfq {

enum class SensitivityMethod { tangent, finite_difference };

struct SensitivityOptions {
  /// Central-difference step in standard coordinates, in (0, 1] (tangent: each model entry
  /// moves by step times its largest tangent over the parameters).
  double step = 0.05;
  SensitivityMethod method = SensitivityMethod::tangent;
  /// Richardson's extrapolation: the differences also at step / 2, combined as
  /// (4 D(h/2) - D(h)) / 3 (error O(h^4) instead of O(h^2); twice the judgings).
  bool richardson = true;
  /// The design margin's rate from the requirements' rates and the nominal margins (the
  /// first-order model of their minimum, see sensitivity.cpp), not from differences of the
  /// design margin itself, whose kink at a tie of two margins (a max-margin design) gives
  /// those an O(h) error. Falls back to the differences when a margin that is not a listed
  /// requirement (the equivalent-system fit) limits the design. One extra evaluation.
  bool design_margin_from_requirements = true;
};

struct ParameterSensitivity {
  int parameter = 0;  ///< index into UncertaintyModel::parameters()
  /// d margin / d sigma of each requirement (kRequirementNames order): the change of the
  /// normalised margin per standard deviation of the parameter; 0 when not required.
  std::array<double, kRequirementCount> per_sigma{};
  double design_margin_per_sigma = 0.0;  ///< of the design margin (the smallest)
};

struct SensitivityResult {
  std::vector<ParameterSensitivity> parameters;  ///< by |design_margin_per_sigma|, largest first
  int evaluations = 0;  ///< closed-loop judgings (tangent) or full evaluations (differences)
  SensitivityMethod method = SensitivityMethod::tangent;  ///< the one used
};

/// The method's description for reports.
std::string_view sensitivity_method_text(SensitivityMethod method);

/// Throws InputError for a step outside (0, 1].
SensitivityResult margin_sensitivity(const UncertaintyModel& uncertainty,
                                     const DesignOptions& options, const OperatingPoint& point,
                                     const DesignPoint& design, const SensitivityOptions& sens);

}  // namespace morphfq
