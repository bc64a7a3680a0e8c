#pragma once
// The exact response of the closed loop to a pitch-attitude command step, from its poles
// and residues (no time stepping), and the tracking requirements judged on it.
#include <array>
#include <complex>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "morphfq/analysis/command_response_spec.hpp"
#include "morphfq/core/state_space.hpp"

namespace morphfq {

/// A step response as a sum of exponentials:
///   y(t) = final_value + sum_i Re(c_i exp(p_i t)),
/// one entry per real pole and one per complex pair (the pole with Im > 0, its coefficient
/// doubled). Its derivative is sum_i Re(c_i p_i exp(p_i t)).
inline constexpr int kMaxExponentials = 10;
struct ExponentialSum {
  int count = 0;
  double final_value = 0.0;
  std::array<std::complex<double>, kMaxExponentials> poles{}, coefficients{};
};

/// The figures of theta after a unit theta_ref step (figures are per unit command: the same
/// in rad/rad and deg/deg). NaN where a figure does not exist.
struct CommandResponse {
  bool computed = false;  ///< false: poles not distinct / not finite (figures unset)
  bool stable = false;    ///< every pole with Re < 0
  /// Stable, within the settling band of the command at the end and past the rise's upper
  /// threshold at some time.
  bool reaches_command = false;
  double settling_band_pct = 2.0;
  double final_value = std::numeric_limits<double>::quiet_NaN();  ///< theta/theta_ref, t -> inf
  /// 100 |1 - final_value|.
  double steady_state_error_pct = std::numeric_limits<double>::quiet_NaN();
  /// 10 % to 90 % of the final value, first crossings.
  double rise_time_s = std::numeric_limits<double>::quiet_NaN();
  /// The last time |theta - final| equals settling_band_pct % of |final| (0: never outside).
  double settling_time_s = std::numeric_limits<double>::quiet_NaN();
  /// 100 max(0, max_t (theta - final)/final).
  double overshoot_pct = std::numeric_limits<double>::quiet_NaN();
  double peak_time_s = std::numeric_limits<double>::quiet_NaN();  ///< of the largest theta
  /// max_t |elevator| per unit command (deg per deg).
  double peak_elevator_per_command = std::numeric_limits<double>::quiet_NaN();
  /// max_t |elevator rate| per unit command (deg/s per deg = 1/s); +inf for an ideal actuator
  /// when the command reaches the elevator directly.
  double peak_elevator_rate_per_command_1_s = std::numeric_limits<double>::quiet_NaN();
};

/// The step response of H(s) = num(s) / (lead prod_i (s - p_i)) with distinct poles p_i
/// (conjugate pairs both listed, n <= kMaxExponentials; num of degree < n, ascending
/// coefficients num[0..n-1]): c_i = Res_i / p_i, final H(0). Returns false for repeated or
/// zero poles.
bool step_of_rational(const std::complex<double>* poles, int n, const double* num, double lead,
                      ExponentialSum& step);

/// Figures of the theta step `theta` and of the elevator step `elevator` (same poles; the
/// elevator rate is its derivative; `elevator_direct_feedthrough` marks an elevator that
/// jumps at t = 0 (ideal actuator): infinite rate). The settling time is the last root of
/// |y - y_final| = band |y_final| before the envelope E(t) = sum_i |c_i| exp(Re p_i t) falls
/// below the band, found on a grid fine against every pole still active (an eighth period
/// of an oscillatory pole, at most a time constant; the exponentials advanced by one product
/// per step, the multipliers exp(p_i h) recomputed only when the step changes) and polished;
/// peaks are polished roots of the derivatives. Without the elevator channel (the search) the
/// march leaps 2^k grid steps at once (k <= 6, multipliers squared) where a bound proves the
/// leap holds no event: 2^k h sum_i |c_i p_i| exp(Re p_i t) (>= the change of theta over it)
/// within 3/4 of theta's distance to the band's edges, to the rise thresholds not yet crossed
/// and to the peak level max(largest excess, 0). A maximum of theta is not polished when the
/// cubic Hermite interpolant of its step plus its error bound h^4/384 sum_i |c_i p_i^4|
/// exp(Re p_i t) keeps it below the peak level and below the band (or its step lies outside
/// the band). A root is polished from the root of the cubic Hermite interpolant of its grid
/// step: one exact evaluation of exp(p_i t) there gives every derivative, and the root of the
/// degree-5 Taylor polynomial about that point is accepted when the remainder bound puts its
/// error below 1e-13 of the step (normally at once; else the evaluation is repeated there,
/// bisecting when it leaves the bracket); the peak value comes from the same polynomial. The
/// march ends when E(t) is below a tenth of the band, or, without the elevator channel, as
/// soon as the 90 % rise is past and the one-sided envelopes (the oscillatory terms' |c_i|
/// exp(Re p_i t) plus the real terms on that side of the final value) are inside the band and
/// the upper one below the largest excess found or below a tenth of the band: no later exit
/// or higher peak is then possible (an overshoot below a tenth of the band may be missed, as
/// on the elevator path). peak_time_s is then that of the largest theta sampled or polished
/// (of the overshoot when there is one).
CommandResponse command_response_of(const ExponentialSum& theta, const ExponentialSum& elevator,
                                    bool elevator_direct_feedthrough, double settling_band_pct);

/// The eigen-decomposition of a system's A, made once for the step responses to any of its
/// inputs (step_response_sums).
struct StepDecomposition {
  bool ok = false;  ///< false: A empty, larger than 2 kMaxExponentials, singular or not diagonalisable
  Eigen::VectorXcd poles;
  Eigen::MatrixXcd V;                         ///< eigenvectors
  Eigen::FullPivLU<Eigen::MatrixXd> A_lu;     ///< of A
  Eigen::FullPivLU<Eigen::MatrixXcd> V_lu;    ///< of V
};
StepDecomposition step_decomposition(const StateSpace& system);

/// The unit step responses y_k(t) = c[k] x(t) + d[k] of `system` to its input `input` (a column
/// of B), from rest, as sums of exponentials (eigen-decomposition of A; the final values
/// -c[k] A^-1 b + d[k]). False (sums all empty) when A has more than 2 kMaxExponentials rows,
/// is singular or not diagonalisable, or `input` is not a column of B.
bool step_response_sums(const StateSpace& system, int input,
                        const std::vector<Eigen::RowVectorXd>& c, const std::vector<double>& d,
                        std::vector<ExponentialSum>& sums);
/// The same from a decomposition of `system`'s A already made.
bool step_response_sums(const StepDecomposition& decomposition, const StateSpace& system,
                        int input, const std::vector<Eigen::RowVectorXd>& c,
                        const std::vector<double>& d, std::vector<ExponentialSum>& sums);

/// From a closed loop whose state `theta_state` is theta and `elevator_state` the elevator
/// (-1: the elevator is output `elevator_output`, elevator = C(row) x + D(row) r), input 0
/// theta_ref: eigen-decomposition of A. For tests and reports (the search uses the
/// polynomial path in analysis/closed_loop).
CommandResponse command_response(const StateSpace& closed_loop, int theta_state, int elevator_state,
                                 int elevator_output, double settling_band_pct = 2.0);

/// Signed normalised margins of the required figures (>= 0 when met):
///   (limit - value) / limit for an upper limit (a zero limit: -value / 1 (s or %)),
/// clamped to [-10, 10]; +10 for a figure not required; -10 for a response that does not
/// reach the command or is not computed. Order: settling, overshoot, rise, steady-state error.
inline constexpr int kCommandMarginCount = 4;
std::array<double, kCommandMarginCount> command_response_margins(
    const CommandResponse& response, const CommandResponseRequirement& requirement);
/// Their names as `limiting` reports them.
inline constexpr std::array<const char*, kCommandMarginCount> kCommandMarginNames = {
    "settling_time", "overshoot", "rise_time", "steady_state_error"};

}  // namespace morphfq
