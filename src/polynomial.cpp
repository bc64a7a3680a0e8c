#include "morphfq/polynomial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "complex_magnitude.hpp"
#include "morphfq/units.hpp"

namespace morphfq {

Eigen::VectorXd characteristic_polynomial(const Eigen::MatrixXd& A) {
  // Faddeev-LeVerrier: M_0 = 0, c_n = 1; M_k = A M_{k-1} + c_{n-k+1} I,
  // c_{n-k} = -trace(A M_k) / k.
  const Eigen::Index n = A.rows();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n + 1);
  c[n] = 1.0;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 1; k <= n; ++k) {
    M = A * M + c[n - k + 1] * I;
    c[n - k] = -(A * M).trace() / static_cast<double>(k);
  }
  return c;
}

Eigen::VectorXcd polynomial_roots(const Eigen::VectorXd& p) {
  const Eigen::Index degree = p.size() - 1;
  if (degree < 1) return Eigen::VectorXcd();
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(degree, degree);
  for (Eigen::Index i = 1; i < degree; ++i) companion(i, i - 1) = 1.0;
  for (Eigen::Index i = 0; i < degree; ++i) companion(i, degree - 1) = -p[i] / p[degree];
  return Eigen::EigenSolver<Eigen::MatrixXd>(companion, false).eigenvalues();
}

namespace {

using Complex = std::complex<double>;

Complex quartic_value(const Complex& s, double a3, double a2, double a1, double a0) {
  return (((s + a3) * s + a2) * s + a1) * s + a0;
}

Complex quartic_slope(const Complex& s, double a3, double a2, double a1) {
  return ((4.0 * s + 3.0 * a3) * s + 2.0 * a2) * s + a1;
}

// Roots of y^2 + b y + c = 0 (complex coefficients).
std::array<Complex, 2> quadratic_roots(const Complex& b, const Complex& c) {
  const Complex root = std::sqrt(b * b - 4.0 * c);
  // The larger-magnitude root first, the other from the product c (no cancellation).
  const Complex big = (magnitude(-b + root) > magnitude(-b - root) ? -b + root : -b - root) / 2.0;
  if (magnitude(big) == 0.0) return {Complex(0.0), Complex(0.0)};
  return {big, c / big};
}

// Starting points for Aberth's iteration: for each edge (a, b) of the upper convex hull of
// the points (k, log|p_k|), b - a roots on a circle of radius (|p_a| / |p_b|)^(1/(b-a))
// (Bini 1996), at angles offset so that no start is real or repeated.
void aberth_start(const double* p, int degree, Complex* z) {
  double log_size[kMaxRootDegree + 1];
  int hull[kMaxRootDegree + 1], count = 0;
  for (int k = 0; k <= degree; ++k) {
    log_size[k] = p[k] != 0.0 ? std::log(std::abs(p[k])) : -std::numeric_limits<double>::infinity();
    if (p[k] == 0.0) continue;
    while (count >= 2) {
      const int a = hull[count - 2], b = hull[count - 1];
      // Drop b when it lies on or below the chord from a to k.
      if ((log_size[b] - log_size[a]) * (k - a) <= (log_size[k] - log_size[a]) * (b - a)) {
        --count;
      } else {
        break;
      }
    }
    hull[count++] = k;
  }
  int next = 0;
  for (int e = 0; e + 1 < count; ++e) {
    const int a = hull[e], b = hull[e + 1], m = b - a;
    const double radius = std::exp((log_size[a] - log_size[b]) / m);
    for (int j = 0; j < m; ++j) {
      const double angle = 2.0 * kPi * j / m + 2.0 * kPi * e / degree + 0.7;
      z[next++] = std::polar(radius, angle);
    }
  }
}

// The roots of a real polynomial cleaned up: near-real roots (|Im| <= 1e-10 |z|) made real,
// the others paired with the nearest root in the other half plane and made exact
// conjugates. Returns false when a complex root has no partner within pair_tolerance |z|.
bool make_conjugate_pairs(Complex* z, int n, double pair_tolerance) {
  bool done[kMaxRootDegree] = {};
  bool paired_all = true;
  for (int i = 0; i < n; ++i) {
    if (done[i]) continue;
    done[i] = true;
    if (std::abs(z[i].imag()) <= 1e-10 * std::max(1.0, magnitude(z[i]))) {
      z[i] = Complex(z[i].real(), 0.0);
      continue;
    }
    int partner = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      if (done[j] || (z[j].imag() < 0.0) == (z[i].imag() < 0.0)) continue;
      const double distance = magnitude(z[j] - std::conj(z[i]));
      if (distance < best) {
        best = distance;
        partner = j;
      }
    }
    if (partner < 0 || best > pair_tolerance * magnitude(z[i])) {
      paired_all = false;
      continue;
    }
    done[partner] = true;
    const Complex mean(0.5 * (z[i].real() + z[partner].real()),
                       0.5 * (std::abs(z[i].imag()) + std::abs(z[partner].imag())));
    z[i] = mean;
    z[partner] = std::conj(mean);
  }
  return paired_all;
}

// p(z) and p'(z) by Horner's rule.
void value_and_slope(const double* p, int degree, Complex z, Complex& value, Complex& slope) {
  value = p[degree];
  slope = 0.0;
  for (int k = degree - 1; k >= 0; --k) {
    slope = slope * z + value;
    value = value * z + p[k];
  }
}

}  // namespace

bool real_polynomial_roots(const double* p_in, int degree_in, std::complex<double>* roots) {
  if (degree_in < 1 || degree_in > kMaxRootDegree || p_in[degree_in] == 0.0) return false;
  // Roots at the origin (p_0 = p_1 = ... = 0) exactly; Aberth on the rest.
  int zeros = 0;
  while (zeros < degree_in && p_in[zeros] == 0.0) roots[zeros++] = 0.0;
  const double* p = p_in + zeros;
  const int degree = degree_in - zeros;
  Complex* z = roots + zeros;
  if (degree == 0) return true;
  for (int k = 0; k <= degree; ++k) {
    if (!std::isfinite(p[k])) return false;
  }
  aberth_start(p, degree, z);
  // z_i -= w_i, w_i = r_i / (1 - r_i sum_(j != i) 1/(z_i - z_j)), r_i = p(z_i)/p'(z_i),
  // updated in place (Gauss-Seidel). Convergence is cubic: once every correction is below
  // 1e-7 |z_i| the roots are at round-off after the final Newton step.
  constexpr double kTolerance2 = 1e-14;
  bool converged = false;
  for (int sweep = 0; sweep < 60 && !converged; ++sweep) {
    converged = true;
    for (int i = 0; i < degree; ++i) {
      Complex value, slope;
      value_and_slope(p, degree, z[i], value, slope);
      if (value == 0.0) continue;
      const Complex ratio = value / slope;
      double sum_re = 0.0, sum_im = 0.0;  // sum 1/(z_i - z_j) = sum conj(d) / |d|^2
      for (int j = 0; j < degree; ++j) {
        if (j == i) continue;
        const double dr = z[i].real() - z[j].real(), di = z[i].imag() - z[j].imag();
        const double inverse = 1.0 / (dr * dr + di * di);
        sum_re += dr * inverse;
        sum_im -= di * inverse;
      }
      const Complex w = ratio / (1.0 - ratio * Complex(sum_re, sum_im));
      if (!std::isfinite(w.real()) || !std::isfinite(w.imag())) return false;
      z[i] -= w;
      if (std::norm(w) > kTolerance2 * std::norm(z[i])) converged = false;
    }
  }
  if (!converged) return false;
  for (int i = 0; i < degree; ++i) {
    Complex value, slope;
    value_and_slope(p, degree, z[i], value, slope);
    if (slope != 0.0) {
      const Complex step = value / slope;
      if (std::isfinite(step.real()) && std::isfinite(step.imag())) z[i] -= step;
    }
  }
  // A real polynomial: near-real roots real, the others exact conjugate pairs.
  return make_conjugate_pairs(z, degree, 1e-6);
}

std::array<std::complex<double>, 4> quartic_roots(double a3, double a2, double a1, double a0) {
  // Depressed quartic in y = s + a3/4: y^4 + p y^2 + q y + r = 0.
  const double shift = a3 / 4.0;
  const double p = a2 - 3.0 * a3 * a3 / 8.0;
  const double q = a1 - a3 * a2 / 2.0 + a3 * a3 * a3 / 8.0;
  const double r = a0 - a3 * a1 / 4.0 + a3 * a3 * a2 / 16.0 - 3.0 * a3 * a3 * a3 * a3 / 256.0;
  std::array<Complex, 4> y;
  const double scale = std::max({std::abs(p), std::sqrt(std::abs(r)), 1e-300});
  if (std::abs(q) <= 1e-14 * scale * std::sqrt(scale)) {
    // Biquadratic: y^2 = z with z^2 + p z + r = 0.
    const auto z = quadratic_roots(Complex(p), Complex(r));
    y = {std::sqrt(z[0]), -std::sqrt(z[0]), std::sqrt(z[1]), -std::sqrt(z[1])};
  } else {
    // Resolvent cubic m^3 + p m^2 + (p^2/4 - r) m - q^2/8 = 0 (any nonzero root), by Cardano
    // on its depressed form t^3 + P t + Q = 0, m = t - p/3.
    const double A = p, B = p * p / 4.0 - r, C = -q * q / 8.0;
    const double P = B - A * A / 3.0;
    const double Q = 2.0 * A * A * A / 27.0 - A * B / 3.0 + C;
    const Complex d = std::sqrt(Complex(Q * Q / 4.0 + P * P * P / 27.0));
    Complex u3 = -Q / 2.0 + d;
    if (magnitude(-Q / 2.0 - d) > magnitude(u3)) u3 = -Q / 2.0 - d;
    // A cube root of u3 (the real one when u3 is real).
    const Complex u = u3.imag() == 0.0 ? Complex(std::cbrt(u3.real()))
                                       : std::polar(std::cbrt(magnitude(u3)), std::arg(u3) / 3.0);
    const Complex t = magnitude(u) > 0.0 ? u - P / (3.0 * u) : Complex(0.0);
    const Complex m = t - p / 3.0;
    // (y^2 + p/2 + m)^2 = (w y - q/(2w))^2 with w = sqrt(2m).
    const Complex w = std::sqrt(2.0 * m);
    const Complex offset = q / (2.0 * w);
    const auto first = quadratic_roots(-w, p / 2.0 + m + offset);
    const auto second = quadratic_roots(w, p / 2.0 + m - offset);
    y = {first[0], first[1], second[0], second[1]};
  }
  std::array<Complex, 4> s;
  for (int i = 0; i < 4; ++i) {
    s[i] = y[i] - shift;
    for (int iteration = 0; iteration < 3; ++iteration) {
      const Complex slope = quartic_slope(s[i], a3, a2, a1);
      if (slope == 0.0) break;
      const Complex step = quartic_value(s[i], a3, a2, a1, a0) / slope;
      if (!std::isfinite(step.real()) || !std::isfinite(step.imag())) break;
      s[i] -= step;
    }
  }
  // A real polynomial: near-real roots real, the others exact conjugate pairs (a root left
  // without a partner stays as computed).
  make_conjugate_pairs(s.data(), 4, std::numeric_limits<double>::infinity());
  return s;
}

}  // namespace morphfq
