// Closed-loop assembly checked against matrices written out by hand, loop margins of
// textbook loops by hand, and the polynomial margins against a dense frequency sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/model/longitudinal_equations.hpp"
#include "support/default_open_loop.hpp"

namespace morphfq {
namespace {

using test::default_open_loop;

ControllerSpec pid(double tau, bool auto_throttle) {
  ControllerSpec c;
  c.structure = ControllerStructure::pitch_attitude_pid;
  c.actuator_time_constant_s = tau;
  c.auto_throttle = auto_throttle;
  return c;
}

TEST(ClosedLoop, PidWithActuatorAndAutoThrottleMatchesHandAssembledMatrix) {
  const OpenLoopResult& open = default_open_loop();
  ASSERT_TRUE(open.ok());
  const Eigen::MatrixXd& a = open.model.A;
  const Eigen::MatrixXd& B = open.model.B;
  const double tau = 0.05, Kp = 1.2, Ki = 0.3, Kd = 0.4, KpV = 0.05, KiV = 0.01;
  Gains g;
  g.Kp = Kp;
  g.Ki = Ki;
  g.Kd = Kd;
  g.Kp_V = KpV;
  g.Ki_V = KiV;
  const StateSpace cl = closed_loop_system(open.model, pid(tau, true), g);

  // z = [V, alpha, q, theta, de, int e_theta, int e_V]:
  //   aircraft rows: A x + b_e de + b_t dt, dt = -KpV V + KiV int_eV + KpV V_ref
  //   de_dot = (de_cmd - de)/tau, de_cmd = Kp theta + Kd q - Ki int_e - Kp theta_ref
  //   int_e_dot = theta_ref - theta, int_eV_dot = V_ref - V
  const double bt0 = B(0, 1), bt1 = B(1, 1), bt2 = B(2, 1), bt3 = B(3, 1);
  const double be0 = B(0, 0), be1 = B(1, 0), be2 = B(2, 0), be3 = B(3, 0);
  Eigen::MatrixXd expected(7, 7);
  // clang-format off
  expected << a(0, 0) - bt0 * KpV, a(0, 1), a(0, 2), a(0, 3), be0, 0, bt0 * KiV,
              a(1, 0) - bt1 * KpV, a(1, 1), a(1, 2), a(1, 3), be1, 0, bt1 * KiV,
              a(2, 0) - bt2 * KpV, a(2, 1), a(2, 2), a(2, 3), be2, 0, bt2 * KiV,
              a(3, 0) - bt3 * KpV, a(3, 1), a(3, 2), a(3, 3), be3, 0, bt3 * KiV,
              0, 0, Kd / tau, Kp / tau, -1 / tau, -Ki / tau, 0,
              0, 0, 0, -1, 0, 0, 0,
              -1, 0, 0, 0, 0, 0, 0;
  Eigen::MatrixXd expected_B(7, 2);
  expected_B << 0, bt0 * KpV,
                0, bt1 * KpV,
                0, bt2 * KpV,
                0, bt3 * KpV,
                -Kp / tau, 0,
                1, 0,
                0, 1;
  // clang-format on
  ASSERT_EQ(cl.A.rows(), 7);
  EXPECT_LT((cl.A - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((cl.B - expected_B).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(cl.states, (std::vector<std::string>{"V", "alpha", "q", "theta", "elevator",
                                                 "int_theta_error", "int_speed_error"}));
  EXPECT_EQ(cl.inputs, (std::vector<std::string>{"theta_ref", "V_ref"}));
  // Outputs: the states, then the elevator command and the throttle.
  ASSERT_EQ(cl.C.rows(), 9);
  EXPECT_EQ(cl.outputs[7], "elevator_command");
  EXPECT_EQ(cl.outputs[8], "throttle");
  EXPECT_DOUBLE_EQ(cl.C(7, kTheta), Kp);
  EXPECT_DOUBLE_EQ(cl.C(7, kQ), Kd);
  EXPECT_DOUBLE_EQ(cl.C(7, 5), -Ki);
  EXPECT_DOUBLE_EQ(cl.D(7, 0), -Kp);
  EXPECT_DOUBLE_EQ(cl.C(8, kV), -KpV);
  EXPECT_DOUBLE_EQ(cl.C(8, 6), KiV);
  EXPECT_DOUBLE_EQ(cl.D(8, 1), KpV);
}

TEST(ClosedLoop, IdealActuatorPidSubstitutesTheCommand) {
  const OpenLoopResult& open = default_open_loop();
  const Eigen::MatrixXd& a = open.model.A;
  const Eigen::MatrixXd& B = open.model.B;
  const double Kp = 2.0, Ki = 0.5, Kd = 0.3;
  Gains g;
  g.Kp = Kp;
  g.Ki = Ki;
  g.Kd = Kd;
  const StateSpace cl = closed_loop_system(open.model, pid(0.0, false), g);
  // z = [V, alpha, q, theta, int e_theta]; de = Kp theta + Kd q - Ki int_e - Kp theta_ref.
  Eigen::MatrixXd expected(5, 5);
  for (int i = 0; i < 4; ++i) {
    const double be = B(i, 0);
    expected.row(i) << a(i, 0), a(i, 1), a(i, 2) + be * Kd, a(i, 3) + be * Kp, -be * Ki;
  }
  expected.row(4) << 0, 0, 0, -1, 0;
  ASSERT_EQ(cl.A.rows(), 5);
  EXPECT_LT((cl.A - expected).cwiseAbs().maxCoeff(), 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(cl.B(i, 0), -B(i, 0) * Kp, 1e-12);
  EXPECT_DOUBLE_EQ(cl.B(4, 0), 1.0);
  EXPECT_EQ(cl.states.back(), "int_theta_error");
}

TEST(ClosedLoop, PitchDamperWithActuatorMatchesHandAssembledMatrix) {
  const OpenLoopResult& open = default_open_loop();
  const Eigen::MatrixXd& a = open.model.A;
  const Eigen::MatrixXd& B = open.model.B;
  ControllerSpec c;
  c.structure = ControllerStructure::pitch_damper;
  c.actuator_time_constant_s = 0.1;
  Gains g;
  g.Kq = 0.7;
  const StateSpace cl = closed_loop_system(open.model, c, g);
  Eigen::MatrixXd expected(5, 5);
  for (int i = 0; i < 4; ++i) expected.row(i) << a(i, 0), a(i, 1), a(i, 2), a(i, 3), B(i, 0);
  expected.row(4) << 0, 0, 0.7 / 0.1, 0, -1 / 0.1;
  EXPECT_LT((cl.A - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(cl.B.cwiseAbs().maxCoeff(), 1e-15);  // theta_ref drives nothing
}

TEST(ClosedLoop, LayoutNamesEveryState) {
  ClosedLoopLayout l = closed_loop_layout(pid(0.05, true));
  EXPECT_EQ(l.states, 7);
  EXPECT_EQ(l.inputs, 2);
  EXPECT_EQ(l.elevator, 4);
  EXPECT_EQ(l.int_theta_error, 5);
  EXPECT_EQ(l.int_speed_error, 6);
  l = closed_loop_layout(pid(0.0, false));
  EXPECT_EQ(l.states, 5);
  EXPECT_EQ(l.elevator, -1);
  EXPECT_EQ(l.int_theta_error, 4);
  EXPECT_EQ(l.int_speed_error, -1);
}

TEST(ClosedLoop, NegativeActuatorTimeConstantIsRejectedByName) {
  try {
    closed_loop_layout(pid(-0.1, false));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("actuator_time_constant_s"), std::string::npos);
  }
}

TEST(ClosedLoop, ClosingTheBrokenLoopGivesTheClosedLoop) {
  const OpenLoopResult& open = default_open_loop();
  Gains g;
  g.Kp = 1.5;
  g.Ki = 0.4;
  g.Kd = 0.2;
  g.Kp_V = 0.03;
  g.Ki_V = 0.005;
  for (const double tau : {0.0, 0.05}) {
    const ControllerSpec c = pid(tau, true);
    const LoopTransfer loop = loop_at_actuator_input(open.model, c, g);
    const StateSpace cl = closed_loop_system(open.model, c, g);
    EXPECT_LT((loop.A - loop.b * loop.c - cl.A).cwiseAbs().maxCoeff(), 1e-12) << tau;
  }
}

TEST(ClosedLoop, ZeroGainDamperKeepsTheOpenLoopRootsPlusTheActuator) {
  const OpenLoopResult& open = default_open_loop();
  ControllerSpec c;
  c.structure = ControllerStructure::pitch_damper;
  c.actuator_time_constant_s = 0.05;
  const ClosedLoopResult r = evaluate_closed_loop(open, c, Gains{}, RequirementsSpec{});
  ASSERT_EQ(r.modes.eigenvalues.size(), 5);
  // Block triangular: the aircraft's roots and -1/tau.
  int actuator_roots = 0;
  for (int i = 0; i < 5; ++i) {
    if (std::abs(r.modes.eigenvalues[i] - std::complex<double>(-20.0, 0.0)) < 1e-9)
      ++actuator_roots;
  }
  EXPECT_EQ(actuator_roots, 1);
  EXPECT_NEAR(r.modes.phugoid.zeta, open.modes.phugoid.zeta, 1e-9);
  EXPECT_NEAR(r.modes.short_period.wn_rad_s, open.modes.short_period.wn_rad_s, 1e-9);
  EXPECT_EQ(r.qualities.phugoid_damping.level, open.qualities.phugoid_damping.level);
  // No loop: no crossover.
  EXPECT_TRUE(std::isinf(r.margins.gain_margin_db));
  EXPECT_TRUE(std::isinf(r.margins.phase_margin_deg));
}

TEST(ClosedLoop, AttitudeHoldDampsThePhugoid) {
  const OpenLoopResult& open = default_open_loop();
  ASSERT_EQ(open.qualities.phugoid_damping.level, 2);
  Gains g;
  g.Kp = 0.4;
  g.Ki = 0.2;
  g.Kd = 0.06;
  const ClosedLoopResult r = evaluate_closed_loop(open, pid(0.05, false), g, RequirementsSpec{});
  EXPECT_TRUE(r.modes.stable);
  EXPECT_EQ(r.qualities.phugoid_damping.level, 1);
  EXPECT_GT(r.modes.phugoid.zeta, 0.04);
  EXPECT_TRUE(r.modes.short_period.found);
}

// L(s) = K / (s (s+1) (s+2)) = K / (s^3 + 3 s^2 + 2 s) in controllable canonical form.
LoopTransfer third_order_loop(double K) {
  LoopTransfer loop;
  loop.A = Eigen::MatrixXd::Zero(3, 3);
  loop.A(0, 1) = 1.0;
  loop.A(1, 2) = 1.0;
  loop.A(2, 1) = -2.0;
  loop.A(2, 2) = -3.0;
  loop.b = Eigen::VectorXd::Unit(3, 2);
  loop.c = Eigen::RowVectorXd::Zero(3);
  loop.c(0) = K;
  return loop;
}

TEST(LoopMargins, ThirdOrderLoopByHand) {
  // Phase crossover: Im D(jw) = 2w - w^3 = 0 at w = sqrt(2), where D = -3 w^2 = -6 and
  // L = -K/6: GM = 20 log10(6/K).
  for (const double K : {1.0, 2.0, 4.5}) {
    const LoopMargins m = loop_margins(third_order_loop(K));
    EXPECT_NEAR(m.phase_crossover_rad_s, std::sqrt(2.0), 1e-9) << K;
    EXPECT_NEAR(m.gain_margin_db, 20.0 * std::log10(6.0 / K), 1e-9) << K;
  }
  // K = 6 is neutrally stable, K = 12 unstable: GM = -6.02 dB (a gain reduction restores).
  EXPECT_NEAR(loop_margins(third_order_loop(12.0)).gain_margin_db, -20.0 * std::log10(2.0), 1e-9);
  // Gain crossover of K = 2: w^2 (w^2 + 1)(w^2 + 4) = 4, i.e. x^3 + 5x^2 + 4x - 4 = 0 for
  // x = w^2; bisection on [0, 1] (f(0) = -4 < 0 < f(1) = 6).
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double x = 0.5 * (lo + hi);
    ((x * x * x + 5 * x * x + 4 * x - 4) < 0 ? lo : hi) = x;
  }
  const double wc = std::sqrt(0.5 * (lo + hi));
  const double pm = 180.0 - 90.0 - (std::atan(wc) + std::atan(wc / 2.0)) * 180.0 / std::numbers::pi;
  const LoopMargins m = loop_margins(third_order_loop(2.0));
  EXPECT_NEAR(m.gain_crossover_rad_s, wc, 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, pm, 1e-7);
}

TEST(LoopMargins, SecondOrderLoopByHand) {
  // L = 1/(s (s+1)): |L| = 1 at w^2 (w^2 + 1) = 1, w^2 = (sqrt(5) - 1)/2; the phase
  // -90 - atan(w) never reaches -180, so GM is infinite. PM = 90 - atan(wc) = 51.83 deg.
  LoopTransfer loop;
  loop.A = Eigen::MatrixXd::Zero(2, 2);
  loop.A(0, 1) = 1.0;
  loop.A(1, 1) = -1.0;
  loop.b = Eigen::VectorXd::Unit(2, 1);
  loop.c = Eigen::RowVectorXd::Unit(2, 0);
  const double wc = std::sqrt((std::sqrt(5.0) - 1.0) / 2.0);
  const LoopMargins m = loop_margins(loop);
  EXPECT_NEAR(m.gain_crossover_rad_s, wc, 1e-12);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - std::atan(wc) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(m.phase_margin_deg, 51.8273, 1e-4);
  EXPECT_TRUE(std::isinf(m.gain_margin_db));
  EXPECT_TRUE(std::isnan(m.phase_crossover_rad_s));
}

TEST(LoopMargins, ResponseMatchesTheTransferFunction) {
  const LoopTransfer loop = third_order_loop(3.0);
  for (const double w : {0.1, 1.0, 7.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> expected = 3.0 / (s * (s + 1.0) * (s + 2.0));
    EXPECT_LT(std::abs(loop_response(loop, w) - expected), 1e-12 * std::abs(expected));
  }
}

TEST(LoopMargins, MalformedLoopIsRejected) {
  LoopTransfer loop = third_order_loop(1.0);
  loop.b = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(loop_margins(loop), std::invalid_argument);
}

// Margins by brute force: a dense logarithmic sweep of loop_response (an LU solve at each
// frequency, no polynomials), each sign change of |L| - 1 or of Im L refined by bisection.
LoopMargins swept_margins(const LoopTransfer& loop) {
  LoopMargins m;
  const auto gain = [&](double w) { return std::abs(loop_response(loop, w)) - 1.0; };
  const auto imag = [&](double w) { return loop_response(loop, w).imag(); };
  const auto bisect = [](auto f, double lo, double hi) {
    const bool lo_negative = f(lo) < 0.0;
    for (int i = 0; i < 100; ++i) {
      const double mid = std::sqrt(lo * hi);
      ((f(mid) < 0.0) == lo_negative ? lo : hi) = mid;
    }
    return std::sqrt(lo * hi);
  };
  const int points = 40000;
  const double w_min = 1e-4, w_max = 1e4;
  double previous_w = w_min, previous_gain = gain(w_min), previous_imag = imag(w_min);
  for (int i = 1; i <= points; ++i) {
    const double w = w_min * std::pow(w_max / w_min, double(i) / points);
    const double g = gain(w), im = imag(w);
    if ((g < 0.0) != (previous_gain < 0.0)) {
      const double wc = bisect(gain, previous_w, w);
      const double pm = 180.0 + std::arg(loop_response(loop, wc)) * 180.0 / std::numbers::pi;
      const double wrapped = pm > 180.0 ? pm - 360.0 : pm;
      if (std::abs(wrapped) < std::abs(m.phase_margin_deg)) {
        m.phase_margin_deg = wrapped;
        m.gain_crossover_rad_s = wc;
      }
    }
    if ((im < 0.0) != (previous_imag < 0.0)) {
      const double w180 = bisect(imag, previous_w, w);
      const std::complex<double> L = loop_response(loop, w180);
      if (L.real() < 0.0) {
        const double gm = -20.0 * std::log10(std::abs(L));
        if (std::abs(gm) < std::abs(m.gain_margin_db)) {
          m.gain_margin_db = gm;
          m.phase_crossover_rad_s = w180;
        }
      }
    }
    previous_w = w;
    previous_gain = g;
    previous_imag = im;
  }
  return m;
}

struct SweepCase {
  ControllerStructure structure;
  double tau;
  bool auto_throttle;
  Gains gains;
};

TEST(LoopMargins, PolynomialMarginsAgreeWithADenseSweep) {
  const OpenLoopResult& open = default_open_loop();
  const auto gains = [](double Kp, double Ki, double Kd, double Kq, double KpV, double KiV) {
    Gains g;
    g.Kp = Kp;
    g.Ki = Ki;
    g.Kd = Kd;
    g.Kq = Kq;
    g.Kp_V = KpV;
    g.Ki_V = KiV;
    return g;
  };
  const std::vector<SweepCase> cases = {
      {ControllerStructure::pitch_attitude_pid, 0.05, false, gains(0.4, 0.2, 0.06, 0, 0, 0)},
      {ControllerStructure::pitch_attitude_pid, 0.05, false, gains(4.0, 1.0, 0.0, 0, 0, 0)},
      {ControllerStructure::pitch_attitude_pid, 0.1, true, gains(2.0, 0.5, 0.3, 0, 0.05, 0.01)},
      {ControllerStructure::pitch_attitude_pid, 0.0, false, gains(1.0, 0.3, 0.2, 0, 0, 0)},
      {ControllerStructure::pitch_damper, 0.05, false, gains(0, 0, 0, 0.5, 0, 0)},
      {ControllerStructure::pitch_damper, 0.2, true, gains(0, 0, 0, 1.5, 0.1, 0.02)},
  };
  int finite_gain_margins = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const SweepCase& c = cases[k];
    ControllerSpec spec;
    spec.structure = c.structure;
    spec.actuator_time_constant_s = c.tau;
    spec.auto_throttle = c.auto_throttle;
    const LoopTransfer loop = loop_at_actuator_input(open.model, spec, c.gains);
    const LoopMargins exact = loop_margins(loop);
    const LoopMargins swept = swept_margins(loop);
    SCOPED_TRACE("case " + std::to_string(k));
    // Crossover frequencies agree to 1e-7 relative: the Faddeev-LeVerrier coefficients
    // carry rounding in their low-order terms, which moves low-frequency crossovers.
    if (std::isinf(swept.phase_margin_deg)) {
      EXPECT_TRUE(std::isinf(exact.phase_margin_deg));
    } else {
      EXPECT_NEAR(exact.phase_margin_deg, swept.phase_margin_deg, 1e-6);
      EXPECT_NEAR(exact.gain_crossover_rad_s, swept.gain_crossover_rad_s,
                  1e-7 * swept.gain_crossover_rad_s);
    }
    if (std::isinf(swept.gain_margin_db)) {
      EXPECT_TRUE(std::isinf(exact.gain_margin_db));
    } else {
      ++finite_gain_margins;
      EXPECT_NEAR(exact.gain_margin_db, swept.gain_margin_db, 1e-6);
      EXPECT_NEAR(exact.phase_crossover_rad_s, swept.phase_crossover_rad_s,
                  1e-7 * swept.phase_crossover_rad_s);
    }
  }
  EXPECT_GE(finite_gain_margins, 2);  // the cases exercise both kinds of crossover
}

}  // namespace
}  // namespace morphfq
