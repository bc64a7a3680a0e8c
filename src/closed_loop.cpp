#include "morphfq/closed_loop.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "complex_magnitude.hpp"
#include "faddeev_leverrier.hpp"
#include "morphfq/error.hpp"
#include "morphfq/longitudinal_equations.hpp"
#include "morphfq/polynomial.hpp"
#include "morphfq/units.hpp"

namespace morphfq {

namespace {

constexpr int kMaxStates = 7;      // 4 aircraft + actuator + two integrators
constexpr int kMaxReferences = 2;  // theta_ref, V_ref
// Polynomials in x = omega^2 of the margin conditions have degree <= kMaxStates.
constexpr int kMaxPolynomial = 2 * kMaxStates + 1;

// Fixed-capacity storage: no heap traffic in the search loop.
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxStates>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStates, 1>;
using SmallRow = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxStates>;
using ReferenceMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStates, kMaxReferences>;
using ReferenceRow = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxReferences>;
using Coefficients = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPolynomial, 1>;

// The closed loop in the pieces every caller needs. With the elevator loop broken at the
// actuator input w:
//   z_dot = A_open z + B_open r + b w,   de_cmd = K z + K_ref r,   dt = T z + T_ref r
// and closing w = de_cmd gives A_cl = A_open + b K, B_cl = B_open + b K_ref.
struct Assembly {
  ClosedLoopLayout layout;
  SmallMatrix A_open;
  ReferenceMatrix B_open;
  SmallVector b;
  SmallRow K, T;
  ReferenceRow K_ref, T_ref;
};

void check_aircraft(const StateSpace& aircraft) {
  if (aircraft.A.rows() != 4 || aircraft.A.cols() != 4 || aircraft.B.rows() != 4 ||
      aircraft.B.cols() != 2) {
    throw std::invalid_argument(
        "closed loop: the aircraft model must have A 4x4 and B 4x2 (states [V, alpha, q, "
        "theta], inputs [elevator, throttle]); got A " +
        std::to_string(aircraft.A.rows()) + "x" + std::to_string(aircraft.A.cols()) + ", B " +
        std::to_string(aircraft.B.rows()) + "x" + std::to_string(aircraft.B.cols()));
  }
}

// The aircraft's A (4 x 4) and B (4 x 2) of a general StateSpace, checked.
AircraftLinearModel aircraft_matrices(const StateSpace& aircraft) {
  check_aircraft(aircraft);
  AircraftLinearModel m;
  m.A = aircraft.A;
  m.B = aircraft.B;
  return m;
}

Assembly assemble(const AircraftLinearModel& aircraft, const ControllerSpec& controller,
                  const Gains& gains) {
  Assembly a;
  const ClosedLoopLayout& L = a.layout = closed_loop_layout(controller);
  const int n = L.states, m = L.inputs;
  a.A_open = SmallMatrix::Zero(n, n);
  a.B_open = ReferenceMatrix::Zero(n, m);
  a.b = SmallVector::Zero(n);
  a.K = SmallRow::Zero(n);
  a.T = SmallRow::Zero(n);
  a.K_ref = ReferenceRow::Zero(m);
  a.T_ref = ReferenceRow::Zero(m);

  // Elevator command de_cmd = K z + K_ref r.
  if (controller.structure == ControllerStructure::pitch_attitude_pid) {
    // u = Kp (theta_ref - theta) + Ki int_e - Kd q, de_cmd = -u.
    a.K(kTheta) = gains.Kp;
    a.K(kQ) = gains.Kd;
    a.K(L.int_theta_error) = -gains.Ki;
    a.K_ref(0) = -gains.Kp;
  } else {
    a.K(kQ) = gains.Kq;
  }
  // Throttle dt = Kp_V (V_ref - V) + Ki_V int_eV.
  if (controller.auto_throttle) {
    a.T(kV) = -gains.Kp_V;
    a.T(L.int_speed_error) = gains.Ki_V;
    a.T_ref(1) = gains.Kp_V;
  }

  const Eigen::Vector4d b_elevator = aircraft.B.col(kElevator);
  const Eigen::Vector4d b_throttle = aircraft.B.col(kThrottle);
  a.A_open.topLeftCorner(4, 4) = aircraft.A;
  a.A_open.topRows(4) += b_throttle * a.T;
  a.B_open.topRows(4) += b_throttle * a.T_ref;
  if (L.elevator >= 0) {
    const double tau = controller.actuator_time_constant_s;
    a.A_open.block(0, L.elevator, 4, 1) = b_elevator;
    a.A_open(L.elevator, L.elevator) = -1.0 / tau;
    a.b(L.elevator) = 1.0 / tau;
  } else {
    a.b.head(4) = b_elevator;
  }
  if (L.int_theta_error >= 0) {
    a.A_open(L.int_theta_error, kTheta) = -1.0;
    a.B_open(L.int_theta_error, 0) = 1.0;
  }
  if (L.int_speed_error >= 0) {
    a.A_open(L.int_speed_error, kV) = -1.0;
    a.B_open(L.int_speed_error, 1) = 1.0;
  }
  return a;
}

template <int N>
void loop_polynomials_sized(const SmallMatrix& A_in, const SmallVector& b_in,
                            const SmallRow& c_in, Coefficients& numerator,
                            Coefficients& denominator) {
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix A = A_in;
  const Eigen::Matrix<double, N, 1> b = b_in;
  const Eigen::Matrix<double, 1, N> c = c_in;
  denominator = Coefficients::Zero(N + 1);
  numerator = Coefficients::Zero(N + 1);
  faddeev_leverrier<N>(A, denominator.data(),
                       [&](int k, const Matrix& M) { numerator[N - k] = c.dot(M * b); });
}

// Faddeev-LeVerrier on A (n x n) with the adjugate kept: det(sI - A) = sum d_k s^k (d_n = 1)
// and adj(sI - A) = sum_{k=1..n} M_k s^(n-k), so c adj(sI - A) b = sum c M_k b s^(n-k).
// This gives the loop numerator N = c adj(sI - A) b directly, without subtracting two
// characteristic polynomials. Fixed sizes: the products are unrolled.
void loop_polynomials(const SmallMatrix& A, const SmallVector& b, const SmallRow& c,
                      Coefficients& numerator, Coefficients& denominator) {
  switch (A.rows()) {
    case 1: return loop_polynomials_sized<1>(A, b, c, numerator, denominator);
    case 2: return loop_polynomials_sized<2>(A, b, c, numerator, denominator);
    case 3: return loop_polynomials_sized<3>(A, b, c, numerator, denominator);
    case 4: return loop_polynomials_sized<4>(A, b, c, numerator, denominator);
    case 5: return loop_polynomials_sized<5>(A, b, c, numerator, denominator);
    case 6: return loop_polynomials_sized<6>(A, b, c, numerator, denominator);
    default: return loop_polynomials_sized<7>(A, b, c, numerator, denominator);
  }
}

std::complex<double> evaluate_polynomial(const Coefficients& p, std::complex<double> s) {
  std::complex<double> value = 0.0;
  for (Eigen::Index k = p.size() - 1; k >= 0; --k) value = value * s + p[k];
  return value;
}

// Coefficients in x = omega^2 of |N(j w)|^2 - |D(j w)|^2 (zero at gain crossovers) and of
// Im(N(j w) conj(D(j w))) / omega up to a constant factor (zero at phase crossovers).
// With P(s) P(-s) = sum_m (sum_k (-1)^(m-k) p_k p_(m-k)) s^m, even in s, and s^2 = -x:
//   E_i = (-1)^i [ (N N~)_(2i) - (D D~)_(2i) ],
//   H_i = (-1)^i sum_k (-1)^k n_k d_(2i+1-k)   (from N(s) D(-s) - N(-s) D(s), odd in s).
void crossover_polynomials(const Coefficients& N, const Coefficients& D, Coefficients& E,
                           Coefficients& H) {
  const int n = static_cast<int>(D.size()) - 1;
  E = Coefficients::Zero(n + 1);
  H = Coefficients::Zero(n + 1);
  double sign[kMaxPolynomial];  // (-1)^k
  for (int k = 0; k <= n; ++k) sign[k] = k % 2 == 0 ? 1.0 : -1.0;
  for (int i = 0; i <= n; ++i) {
    const int m = 2 * i;
    double nn = 0.0, dd = 0.0, nd = 0.0;
    for (int k = std::max(0, m - n); k <= std::min(m, n); ++k) {
      nn += sign[m - k] * N[k] * N[m - k];
      dd += sign[m - k] * D[k] * D[m - k];
    }
    for (int k = std::max(0, m + 1 - n); k <= std::min(m + 1, n); ++k) {
      nd += sign[k] * N[k] * D[m + 1 - k];
    }
    E[i] = sign[i] * (nn - dd);
    H[i] = sign[i] * nd;
  }
}

double wrap_degrees(double angle) {
  // To (-180, 180].
  angle = std::fmod(angle, 360.0);
  if (angle > 180.0) angle -= 360.0;
  if (angle <= -180.0) angle += 360.0;
  return angle;
}

// The margins of L = N / D (see loop_margins).
LoopMargins margins_of_polynomials(const Coefficients& N, const Coefficients& D) {
  LoopMargins margins;
  Coefficients E, H;
  if ((N.array() == 0.0).all()) return margins;  // no loop: nothing to cross
  crossover_polynomials(N, D, E, H);

  double roots[kMaxPolynomial];
  const int gain_crossovers = positive_real_roots(E.data(), int(E.size()) - 1, roots);
  for (int i = 0; i < gain_crossovers; ++i) {
    const double omega = std::sqrt(roots[i]);
    const std::complex<double> s(0.0, omega);
    const std::complex<double> d = evaluate_polynomial(D, s);
    if (d == 0.0) continue;
    const std::complex<double> L = evaluate_polynomial(N, s) / d;
    const double pm = wrap_degrees(180.0 + rad_to_deg(std::arg(L)));
    if (std::abs(pm) < std::abs(margins.phase_margin_deg)) {
      margins.phase_margin_deg = pm;
      margins.gain_crossover_rad_s = omega;
    }
  }
  const int phase_crossovers = positive_real_roots(H.data(), int(H.size()) - 1, roots);
  for (int i = 0; i < phase_crossovers; ++i) {
    const double omega = std::sqrt(roots[i]);
    const std::complex<double> s(0.0, omega);
    const std::complex<double> d = evaluate_polynomial(D, s);
    if (d == 0.0) continue;
    const std::complex<double> L = evaluate_polynomial(N, s) / d;
    if (!(L.real() < 0.0)) continue;  // arg L = 0, not -180 deg
    const double gm = -20.0 * std::log10(magnitude(L));
    if (std::abs(gm) < std::abs(margins.gain_margin_db)) {
      margins.gain_margin_db = gm;
      margins.phase_crossover_rad_s = omega;
    }
  }
  return margins;
}

// The margins of L(s) = c (sI - A)^-1 b from its polynomials (see loop_margins).
LoopMargins margins_of(const SmallMatrix& A, const SmallVector& b, const SmallRow& c) {
  Coefficients N, D;
  loop_polynomials(A, b, c, N, D);
  return margins_of_polynomials(N, D);
}

// ---------------------------------------------------------------------------------------
// The closed loop from its loop polynomials (what analyze_closed_loop runs per candidate).
//
// assemble() gives A_open a fixed structure: the plant block P (the aircraft, and the
// auto-throttle integrator when present) is driven by the actuator state (or directly by w
// without an actuator); the actuator reads only itself; the pitch integrator reads only theta
// and nothing in A_open reads it. So, with Delta_P(s) = det(sI - A_P), the actuator factor
// a(s) = s + 1/tau and gain g = 1/tau (a = g = 1 without actuator) and the integrator factor
// i(s) = s (1 without integrator):
//   D(s) = det(sI - A_open) = Delta_P a i,
// and the resolvent times D, from (sI - A_open) v = b and u (sI - A_open) = K:
//   right (D v):  plant j: g i (adj_P b_P)_j,  actuator: g i Delta_P,  integrator: -g (adj_P b_P)_theta
//   left (D u):   integrator: K_int Delta_P a,  plant j: a (i (K_P adj_P)_j - K_int (e_theta^T adj_P)_j),
//                 actuator: i Delta_P K_act + i K_P adj_P b_P - K_int (adj_P b_P)_theta
// where adj_P(s) = sum_k M_k s^(n_P - k) (Faddeev-LeVerrier on the 4 x 4 or 5 x 5 A_P only,
// whose roots do not span the actuator's decades). Then the loop numerator
// N = -K (D v), the closed-loop characteristic polynomial det(sI - A_open - b K) = D + N, and
// at a closed-loop pole s_i the right and left eigenvectors are (D v)(s_i) and (D u)(s_i), so
// the participation factors are p_ki = |(D u)_k (s_i) (D v)_k (s_i)| up to a common factor.

constexpr int kMaxDegree = kMaxStates;  // degree of D

// Ascending coefficients, degree <= kMaxDegree; unused entries are zero.
using Polynomial = std::array<double, kMaxDegree + 1>;

// p (s + a).
Polynomial times_linear(const Polynomial& p, double a) {
  Polynomial r{};
  for (int k = 0; k <= kMaxDegree; ++k) {
    r[k] = a * p[k] + (k > 0 ? p[k - 1] : 0.0);
  }
  return r;
}

Polynomial scaled(const Polynomial& p, double f) {
  Polynomial r;
  for (int k = 0; k <= kMaxDegree; ++k) r[k] = f * p[k];
  return r;
}

void add_scaled(Polynomial& to, const Polynomial& p, double f) {
  for (int k = 0; k <= kMaxDegree; ++k) to[k] += f * p[k];
}

// |p_j(s)| for `count` real polynomials of degree <= `degree` stored coefficient-major
// (coefficients[k][j]: s^k in p_j), side by side. For s = x + iy the remainder of p on
// division by s^2 - 2x s + |s|^2 (zero at s) gives u_k = p_k + 2x u_(k+1) - |s|^2 u_(k+2) and
// p(s) = u_0 - x u_1 + i y u_1.
constexpr int kMaxResolventPolynomials = 2 * kMaxStates;
void magnitudes_at(const double (*coefficients)[kMaxResolventPolynomials], int degree, int count,
                   std::complex<double> s, double* magnitude_out) {
  const double x = s.real(), y = s.imag(), t = 2.0 * x, r = x * x + y * y;
  double u1[kMaxResolventPolynomials], u2[kMaxResolventPolynomials];
  for (int j = 0; j < count; ++j) {
    u1[j] = coefficients[degree][j];
    u2[j] = 0.0;
  }
  for (int k = degree - 1; k >= 1; --k) {
    for (int j = 0; j < count; ++j) {
      const double u = coefficients[k][j] + t * u1[j] - r * u2[j];
      u2[j] = u1[j];
      u1[j] = u;
    }
  }
  for (int j = 0; j < count; ++j) {
    const double re = (degree >= 1 ? coefficients[0][j] + t * u1[j] - r * u2[j] : u1[j]) -
                      (degree >= 1 ? x * u1[j] : 0.0);
    const double im = degree >= 1 ? y * u1[j] : 0.0;
    magnitude_out[j] = std::sqrt(re * re + im * im);
  }
}

struct LoopPolynomials {
  int n = 0;                                  // closed-loop states
  Polynomial D{}, N{};                        // L = N / D at the actuator input
  std::array<Polynomial, kMaxStates> right{}, left{};
};

template <int NP>
LoopPolynomials loop_polynomials_of_plant(const Assembly& a, const std::array<int, 5>& plant) {
  const ClosedLoopLayout& L = a.layout;
  using Matrix = Eigen::Matrix<double, NP, NP>;
  Matrix A_P;
  Eigen::Matrix<double, NP, 1> b_P;
  Eigen::Matrix<double, 1, NP> K_P;
  for (int i = 0; i < NP; ++i) {
    for (int j = 0; j < NP; ++j) A_P(i, j) = a.A_open(plant[i], plant[j]);
    b_P(i) = L.elevator >= 0 ? a.A_open(plant[i], L.elevator) : a.b(plant[i]);
    K_P(i) = a.K(plant[i]);
  }
  const bool actuator = L.elevator >= 0, integrator = L.int_theta_error >= 0;
  const double g = actuator ? a.b(L.elevator) : 1.0;  // 1/tau
  const double K_int = integrator ? a.K(L.int_theta_error) : 0.0;
  const double K_act = actuator ? a.K(L.elevator) : 0.0;

  // Faddeev-LeVerrier on A_P: Delta_P, and the columns adj_P b_P, the rows K_P adj_P and
  // e_theta^T adj_P as polynomials.
  double delta_coefficients[NP + 1];
  std::array<Polynomial, NP> column{}, row_K{}, row_theta{};
  faddeev_leverrier<NP>(A_P, delta_coefficients, [&](int k, const Matrix& M) {
    const int power = NP - k;
    const Eigen::Matrix<double, NP, 1> Mb = M * b_P;
    const Eigen::Matrix<double, 1, NP> KM = K_P * M;
    for (int j = 0; j < NP; ++j) {
      column[j][power] = Mb(j);
      row_K[j][power] = KM(j);
      row_theta[j][power] = M(kTheta, j);
    }
  });
  Polynomial delta{};
  for (int k = 0; k <= NP; ++k) delta[k] = delta_coefficients[k];
  Polynomial K_column{};  // K_P adj_P b_P
  for (int j = 0; j < NP; ++j) add_scaled(K_column, column[j], K_P(j));

  LoopPolynomials r;
  r.n = L.states;
  auto times_a = [&](const Polynomial& p) { return actuator ? times_linear(p, g) : p; };
  auto times_i = [&](const Polynomial& p) { return integrator ? times_linear(p, 0.0) : p; };
  r.D = times_i(times_a(delta));
  for (int j = 0; j < NP; ++j) {
    r.right[plant[j]] = scaled(times_i(column[j]), g);
    Polynomial left = times_i(row_K[j]);
    add_scaled(left, row_theta[j], -K_int);
    r.left[plant[j]] = times_a(left);
  }
  if (actuator) {
    r.right[L.elevator] = scaled(times_i(delta), g);
    Polynomial left = scaled(times_i(delta), K_act);
    add_scaled(left, times_i(K_column), 1.0);
    add_scaled(left, column[kTheta], -K_int);
    r.left[L.elevator] = left;
  }
  if (integrator) {
    r.right[L.int_theta_error] = scaled(column[kTheta], -g);
    r.left[L.int_theta_error] = scaled(times_a(delta), K_int);
  }
  for (int k = 0; k < r.n; ++k) add_scaled(r.N, r.right[k], -a.K(k));
  return r;
}

LoopPolynomials loop_polynomials_of(const Assembly& a) {
  std::array<int, 5> plant{kV, kAlpha, kQ, kTheta, a.layout.int_speed_error};
  return a.layout.int_speed_error >= 0 ? loop_polynomials_of_plant<5>(a, plant)
                                        : loop_polynomials_of_plant<4>(a, plant);
}

// The modes of the closed loop from its loop polynomials; false (nothing assigned) when the
// roots do not converge, a root is (nearly) repeated or the participation is degenerate
// (a closed-loop pole that is also an open-loop pole with no coupling), for the caller's
// eigen-solver fallback.
bool modes_from_loop(const LoopPolynomials& lp, ModeAnalysis& modes) {
  const int n = lp.n;
  double c[kMaxDegree + 1] = {};  // det(sI - A_closed) = D + N
  for (int k = 0; k <= n; ++k) c[k] = lp.D[k] + lp.N[k];
  std::complex<double> roots[kMaxDegree];
  if (!real_polynomial_roots(c, n, roots)) return false;
  if (!roots_are_distinct(roots, n)) return false;
  double sp_share[kMaxDegree] = {}, ph_share[kMaxDegree] = {};
  // The left (columns 0..n-1) and right (n..2n-1) resolvent polynomials, coefficient-major.
  double resolvent[kMaxDegree + 1][kMaxResolventPolynomials];
  for (int k = 0; k <= n; ++k) {
    for (int j = 0; j < n; ++j) {
      resolvent[k][j] = lp.left[j][k];
      resolvent[k][n + j] = lp.right[j][k];
    }
  }
  for (int i = 0; i < n; ++i) {
    const std::complex<double> s = roots[i];
    if (s.imag() < 0.0) continue;  // takes its conjugate partner's shares below
    double size[kMaxResolventPolynomials], p[kMaxStates], total = 0.0;
    magnitudes_at(resolvent, n, 2 * n, s, size);
    for (int k = 0; k < n; ++k) {
      p[k] = size[k] * size[n + k];
      total += p[k];
    }
    if (!(total > 0.0) || !std::isfinite(total)) return false;
    sp_share[i] = (p[kAlpha] + p[kQ]) / total;
    ph_share[i] = (p[kV] + p[kTheta]) / total;
  }
  if (!copy_shares_to_conjugates(roots, n, sp_share, ph_share)) return false;
  modes = modes_from_participation(roots, n, sp_share, ph_share, ModeMethod::loop_polynomial);
  return true;
}

Coefficients coefficients_of(const Polynomial& p, int n) {
  Coefficients c(n + 1);
  for (int k = 0; k <= n; ++k) c[k] = p[k];
  return c;
}

StateSpace system_of(const Assembly& a) {
  const ClosedLoopLayout& L = a.layout;
  const int n = L.states, m = L.inputs;
  StateSpace s;
  s.A = a.A_open + a.b * a.K;
  s.B = a.B_open + a.b * a.K_ref;
  s.C = Eigen::MatrixXd::Zero(n + 2, n);
  s.D = Eigen::MatrixXd::Zero(n + 2, m);
  s.C.topRows(n).setIdentity();
  s.C.row(n) = a.K;
  s.C.row(n + 1) = a.T;
  s.D.row(n) = a.K_ref;
  s.D.row(n + 1) = a.T_ref;
  s.states = {"V", "alpha", "q", "theta"};
  if (L.elevator >= 0) s.states.push_back("elevator");
  if (L.int_theta_error >= 0) s.states.push_back("int_theta_error");
  if (L.int_speed_error >= 0) s.states.push_back("int_speed_error");
  s.inputs = {"theta_ref"};
  if (m == 2) s.inputs.push_back("V_ref");
  s.outputs = s.states;
  s.outputs.push_back("elevator_command");
  s.outputs.push_back("throttle");
  return s;
}

}  // namespace

ClosedLoopLayout closed_loop_layout(const ControllerSpec& controller) {
  const double tau = controller.actuator_time_constant_s;
  if (!std::isfinite(tau) || tau < 0.0) {
    throw InputError(
        "controller.actuator_time_constant_s: must be a finite number >= 0 (0 = "
        "ideal actuator); got " +
        std::to_string(tau));
  }
  ClosedLoopLayout layout;
  int next = 4;
  if (tau > 0.0) layout.elevator = next++;
  if (controller.structure == ControllerStructure::pitch_attitude_pid) {
    layout.int_theta_error = next++;
  }
  if (controller.auto_throttle) {
    layout.int_speed_error = next++;
    layout.inputs = 2;
  }
  layout.states = next;
  return layout;
}

StateSpace closed_loop_system(const StateSpace& aircraft, const ControllerSpec& controller,
                              const Gains& gains) {
  return system_of(assemble(aircraft_matrices(aircraft), controller, gains));
}

StateSpace closed_loop_system(const AircraftLinearModel& aircraft,
                              const ControllerSpec& controller, const Gains& gains) {
  return system_of(assemble(aircraft, controller, gains));
}

LoopTransfer loop_at_actuator_input(const StateSpace& aircraft, const ControllerSpec& controller,
                                    const Gains& gains) {
  return loop_at_actuator_input(aircraft_matrices(aircraft), controller, gains);
}

LoopTransfer loop_at_actuator_input(const AircraftLinearModel& aircraft,
                                    const ControllerSpec& controller, const Gains& gains) {
  const Assembly a = assemble(aircraft, controller, gains);
  // Negative-feedback convention: w = -c z closes the loop, so c = -K.
  return LoopTransfer{a.A_open, a.b, -a.K};
}

std::complex<double> loop_response(const LoopTransfer& loop, double omega_rad_s) {
  const Eigen::Index n = loop.A.rows();
  const Eigen::MatrixXcd M =
      std::complex<double>(0.0, omega_rad_s) * Eigen::MatrixXcd::Identity(n, n) -
      loop.A.cast<std::complex<double>>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(loop.b.cast<std::complex<double>>());
  return (loop.c.cast<std::complex<double>>() * x)(0);
}

LoopMargins loop_margins(const LoopTransfer& loop) {
  if (loop.A.rows() != loop.A.cols() || loop.b.size() != loop.A.rows() ||
      loop.c.size() != loop.A.rows() || loop.A.rows() > kMaxStates || loop.A.rows() < 1) {
    throw std::invalid_argument(
        "loop_margins: need A n x n, b n x 1, c 1 x n with 1 <= n <= " +
        std::to_string(kMaxStates) + "; got A " + std::to_string(loop.A.rows()) + "x" +
        std::to_string(loop.A.cols()) + ", b " + std::to_string(loop.b.size()) + ", c " +
        std::to_string(loop.c.size()));
  }
  return margins_of(loop.A, loop.b, loop.c);
}

namespace {

// Modes, levels and margins of an assembled closed loop (A_closed = A_open + b K).
ClosedLoopAnalysis analyze(const Assembly& a, const OpenLoopResult& open,
                           const RequirementsSpec& requirements) {
  ClosedLoopAnalysis r;
  const LoopPolynomials loop = loop_polynomials_of(a);
  if (!modes_from_loop(loop, r.modes)) r.modes = identify_modes(a.A_open + a.b * a.K);
  r.qualities = assess_flying_qualities(r.modes, open.n_alpha_g_per_rad, requirements.category,
                                        requirements.aircraft_class);
  r.margins = margins_of_polynomials(coefficients_of(loop.N, loop.n), coefficients_of(loop.D, loop.n));
  return r;
}

}  // namespace

ClosedLoopAnalysis analyze_closed_loop(const OpenLoopResult& open, const ControllerSpec& controller,
                                       const Gains& gains, const RequirementsSpec& requirements) {
  assert(open.ok());
  return analyze(assemble(open.model, controller, gains), open, requirements);
}

ClosedLoopResult evaluate_closed_loop(const OpenLoopResult& open, const ControllerSpec& controller,
                                      const Gains& gains, const RequirementsSpec& requirements) {
  assert(open.ok());
  const Assembly a = assemble(open.model, controller, gains);
  ClosedLoopAnalysis analysis = analyze(a, open, requirements);
  ClosedLoopResult r;
  r.system = system_of(a);
  r.modes = analysis.modes;
  r.qualities = analysis.qualities;
  r.margins = analysis.margins;
  return r;
}

}  // namespace morphfq
