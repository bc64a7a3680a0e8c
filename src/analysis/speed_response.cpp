#include "morphfq/analysis/speed_response.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <vector>

#include "morphfq/core/units.hpp"

namespace morphfq {

namespace {

constexpr int kSamples = 4000;

// y(t_k) - final = sum_i Re(c_i exp(p_i t_k)) on the grid t_k = k h, k = 0..kSamples, into
// `visit(t_k, y_k - final)`: exp(p_i t_k) advanced by one product with exp(p_i h) a sample (real
// and imaginary parts apart, without operator*'s checks for infinite parts), one exponential a
// term in all.
template <class Visit>
void deviation_on_grid(const ExponentialSum& y, double h, Visit visit) {
  std::array<double, kMaxExponentials> e_re{}, e_im{}, m_re{}, m_im{}, c_re{}, c_im{};
  for (int i = 0; i < y.count; ++i) {
    const std::complex<double> m = std::exp(y.poles[i] * h);
    m_re[i] = m.real();
    m_im[i] = m.imag();
    c_re[i] = y.coefficients[i].real();
    c_im[i] = y.coefficients[i].imag();
    e_re[i] = 1.0;
  }
  for (int k = 0; k <= kSamples; ++k) {
    double sum = 0.0;
    for (int i = 0; i < y.count; ++i) {
      sum += c_re[i] * e_re[i] - c_im[i] * e_im[i];
      const double re = e_re[i] * m_re[i] - e_im[i] * m_im[i];
      e_im[i] = e_re[i] * m_im[i] + e_im[i] * m_re[i];
      e_re[i] = re;
    }
    visit(k * h, sum);
  }
}

// y'(t) = sum_i Re(c_i p_i exp(p_i t)).
double slope_at(const ExponentialSum& y, double t) {
  double sum = 0.0;
  for (int i = 0; i < y.count; ++i) {
    sum += (y.coefficients[i] * y.poles[i] * std::exp(y.poles[i] * t)).real();
  }
  return sum;
}

// The extremum of y in [a, b] where y' changes sign, by bisection on y' to the rounding of t.
double extremum_between(const ExponentialSum& y, double a, double b) {
  double slope_a = slope_at(y, a);
  for (int iteration = 0; iteration < 60 && b - a > 1e-12 * std::max(1.0, b); ++iteration) {
    const double mid = 0.5 * (a + b);
    const double slope_mid = slope_at(y, mid);
    if ((slope_mid > 0.0) == (slope_a > 0.0)) {
      a = mid;
      slope_a = slope_mid;
    } else {
      b = mid;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

SpeedResponse speed_response(const StateSpace& closed_loop, int speed_state, bool speed_command,
                             double settling_band_pct) {
  SpeedResponse r;
  const Eigen::Index n = closed_loop.A.rows();
  if (speed_state < 0 || speed_state >= n) return r;
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(n);
  c(speed_state) = 1.0;
  // One decomposition of A for the theta_ref and the V_ref step.
  const StepDecomposition decomposition = step_decomposition(closed_loop);
  std::vector<ExponentialSum> theta_step;
  if (!step_response_sums(decomposition, closed_loop, 0, {c}, {0.0}, theta_step)) return r;
  const ExponentialSum& v = theta_step[0];
  double slowest = 0.0;  // the largest time constant, s
  for (int i = 0; i < v.count; ++i) {
    if (!(v.poles[i].real() < 0.0)) return r;  // no steady state
    slowest = std::max(slowest, -1.0 / v.poles[i].real());
  }
  // Per radian of theta_ref; the largest |dV| on the grid, or the final value beyond it.
  double peak = v.final_value, peak_time = std::numeric_limits<double>::infinity();
  const double h = 5.0 * slowest / kSamples;
  deviation_on_grid(v, h, [&](double t, double deviation) {
    const double dv = v.final_value + deviation;
    if (std::abs(dv) > std::abs(peak)) {
      peak = dv;
      peak_time = t;
    }
  });
  // The largest sample polished to the extremum around it (the slope changes sign between its
  // neighbours; at t = 0 or the end of the grid the sample stands).
  if (std::isfinite(peak_time) && peak_time > 0.0 && peak_time < 5.0 * slowest - 0.5 * h) {
    const double a = peak_time - h, b = peak_time + h;
    if ((slope_at(v, a) > 0.0) != (slope_at(v, b) > 0.0)) {
      peak_time = extremum_between(v, a, b);
      double deviation = 0.0;
      for (int i = 0; i < v.count; ++i) {
        deviation += (v.coefficients[i] * std::exp(v.poles[i] * peak_time)).real();
      }
      peak = v.final_value + deviation;
    }
  }
  r.computed = true;
  const double per_degree = deg_to_rad(1.0);  // m/s per rad -> per degree
  r.peak_speed_change_m_s_per_deg = peak * per_degree;
  r.final_speed_change_m_s_per_deg = v.final_value * per_degree;
  r.peak_time_s = peak_time;
  r.speed_command = speed_command && closed_loop.B.cols() > 1;
  if (r.speed_command) {
    std::vector<ExponentialSum> speed_step;
    if (step_response_sums(decomposition, closed_loop, 1, {c}, {0.0}, speed_step)) {
      r.speed_step = command_response_of(speed_step[0], speed_step[0], false, settling_band_pct);
    }
  }
  return r;
}

}  // namespace morphfq
