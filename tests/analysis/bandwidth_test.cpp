// Pitch-attitude bandwidth and phase delay against figures computed independently.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "morphfq/analysis/bandwidth.hpp"
#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/io/problem.hpp"

namespace morphfq {
namespace {

using Complex = std::complex<double>;

// theta/Fs = 2 (s + 1.5) / (s (s^2 + 4.2 s + 9)), optionally with e^(-delay s).
Complex reference_response(double w, double delay_s) {
  const Complex s(0.0, w);
  return 2.0 * (s + 1.5) * std::exp(-delay_s * s) / (s * (s * s + 4.2 * s + 9.0));
}

TEST(Bandwidth, ReferenceCaseWithDelayMatchesIndependentScript) {
  // Issue 16: omega_BW,phase 3.049, omega_BW,gain 3.762, omega_180 5.549 rad/s,
  // tau_p 0.0772 s (not the 0.1 s delay).
  const BandwidthResult r = pitch_bandwidth([](double w) { return reference_response(w, 0.1); });
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.omega_bw_phase_rad_s, 3.049, 0.001);
  EXPECT_NEAR(r.omega_bw_gain_rad_s, 3.762, 0.001);
  EXPECT_NEAR(r.omega_180_rad_s, 5.549, 0.001);
  EXPECT_NEAR(r.tau_p_s, 0.0772, 0.0001);
  EXPECT_NEAR(r.omega_bw_rad_s, 3.049, 0.001);  // the lesser
}

TEST(Bandwidth, PhaseCrossingsSatisfyTheirDefinition) {
  // A second check of the same case: the phase at the found frequencies is the definition's
  // (principal values: -135 deg, and -180 deg at omega_180), and the gain at omega_BW,gain
  // is 6 dB above the gain at omega_180.
  const BandwidthResult r = pitch_bandwidth([](double w) { return reference_response(w, 0.1); });
  const double to_deg = 180.0 / 3.141592653589793;
  EXPECT_NEAR(std::arg(reference_response(r.omega_bw_phase_rad_s, 0.1)) * to_deg, -135.0, 1e-6);
  EXPECT_NEAR(std::abs(std::arg(reference_response(r.omega_180_rad_s, 0.1))) * to_deg, 180.0, 1e-6);
  const double gain = [&](double w) {
    return 20.0 * std::log10(std::abs(reference_response(w, 0.1)));
  }(r.omega_bw_gain_rad_s);
  const double gain180 = 20.0 * std::log10(std::abs(reference_response(r.omega_180_rad_s, 0.1)));
  EXPECT_NEAR(gain - gain180, 6.0, 1e-6);
}

TEST(Bandwidth, ModalFormOfAStateSpaceAgreesWithTheClosedForm) {
  // The same transfer function without delay as a state space (controllable canonical form,
  // s (s^2 + 4.2 s + 9) = s^3 + 4.2 s^2 + 9 s): the modal route must give the closed form's
  // figures.
  CommandPath path;
  path.A = Eigen::MatrixXd::Zero(3, 3);
  path.A << 0, 1, 0, 0, 0, 1, 0, -9, -4.2;
  path.b = Eigen::Vector3d(0, 0, 1);
  path.c_theta = Eigen::RowVector3d(3.0, 2.0, 0.0);  // 2 s + 3
  path.c_q = Eigen::RowVector3d(0.0, 3.0, 2.0);
  path.states = {"x1", "x2", "x3"};
  // A slightly offset integrator so the modal form has distinct, non-zero poles.
  path.A(0, 0) = -1e-6;
  const BandwidthResult modal = pitch_bandwidth(path, FlightCategory::A);
  const BandwidthResult closed = pitch_bandwidth([](double w) {
    const Complex s(0.0, w);
    // x1 = x2 / (s + 1e-6), x2 = u / (s^2 + 4.2 s + 9): theta = 3 x1 + 2 x2.
    return (2.0 * s + 3.0 + 2e-6) / ((s + 1e-6) * (s * s + 4.2 * s + 9.0));
  });
  ASSERT_TRUE(modal.found && closed.found);
  EXPECT_NEAR(modal.omega_bw_phase_rad_s, closed.omega_bw_phase_rad_s, 1e-9);
  // Without delay and with relative degree 2 the phase never reaches -180 deg.
  EXPECT_TRUE(std::isnan(modal.omega_180_rad_s));
  EXPECT_TRUE(std::isnan(modal.tau_p_s));
}

// The bandwidth is judged from the pilot's (or autopilot's) command to attitude, command
// shaping included (MIL-HDBK-1797): with c = 0 the prefilter only shapes the command, so
// theta/theta_ref(Tf) = theta/theta_ref(Tf = 0) / (Tf s + 1), a second computation of the
// same response. Its lag lowers omega_BW and raises tau_p.
TEST(Bandwidth, CommandPrefilterIsPartOfTheJudgedPathAndItsLagCountsInTheDelay) {
  const Problem problem = default_problem();
  const AircraftModel model = AircraftModel::from_problem(problem);
  const OpenLoopResult open = evaluate_open_loop(
      model, make_operating_point(problem.flight_condition), problem.requirements);
  ASSERT_TRUE(open.ok());
  ControllerSpec controller;
  Gains g;
  g.Kp = 1.634;
  g.Ki = 12.0;
  g.Kd = 0.356;
  g.b = 0.66;
  const CommandPath direct = command_path(open.model, controller, g);
  const double Tf = 1.6;
  g.Tf_s = Tf;
  const CommandPath filtered = command_path(open.model, controller, g);
  EXPECT_FALSE(direct.through_prefilter);
  EXPECT_TRUE(filtered.through_prefilter);
  const ComplexResponse loop = theta_response(direct);
  const BandwidthResult product =
      pitch_bandwidth([&](double w) { return loop(w) / Complex(1.0, w * Tf); });
  const BandwidthResult judged = pitch_bandwidth(filtered, FlightCategory::B);
  ASSERT_TRUE(product.found && judged.found);
  EXPECT_NEAR(judged.omega_bw_rad_s, product.omega_bw_rad_s, 1e-6 * product.omega_bw_rad_s);
  EXPECT_NEAR(judged.omega_180_rad_s, product.omega_180_rad_s, 1e-6 * product.omega_180_rad_s);
  EXPECT_NEAR(judged.tau_p_s, product.tau_p_s, 1e-6);
  const BandwidthResult unfiltered = pitch_bandwidth(direct, FlightCategory::B);
  EXPECT_LT(judged.omega_bw_rad_s, unfiltered.omega_bw_rad_s);
  EXPECT_GT(judged.tau_p_s, unfiltered.tau_p_s);
}

TEST(Bandwidth, LevelsFollowTheCategoryTable) {
  BandwidthResult r;
  r.found = true;
  r.omega_bw_rad_s = 5.0;
  r.tau_p_s = 0.10;
  assess_bandwidth(r, FlightCategory::A);  // Level 1 needs 6.5 rad/s: Level 2
  EXPECT_EQ(r.level, 2);
  EXPECT_NEAR(r.margin, (5.0 - 6.5) / 6.5, 1e-12);
  assess_bandwidth(r, FlightCategory::C);  // 2.5 rad/s, 0.12 s: Level 1
  EXPECT_EQ(r.level, 1);
  EXPECT_NEAR(r.margin, std::min((5.0 - 2.5) / 2.5, (0.12 - 0.10) / 0.12), 1e-12);
  r.tau_p_s = 0.25;  // beyond both delay boundaries
  assess_bandwidth(r, FlightCategory::C);
  EXPECT_EQ(r.level, 3);
}

TEST(Bandwidth, RejectsABadFrequencyRange) {
  BandwidthOptions o;
  o.min_frequency_rad_s = 10.0;
  o.max_frequency_rad_s = 1.0;
  EXPECT_THROW(pitch_bandwidth([](double) { return Complex(1.0); }, o), std::invalid_argument);
}

}  // namespace
}  // namespace morphfq
