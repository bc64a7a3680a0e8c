// Naming of the closed-loop modes in the two cases of issue 16 whose eigenvalues an
// independent rebuild (Octave control package) gave: a named mode must be mostly aircraft
// states, so the actuator root never pairs with the slow speed root as a "phugoid".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/analysis/modes.hpp"
#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/io/problem.hpp"
#include "support/eigen_reference.hpp"

namespace morphfq {
namespace {

OpenLoopResult open_loop_of(const Problem& problem) {
  const AircraftModel model = AircraftModel::from_problem(problem);
  return evaluate_open_loop(model, make_operating_point(problem.flight_condition),
                            problem.requirements);
}

// Both routes to the closed-loop modes: the per-candidate loop polynomials
// (evaluate_closed_loop) and identify_modes on the assembled A.
std::vector<ModeAnalysis> both_routes(const Problem& problem, const Gains& gains) {
  const OpenLoopResult open = open_loop_of(problem);
  EXPECT_TRUE(open.ok());
  const ClosedLoopResult cl =
      evaluate_closed_loop(open, problem.controller, gains, problem.requirements);
  return {cl.modes, identify_modes(cl.system.A)};
}

void expect_pair(const Mode& m, double re, double im, double tolerance) {
  ASSERT_TRUE(m.found);
  ASSERT_TRUE(m.oscillatory);
  EXPECT_NEAR(m.root1.real(), re, tolerance);
  EXPECT_NEAR(std::abs(m.root1.imag()), im, tolerance);
}

TEST(ModeNaming, NavionDesignNamesTheOscillatoryPairNotTheActuatorRoot) {
  // The navion_nelson design's gains (Kp 0.8956, Ki 2, Kd 0.2968, tau 0.05 s). The issue's
  // eigenvalues: -0.0508 (speed), -15.51 (70 % actuator), -0.71 +- 1.50j (zeta 0.427),
  // and the short period -4.04 +- 2.24j. The old naming called (-0.0508, -15.51) the
  // phugoid (zeta 8.76).
  const Problem problem =
      load_problem(std::string(MORPHFQ_SOURCE_DIR) + "/problems/navion_nelson.yaml");
  Gains g;
  g.Kp = 0.8955542047952915;
  g.Ki = 2.0;
  g.Kd = 0.29680653170503096;
  for (const ModeAnalysis& modes : both_routes(problem, g)) {
    expect_pair(modes.phugoid, -0.71, 1.50, 0.01);
    EXPECT_NEAR(modes.phugoid.zeta, 0.427, 0.002);
    expect_pair(modes.short_period, -4.04, 2.24, 0.01);
    EXPECT_FALSE(modes.phugoid.single_root);
  }
}

TEST(ModeNaming, LowGainAttitudeHoldNamesTheLightlyDampedPair) {
  // Default problem at lambda = rho = 0 with Kp 0.06, Ki 1, Kd 0: the eigenvalues
  // -0.0287 (speed), -20.006 (99.8 % actuator) and -0.115 +- 0.833j (zeta 0.137); the old
  // naming gave the phugoid (-0.0287, -20.006), zeta 13.2.
  Problem problem = default_problem();
  problem.flight_condition.lambda = 0.0;
  problem.flight_condition.rho = 0.0;
  Gains g;
  g.Kp = 0.06;
  g.Ki = 1.0;
  g.Kd = 0.0;
  for (const ModeAnalysis& modes : both_routes(problem, g)) {
    expect_pair(modes.phugoid, -0.115, 0.833, 0.002);
    EXPECT_NEAR(modes.phugoid.zeta, 0.137, 0.002);
    for (const std::complex<double> s : {modes.short_period.root1, modes.short_period.root2}) {
      EXPECT_GT(s.real(), -19.0) << "the actuator root is not the short period";
    }
  }
}

TEST(ModeNaming, LoneSlowSpeedRootIsANonOscillatoryPhugoid) {
  // States [V, alpha, q, theta, x1, x2]: a speed root -0.03 in V alone, the short period
  // -2 +- 3j in (alpha, q), and theta held by two controller states x1, x2 in a symmetric
  // block H diag(-3, -6, -9) H, H the Householder reflection with first column u =
  // (sqrt 0.4, sqrt 0.3, sqrt 0.3). Its eigenvectors are H's columns, so theta's
  // participation in its roots is 0.4, 0.3, 0.3: none is mostly aircraft. The one
  // mostly-aircraft real root left is -0.03: a non-oscillatory phugoid.
  const Eigen::Vector3d u(std::sqrt(0.4), std::sqrt(0.3), std::sqrt(0.3));
  const Eigen::Vector3d w = u - Eigen::Vector3d::UnitX();
  const Eigen::Matrix3d H = Eigen::Matrix3d::Identity() - 2.0 * w * w.transpose() / w.squaredNorm();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
  A(0, 0) = -0.03;
  A(0, 1) = 0.01;  // V reads alpha weakly
  A(1, 1) = -2.0;
  A(1, 2) = 1.0;
  A(2, 1) = -9.0;
  A(2, 2) = -2.0;
  A.block<3, 3>(3, 3) = H * Eigen::Vector3d(-3.0, -6.0, -9.0).asDiagonal() * H;
  const ModeAnalysis modes = identify_modes(A);
  ASSERT_TRUE(modes.phugoid.found);
  EXPECT_TRUE(modes.phugoid.single_root);
  EXPECT_FALSE(modes.phugoid.oscillatory);
  EXPECT_NEAR(modes.phugoid.root1.real(), -0.03, 1e-9);
  EXPECT_NEAR(modes.phugoid.wn_rad_s, 0.03, 1e-9);
  EXPECT_NEAR(modes.phugoid.zeta, 1.0, 1e-12);  // -sigma/|sigma| of a decaying root
  EXPECT_NEAR(modes.phugoid.time_to_half_s, std::log(2.0) / 0.03, 1e-6);
  expect_pair(modes.short_period, -2.0, 3.0, 1e-6);
}

// Participation shares (alpha + q, V + theta) of every root of A from Eigen's eigenvectors
// (test::eigenvector_shares): a second route beside identify_modes' polynomial paths.
struct RootShares {
  std::complex<double> root;
  double alpha_q, speed_theta;
};
std::vector<RootShares> every_root_shares(const Eigen::MatrixXd& A) {
  const Eigen::VectorXcd roots = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  std::vector<RootShares> shares;
  for (const std::complex<double> s : roots) {
    const test::Shares sh = test::eigenvector_shares(A, s);
    shares.push_back({s, sh.short_period, sh.phugoid});
  }
  return shares;
}

const RootShares& shares_of(const std::vector<RootShares>& shares, std::complex<double> root) {
  const RootShares* best = &shares.front();
  for (const RootShares& s : shares) {
    if (std::abs(s.root - root) < std::abs(best->root - root)) best = &s;
  }
  return *best;
}

TEST(ModeNaming, SplitAlphaQPairIsTheShortPeriodAndTheSpeedRootThePhugoid) {
  // A strongly augmented loop built from chosen modes: A = Q L Q^T with Q orthogonal
  // (Householder QR of chosen columns) and L = diag(-0.05, -15, -2.5, -7, [-2 3; -3 -2]) over
  // the states [V, alpha, q, theta, elevator, integrator]. For such an A the participation of a real
  // root i in state k is Q_ki^2 and that of the pair on columns a, b is (Q_ka^2 + Q_kb^2)/2,
  // computed here by hand from Q. The split alpha-q pair (-2.5, -7) carries mostly alpha + q,
  // the speed root -0.05 mostly V, the pair -2 +- 3j is shared between alpha, theta and the
  // integrator. The short period is (-2.5, -7); the phugoid is the lone speed root, never the
  // speed root paired with the alpha root -2.5.
  Eigen::MatrixXd M(6, 6);
  M.col(0) << 1.0, 0.0, 0.0, 0.1, 0.0, 0.0;    // speed root -0.05
  M.col(1) << 0.0, 0.0, 0.1, 0.0, 1.0, 0.1;    // actuator root -15
  M.col(2) << 0.0, 0.7, 0.2, 0.4, 0.1, 0.55;   // alpha root -2.5
  M.col(3) << 0.0, -0.2, 0.7, 0.4, 0.4, -0.3;  // pitch-rate root -7
  M.col(4) << 0.0, 0.5, -0.3, 0.5, 0.0, -0.4;  // the pair -2 +- 3j, first column
  M.col(5) << 0.0, -0.3, 0.4, 0.4, -0.2, 0.3;  // second column
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(6, 6);
  L(0, 0) = -0.05;
  L(1, 1) = -15.0;
  L(2, 2) = -2.5;
  L(3, 3) = -7.0;
  L(4, 4) = L(5, 5) = -2.0;
  L(4, 5) = 3.0;
  L(5, 4) = -3.0;
  const Eigen::MatrixXd A = Q * L * Q.transpose();
  const auto share = [&](int column, int k) { return Q(k, column) * Q(k, column); };
  const auto alpha_q = [&](int c) { return share(c, 1) + share(c, 2); };
  const auto speed_theta = [&](int c) { return share(c, 0) + share(c, 3); };
  // The hand participations make the case (Q from these columns: alpha root 0.54 alpha + q,
  // rate root 0.63, the pair 0.41 alpha + q and 0.30 V + theta, the speed root 1.0 V + theta):
  // both split roots mostly alpha + q, the pair mostly aircraft with more alpha + q than
  // V + theta but less than the split pair. The former naming (largest combined share) took
  // the pair as short period and (speed root, alpha root) as the phugoid: 0.41 + 0.58 against
  // 0.585 + 0.30.
  ASSERT_GT(alpha_q(2), speed_theta(2));
  ASSERT_GT(alpha_q(3), speed_theta(3));
  ASSERT_NEAR(speed_theta(0), 1.0, 1e-12);
  ASSERT_LT(alpha_q(1) + speed_theta(1), 0.5);  // the actuator root is not aircraft
  const double pair_alpha_q = 0.5 * (alpha_q(4) + alpha_q(5));
  const double pair_speed_theta = 0.5 * (speed_theta(4) + speed_theta(5));
  ASSERT_GT(pair_alpha_q + pair_speed_theta, 0.5);
  ASSERT_GT(pair_alpha_q, pair_speed_theta);
  ASSERT_LT(pair_alpha_q, 0.5 * (alpha_q(2) + alpha_q(3)));
  ASSERT_GT(pair_alpha_q + 0.5 * (speed_theta(0) + speed_theta(2)),
            0.5 * (alpha_q(2) + alpha_q(3)) + pair_speed_theta);

  const ModeAnalysis modes = identify_modes(A);
  ASSERT_TRUE(modes.short_period.found);
  EXPECT_FALSE(modes.short_period.oscillatory);
  EXPECT_NEAR(std::max(modes.short_period.root1.real(), modes.short_period.root2.real()), -2.5,
              1e-9);
  EXPECT_NEAR(std::min(modes.short_period.root1.real(), modes.short_period.root2.real()), -7.0,
              1e-9);
  EXPECT_NEAR(modes.short_period.wn_rad_s, std::sqrt(2.5 * 7.0), 1e-9);
  EXPECT_NEAR(modes.short_period.zeta, 9.5 / (2.0 * std::sqrt(17.5)), 1e-9);
  EXPECT_NEAR(modes.short_period.participation, 0.5 * (alpha_q(2) + alpha_q(3)), 1e-9);
  ASSERT_TRUE(modes.phugoid.found);
  EXPECT_TRUE(modes.phugoid.single_root);
  EXPECT_NEAR(modes.phugoid.root1.real(), -0.05, 1e-9);
  EXPECT_NEAR(modes.phugoid.participation, speed_theta(0), 1e-9);
}

TEST(ModeNaming, MinDragScheduleHighKdPointNamesTheSplitAlphaQPair) {
  // The interpolated schedule design of problems/morphing_min_drag.yaml with the Kd box [0, 2]
  // at 47.5 m/s, 4000 m (lambda 0.681; Kp 2.196, Ki 15.3, Kd 0.900, b 0.604, Tf 0.951 s).
  // Closed-loop roots -10.02, -6.80, -2.63, -1.95 +- 3.12j, -0.061 (and the prefilter
  // -1.05). The former naming took (-6.80, -10.02) as the short period (CAP 8.71, Level 2) and
  // (-0.061, -2.63) as the phugoid though -2.63 is half alpha. Expected from the eigenvector
  // participations computed here: the short period is the two real roots that carry more
  // alpha + q than V + theta with the largest mean alpha + q share, the phugoid the speed root.
  Problem problem =
      load_problem(std::string(MORPHFQ_SOURCE_DIR) + "/problems/morphing_min_drag.yaml");
  problem.flight_condition.speed_m_s = 47.5;
  problem.flight_condition.altitude_m = 4000.0;
  problem.flight_condition.lambda = 0.681;
  problem.flight_condition.rho = 0.0;
  Gains g;
  g.Kp = 2.196;
  g.Ki = 15.3;
  g.Kd = 0.900;
  g.b = 0.604;
  g.Tf_s = 0.951;
  const OpenLoopResult open = open_loop_of(problem);
  ASSERT_TRUE(open.ok());
  const ClosedLoopResult cl =
      evaluate_closed_loop(open, problem.controller, g, problem.requirements);
  const std::vector<RootShares> shares = every_root_shares(cl.system.A);
  // The best short-period pair by hand: over pairs of real roots both mostly aircraft and
  // alpha + q dominated, the largest mean alpha + q share.
  double best = -1.0;
  std::complex<double> best_a, best_b;
  for (size_t i = 0; i < shares.size(); ++i) {
    for (size_t j = i + 1; j < shares.size(); ++j) {
      const RootShares &a = shares[i], &b = shares[j];
      if (std::abs(a.root.imag()) > 0.0 || std::abs(b.root.imag()) > 0.0) continue;
      if (a.alpha_q + a.speed_theta <= 0.5 || b.alpha_q + b.speed_theta <= 0.5) continue;
      if (a.alpha_q <= a.speed_theta || b.alpha_q <= b.speed_theta) continue;
      if (0.5 * (a.alpha_q + b.alpha_q) > best) {
        best = 0.5 * (a.alpha_q + b.alpha_q);
        best_a = a.root;
        best_b = b.root;
      }
    }
  }
  ASSERT_GT(best, 0.0);
  EXPECT_NEAR(std::max(best_a.real(), best_b.real()), -2.633, 0.002);
  EXPECT_NEAR(std::min(best_a.real(), best_b.real()), -6.803, 0.002);
  // The oscillatory pair carries less alpha + q than that pair, so it stays unnamed.
  const RootShares& pair = shares_of(shares, {-1.948, 3.122});
  EXPECT_NEAR(pair.root.real(), -1.948, 0.002);
  EXPECT_LT(pair.alpha_q, best);
  for (const ModeAnalysis& modes : {cl.modes, identify_modes(cl.system.A)}) {
    ASSERT_TRUE(modes.short_period.found);
    EXPECT_FALSE(modes.short_period.oscillatory);
    EXPECT_NEAR(std::max(modes.short_period.root1.real(), modes.short_period.root2.real()),
                std::max(best_a.real(), best_b.real()), 1e-6);
    EXPECT_NEAR(std::min(modes.short_period.root1.real(), modes.short_period.root2.real()),
                std::min(best_a.real(), best_b.real()), 1e-6);
    ASSERT_TRUE(modes.phugoid.found);
    EXPECT_TRUE(modes.phugoid.single_root);
    EXPECT_NEAR(modes.phugoid.root1.real(), -0.0608, 0.0002);
    EXPECT_GT(shares_of(shares, modes.phugoid.root1).speed_theta, 0.9);
  }
  // CAP = wn^2 / (n/alpha) with wn^2 = s1 s2 of the split pair: 17.9 / 7.82, inside [0.085, 3.6]
  // (MIL-F-8785C 3.2.2.1.1, category B), so the point is Level 1.
  const double cap = (best_a * best_b).real() / open.n_alpha_g_per_rad;
  EXPECT_NEAR(cl.qualities.cap.value, cap, 1e-6 * cap);
  EXPECT_NEAR(cap, 2.29, 0.01);
  EXPECT_EQ(cl.qualities.level, 1);
}

// The short-period candidates of the documented rule, built here from Eigen's eigenvectors:
// conjugate pairs and pairs of real roots whose roots each lie mostly (> 50 %) in the aircraft
// states and carry more alpha + q than V + theta. The one with the largest mean alpha + q share
// is the rule's short period when the phugoid candidate is disjoint from every short-period
// candidate (in the Navion sweeps below the theta-integrator pair, 0.40 V + theta against 0.18
// alpha + q): the joint score then differs between them by the alpha + q share alone.
// Returns its roots and the number of candidates (found = false when there is none).
struct ExpectedShortPeriod {
  bool found = false;
  int candidates = 0;
  std::complex<double> s1, s2;
};
ExpectedShortPeriod expected_short_period(const Eigen::MatrixXd& A) {
  const std::vector<RootShares> shares = every_root_shares(A);
  const auto is_real_root = [](std::complex<double> s) {
    return std::abs(s.imag()) <= 1e-9 * std::max(1.0, std::abs(s));
  };
  const auto eligible = [](const RootShares& r) {
    return r.alpha_q + r.speed_theta > 0.5 && r.alpha_q > r.speed_theta;
  };
  ExpectedShortPeriod best;
  double best_share = -1.0;
  const auto consider = [&](const RootShares& a, const RootShares& b) {
    ++best.candidates;
    const double share = 0.5 * (a.alpha_q + b.alpha_q);
    if (share > best_share) {
      best_share = share;
      best.found = true;
      best.s1 = a.root;
      best.s2 = b.root;
    }
  };
  for (size_t i = 0; i < shares.size(); ++i) {
    const RootShares& a = shares[i];
    if (!is_real_root(a.root)) {
      if (a.root.imag() > 0.0 && eligible(a)) consider(a, {std::conj(a.root), a.alpha_q, 0.0});
      continue;
    }
    for (size_t j = i + 1; j < shares.size(); ++j) {
      if (is_real_root(shares[j].root) && eligible(a) && eligible(shares[j]))
        consider(a, shares[j]);
    }
  }
  return best;
}

// Natural frequency squared of a pair: |s|^2 for a conjugate pair, s1 s2 for two real roots.
double wn_squared(std::complex<double> s1, std::complex<double> s2) {
  return std::abs((s1 * s2).real());
}

// Navion (Kp 1, Ki 2, tau 0.05 s) along Kd: the short-period pair reaches the real axis near
// Kd 0.385 and splits into the alpha root and the pitch-rate root; the pitch-rate root then
// meets the actuator root near Kd 0.411.
struct NavionKdSweep {
  Problem problem = load_problem(std::string(MORPHFQ_SOURCE_DIR) + "/problems/navion_nelson.yaml");
  OpenLoopResult open = open_loop_of(problem);
  ClosedLoopResult at(double Kd) const {
    Gains g;
    g.Kp = 1.0;
    g.Ki = 2.0;
    g.Kd = Kd;
    return evaluate_closed_loop(open, problem.controller, g, problem.requirements);
  }
};

TEST(ModeNaming, ShortPeriodStaysContinuousWhereRateFeedbackSplitsTheAlphaQPair) {
  // Kd 0.30 -> 0.405 in steps of 0.0005 through the split: at every point the named short
  // period is the candidate of the rule computed here from Eigen's eigenvectors, and its
  // wn, zeta and CAP change by at most 2 % (zeta: 0.02) from one point to the next (wn^2 = s1 s2
  // is smooth through the split although the roots are not).
  const NavionKdSweep sweep;
  ASSERT_TRUE(sweep.open.ok());
  const double n_alpha = sweep.open.n_alpha_g_per_rad;
  bool seen_pair = false, seen_split = false;
  double last_wn = 0.0, last_zeta = 0.0, last_cap = 0.0;
  for (int k = 0; k <= 210; ++k) {
    const double Kd = 0.30 + 0.0005 * k;
    const ClosedLoopResult cl = sweep.at(Kd);
    const ExpectedShortPeriod expected = expected_short_period(cl.system.A);
    ASSERT_TRUE(expected.found) << "Kd " << Kd;
    const double wn2 = wn_squared(expected.s1, expected.s2);
    const double wn = std::sqrt(wn2);
    const double zeta = -(expected.s1 + expected.s2).real() / (2.0 * wn);
    for (const ModeAnalysis& modes : {cl.modes, identify_modes(cl.system.A)}) {
      ASSERT_TRUE(modes.short_period.found) << "Kd " << Kd;
      EXPECT_NEAR(modes.short_period.wn_rad_s, wn, 1e-6 * wn) << "Kd " << Kd;
      EXPECT_NEAR(modes.short_period.zeta, zeta, 1e-6) << "Kd " << Kd;
    }
    EXPECT_NEAR(cl.qualities.cap.value, wn2 / n_alpha, 1e-6 * wn2 / n_alpha) << "Kd " << Kd;
    EXPECT_TRUE(cl.modes.phugoid.oscillatory) << "the theta-integrator pair, Kd " << Kd;
    (cl.modes.short_period.oscillatory ? seen_pair : seen_split) = true;
    if (k > 0) {
      EXPECT_LT(std::abs(wn - last_wn), 0.02 * last_wn) << "Kd " << Kd;
      EXPECT_LT(std::abs(zeta - last_zeta), 0.02) << "Kd " << Kd;
      EXPECT_LT(std::abs(wn2 / n_alpha - last_cap), 0.02 * last_cap) << "Kd " << Kd;
    }
    last_wn = wn;
    last_zeta = zeta;
    last_cap = wn2 / n_alpha;
  }
  EXPECT_TRUE(seen_pair);
  EXPECT_TRUE(seen_split);
}

TEST(ModeNaming, PitchRateRootMergingWithTheActuatorLeavesOnlyTheNewPair) {
  // Where the pitch-rate root of the split pair meets the actuator root (Navion, Kd between
  // 0.410 and 0.4125) no naming by pole pairs keeps CAP continuous: before the merger the
  // pair (alpha, q) carries the most alpha + q (the rule's short period, CAP s_alpha s_q /
  // (n/alpha) ~ 3.4); after it the one short-period candidate left is the new pair (zeta ~
  // 0.999, CAP |s|^2 / (n/alpha) ~ 8.8), continuous only with (q, actuator) before it. The
  // named short period jumps with the poles; numbers from Eigen's eigenvectors here.
  const NavionKdSweep sweep;
  ASSERT_TRUE(sweep.open.ok());
  const double n_alpha = sweep.open.n_alpha_g_per_rad;
  const ClosedLoopResult before = sweep.at(0.410), after = sweep.at(0.4125);
  const std::vector<RootShares> roots_before = every_root_shares(before.system.A);
  std::vector<RootShares> split;  // the three real roots faster than -1 1/s: alpha, q, actuator
  for (const RootShares& r : roots_before) {
    if (std::abs(r.root.imag()) == 0.0 && r.root.real() < -1.0) split.push_back(r);
  }
  ASSERT_EQ(split.size(), 3u);
  std::sort(split.begin(), split.end(),
            [](const RootShares& a, const RootShares& b) { return a.root.real() > b.root.real(); });
  const RootShares &alpha = split[0], &q = split[1], &actuator = split[2];
  EXPECT_NEAR(alpha.root.real(), -4.17, 0.01);
  EXPECT_NEAR(q.root.real(), -9.00, 0.01);
  EXPECT_NEAR(actuator.root.real(), -10.54, 0.01);
  EXPECT_GT(alpha.alpha_q + q.alpha_q, q.alpha_q + actuator.alpha_q);
  const ExpectedShortPeriod expected_before = expected_short_period(before.system.A);
  EXPECT_NEAR(wn_squared(expected_before.s1, expected_before.s2), (alpha.root * q.root).real(),
              1e-9);
  EXPECT_NEAR(before.qualities.cap.value, (alpha.root * q.root).real() / n_alpha, 1e-6);
  EXPECT_NEAR(before.qualities.cap.value, 3.43, 0.01);

  const ExpectedShortPeriod expected_after = expected_short_period(after.system.A);
  ASSERT_EQ(expected_after.candidates, 1);
  const double cap_after = wn_squared(expected_after.s1, expected_after.s2) / n_alpha;
  ASSERT_TRUE(after.modes.short_period.oscillatory);
  EXPECT_NEAR(after.modes.short_period.root1.real(), expected_after.s1.real(), 1e-6);
  EXPECT_NEAR(std::abs(after.modes.short_period.root1.imag()), std::abs(expected_after.s1.imag()),
              1e-6);
  EXPECT_GT(after.modes.short_period.zeta, 0.99);
  EXPECT_NEAR(after.qualities.cap.value, cap_after, 1e-6 * cap_after);
  EXPECT_NEAR(cap_after, 8.80, 0.01);
  // Continuity at the merger would need (q, actuator) before it: its CAP is within 10 % of the
  // new pair's, the named (alpha, q) less than half of it.
  const double cap_q_actuator = (q.root * actuator.root).real() / n_alpha;
  EXPECT_NEAR(cap_q_actuator, cap_after, 0.1 * cap_after);
  EXPECT_LT(before.qualities.cap.value, 0.5 * cap_after);
}

}  // namespace
}  // namespace morphfq
