// Equivalent systems of closed loops: the pilot's frequency response checked against the
// aircraft's own transfer functions closed by hand, the levels against the delay limits, and
// the default design's LOES re-fitted from its frequency response written to CSV.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <iterator>
#include <string>

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/analysis/equivalent_system.hpp"
#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/control/design.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/frequency_response_csv.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/model/longitudinal_equations.hpp"
#include "support/default_open_loop.hpp"
#include "support/run_cli.hpp"

namespace morphfq {
namespace {

using test::default_open_loop;

std::complex<double> from_bode(const FrequencyResponse& r, std::size_t k) {
  return std::polar(std::pow(10.0, r.gain_db[k] / 20.0), deg_to_rad(r.phase_deg[k]));
}

TEST(EquivalentSystem, PitchDamperPilotResponseIsTheAircraftsClosedByHand) {
  // Ideal actuator, de = Kq q + de_pilot: q/de_pilot = G_q / (1 - Kq G_q) and
  // nz/de_pilot = G_nz / (1 - Kq G_q), G from the aircraft's own outputs (q row 2, nz row 5).
  const OpenLoopResult& open = default_open_loop();
  ControllerSpec damper;
  damper.structure = ControllerStructure::pitch_damper;
  damper.actuator_time_constant_s = 0.0;
  Gains gains;
  gains.Kq = 0.3;
  const std::vector<double> w = log_spaced_frequencies(0.1, 10.0, 9);
  const PilotResponse r = closed_loop_pilot_response(open, damper, gains, w);
  EXPECT_STREQ(r.input, "elevator_command");
  const StateSpace aircraft = open.model.state_space();
  const FrequencyResponse gq = frequency_response(aircraft, 0, 2, w);
  const FrequencyResponse gnz = frequency_response(aircraft, 0, 5, w);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::complex<double> G = from_bode(gq, k), Gnz = from_bode(gnz, k);
    const std::complex<double> q = G / (1.0 - gains.Kq * G), nz = Gnz / (1.0 - gains.Kq * G);
    EXPECT_NEAR(std::abs(from_bode(r.q, k) - q), 0.0, 1e-9 * std::abs(q)) << w[k];
    EXPECT_NEAR(std::abs(from_bode(r.nz, k) - nz), 0.0, 1e-9 * std::abs(nz)) << w[k];
  }
}

TEST(EquivalentSystem, DelayLevelsFollowTheLimits) {
  LoesResult fit;
  fit.valid = true;
  fit.parameters.zeta = 0.7;
  fit.parameters.omega_rad_s = 3.0;
  fit.n_alpha_g_per_rad = 9.0;
  LoesOptions o;
  o.speed_m_s = 60.0;
  const RequirementsSpec requirements;
  const double delays[] = {0.05, 0.15, 0.22, 0.27};
  for (int i = 0; i < 4; ++i) {
    fit.parameters.delay_q_s = delays[i];
    const EquivalentSystemQualities q = assess_equivalent_system(fit, o, requirements);
    EXPECT_EQ(q.delay.level, i + 1) << delays[i];
    EXPECT_NEAR(q.delay.margin, (0.10 - delays[i]) / 0.10, 1e-7);
  }
  // CAP_e = 9/9 = 1 and zeta 0.7 are Level 1 in category B: the delay alone sets the level.
  fit.parameters.delay_q_s = 0.05;
  EquivalentSystemQualities q = assess_equivalent_system(fit, o, requirements);
  EXPECT_TRUE(q.level1());
  EXPECT_NEAR(q.cap.value, 1.0, 1e-12);
  fit.valid = false;
  fit.q.mismatch = 400.0;
  q = assess_equivalent_system(fit, o, requirements);
  EXPECT_FALSE(q.level1());
  EXPECT_EQ(q.limiting, "mismatch");
  EXPECT_NEAR(q.margin, (200.0 - 400.0) / 200.0, 1e-12);
}

// The default design's pilot response (q/theta_ref of its attitude PID), written to CSV and
// re-fitted, gives the parameters of the fit on the response itself: the CSV path loses
// nothing. (Its equivalent-system verdict is "not applicable", see below; the fit is the one
// `morphfq loes` makes of such data.)
TEST(EquivalentSystem, DefaultDesignRefittedFromItsCsvGivesTheSameParameters) {
  const Problem problem = default_problem();
  const AircraftModel model = AircraftModel::from_problem(problem);
  const DesignOptions options = design_options_from_problem(problem);
  const DesignResult design =
      design_controller(model, make_operating_point(problem.flight_condition), options);
  ASSERT_TRUE(design.open_loop.ok());
  LoesOptions o;
  o.speed_m_s = design.open_loop.point.speed_m_s;
  const PilotResponse hos = closed_loop_pilot_response(design.open_loop, options.controller,
                                                       design.design.gains, loes_frequencies(o));
  EXPECT_STREQ(hos.input, "theta_ref");
  const LoesResult fit = fit_loes(hos.q, nullptr, o);
  const std::string path = test::make_temp_dir("loes-design") + "/hos.csv";
  std::ofstream(path) << frequency_response_csv(hos.q);
  const LoesResult refit = fit_loes(read_frequency_response_csv(path), nullptr, o);
  const LoesParameters &a = fit.parameters, &b = refit.parameters;
  EXPECT_NEAR(b.K_theta, a.K_theta, 1e-6 * std::abs(a.K_theta));
  EXPECT_NEAR(b.inv_T_theta2_1_s, a.inv_T_theta2_1_s, 1e-6 * a.inv_T_theta2_1_s);
  EXPECT_NEAR(b.zeta, a.zeta, 1e-6);
  EXPECT_NEAR(b.omega_rad_s, a.omega_rad_s, 1e-6 * a.omega_rad_s);
  EXPECT_NEAR(b.delay_q_s, a.delay_q_s, 1e-6);
  EXPECT_NEAR(refit.mismatch, fit.mismatch, 1e-6 * (1.0 + fit.mismatch));
}

// The shipped pitch-damper problem with the LOES requirement: its design's equivalent system,
// re-fitted from its q response written to CSV, gives the same parameters.
TEST(EquivalentSystem, PitchDamperDesignRefittedFromItsCsvGivesTheSameParameters) {
  const Problem problem =
      load_problem(std::string(MORPHFQ_SOURCE_DIR) + "/problems/morphing_pitch_damper_loes.yaml");
  const AircraftModel model = AircraftModel::from_problem(problem);
  DesignOptions options = design_options_from_problem(problem);
  options.max_evaluations = 300;
  const DesignResult design =
      design_controller(model, make_operating_point(problem.flight_condition), options);
  ASSERT_TRUE(design.open_loop.ok());
  const LoesOptions o = equivalent_system_options(problem.requirements);
  const EquivalentSystemResult es = closed_loop_equivalent_system(
      design.open_loop, options.controller, design.design.gains, options.requirements, o);
  ASSERT_TRUE(es.applicable);
  EXPECT_STREQ(es.input, "elevator_command");
  EXPECT_TRUE(es.fit.valid) << es.fit.mismatch;
  const std::string path = test::make_temp_dir("loes-damper") + "/hos.csv";
  std::ofstream(path) << frequency_response_csv(es.fit.q.hos);
  LoesOptions refit_options = o;
  refit_options.speed_m_s = design.open_loop.point.speed_m_s;
  const LoesResult refit = fit_loes(read_frequency_response_csv(path), nullptr, refit_options);
  const LoesParameters &a = es.fit.parameters, &b = refit.parameters;
  EXPECT_NEAR(b.K_theta, a.K_theta, 1e-6 * std::abs(a.K_theta));
  EXPECT_NEAR(b.inv_T_theta2_1_s, a.inv_T_theta2_1_s, 1e-6 * a.inv_T_theta2_1_s);
  EXPECT_NEAR(b.zeta, a.zeta, 1e-6);
  EXPECT_NEAR(b.omega_rad_s, a.omega_rad_s, 1e-6 * a.omega_rad_s);
  EXPECT_NEAR(b.delay_q_s, a.delay_q_s, 1e-6);
}

// Why an attitude command is "not applicable", on a constructed response of known parameters:
// the ideal attitude command theta/theta_ref = 9/(s^2 + 4.2 s + 9) (zeta 0.7, omega 3 rad/s)
// gives q/theta_ref = 9 s/(s^2 + 4.2 s + 9). The LOES form matches it only as 1/T_theta2 -> 0:
// the fit puts 1/T_theta2 on its lower bound 1e-3 1/s with K_theta 9, zeta 0.7, omega 3 and a
// small mismatch, so (n/alpha)_e = V/(g T_theta2) = 60/9.80665 x 1e-3 and CAP_e = 9/(n/alpha)_e
// = 1471 are artefacts of the bound, not the aircraft's: a small M does not make it valid.
TEST(EquivalentSystem, AttitudeCommandFitsTheLoesOnlyWithItsZeroOnTheBound) {
  LoesOptions o;
  o.speed_m_s = 60.0;
  const TransferFunction attitude_command{{9.0, 0.0}, {1.0, 4.2, 9.0}, 0.0};
  const LoesResult r =
      fit_loes(frequency_response(attitude_command, loes_frequencies(o)), nullptr, o);
  EXPECT_NEAR(r.parameters.inv_T_theta2_1_s, 1e-3, 1e-9);
  EXPECT_NEAR(r.parameters.K_theta, 9.0, 0.05);
  EXPECT_NEAR(r.parameters.zeta, 0.7, 0.01);
  EXPECT_NEAR(r.parameters.omega_rad_s, 3.0, 0.02);
  EXPECT_LT(r.mismatch, 1.0);
  EXPECT_NEAR(r.cap, 9.0 / (60.0 / 9.80665 * 1e-3), 0.02 * 1471.0);
}

// The default design's closed loop is an attitude command: the integrator holds
// theta/theta_ref = 1 at s -> 0 (checked at 1e-5 rad/s on the closed loop's own theta output by
// a complex LU solve, a second method beside the Hessenberg pilot response), q/theta_ref =
// j w theta/theta_ref there. Its equivalent system is reported "not applicable" with the reason.
TEST(EquivalentSystem, AttitudePidIsAnAttitudeCommandAndNotApplicable) {
  const Problem problem = default_problem();
  const AircraftModel model = AircraftModel::from_problem(problem);
  const DesignOptions options = design_options_from_problem(problem);
  const DesignResult design =
      design_controller(model, make_operating_point(problem.flight_condition), options);
  ASSERT_TRUE(design.open_loop.ok());
  ASSERT_GT(design.design.gains.Ki, 0.0);
  const StateSpace loop =
      closed_loop_system(design.open_loop.model, options.controller, design.design.gains);
  const std::vector<double> w = {1e-5, 2e-5};
  const FrequencyResponse theta = frequency_response(loop, 0, kTheta, w);
  EXPECT_NEAR(theta.gain_db[0], 0.0, 1e-3);
  EXPECT_NEAR(theta.phase_deg[0], 0.0, 0.1);
  const PilotResponse hos =
      closed_loop_pilot_response(design.open_loop, options.controller, design.design.gains, w);
  EXPECT_NEAR(hos.q.gain_db[0], 20.0 * std::log10(1e-5), 1e-3);                    // |j w| x 1
  EXPECT_NEAR(hos.q.gain_db[1] - hos.q.gain_db[0], 20.0 * std::log10(2.0), 1e-3);  // +20 dB/dec
  EXPECT_NEAR(hos.q.phase_deg[0], 90.0, 0.1);

  const EquivalentSystemResult es = closed_loop_equivalent_system(
      design.open_loop, options.controller, design.design.gains, options.requirements, {});
  EXPECT_FALSE(es.applicable);
  EXPECT_STREQ(es.input, "theta_ref");
  EXPECT_NE(es.reason.find("attitude command"), std::string::npos) << es.reason;
  EXPECT_NE(es.reason.find("requirements.bandwidth"), std::string::npos) << es.reason;
  EXPECT_EQ(es.reason, equivalent_system_not_applicable(options.controller));
  ControllerSpec damper = options.controller;
  damper.structure = ControllerStructure::pitch_damper;
  EXPECT_TRUE(equivalent_system_not_applicable(damper).empty());
}

// requirements.equivalent_system with the attitude PID is refused where it enters: the problem
// file (InputError naming the key and the reason) and the design options.
TEST(EquivalentSystem, RequiringItOfAnAttitudeCommandIsAnInputError) {
  std::ifstream in(std::string(MORPHFQ_SOURCE_DIR) + "/problems/morphing_navion.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "requirements:\n";
  text.replace(text.find(key), key.size(), key + "  equivalent_system: true\n");
  try {
    parse_problem(text, "navion.yaml", std::string(MORPHFQ_SOURCE_DIR) + "/problems");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("requirements"), std::string::npos) << what;
    EXPECT_NE(what.find("equivalent_system: true"), std::string::npos) << what;
    EXPECT_NE(what.find("attitude command"), std::string::npos) << what;
  }
  const Problem problem = default_problem();
  DesignOptions options = design_options_from_problem(problem);
  options.requirements.equivalent_system = true;
  EXPECT_THROW(design_controller(AircraftModel::from_problem(problem),
                                 make_operating_point(problem.flight_condition), options),
               InputError);
}

// requirements.equivalent_system_band_rad_s: read into the requirements, an empty or
// non-positive band refused naming the key.
TEST(EquivalentSystem, BandKeyIsReadAndValidated) {
  std::ifstream in(std::string(MORPHFQ_SOURCE_DIR) + "/problems/morphing_pitch_damper_loes.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string dir = std::string(MORPHFQ_SOURCE_DIR) + "/problems";
  const Problem problem = parse_problem(text, "damper.yaml", dir);
  EXPECT_EQ(equivalent_system_options(problem.requirements).band_lower_rad_s, 1.0);
  EXPECT_EQ(equivalent_system_options(problem.requirements).band_upper_rad_s, 10.0);
  const std::string key = "equivalent_system_band_rad_s: [1.0, 10.0]";
  for (const std::string bad : {"[10.0, 1.0]", "[0.0, 10.0]", "[2.0, 2.0]", "[1.0]"}) {
    std::string changed = text;
    changed.replace(changed.find(key), key.size(), "equivalent_system_band_rad_s: " + bad);
    try {
      parse_problem(changed, "damper.yaml", dir);
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("equivalent_system_band_rad_s"), std::string::npos)
          << bad << ": " << e.what();
    }
  }
}

TEST(EquivalentSystem, RequiredEquivalentSystemEntersTheCandidatesMargin) {
  Problem problem = default_problem();
  problem.controller.structure = ControllerStructure::pitch_damper;
  problem.requirements.equivalent_system_band_lower_rad_s = 1.0;
  const AircraftModel model = AircraftModel::from_problem(problem);
  const OperatingPoint point = make_operating_point(problem.flight_condition);
  Gains gains;
  gains.Kq = 0.2;
  const CandidateEvaluation without = evaluate_candidate(model, problem, point, gains);
  EXPECT_EQ(without.equivalent_system_margin, 10.0);
  problem.requirements.equivalent_system = true;
  const CandidateEvaluation with = evaluate_candidate(model, problem, point, gains);
  ASSERT_TRUE(with.stable);
  // The candidate's LOES is the closed loop's, fitted on its own on the requirement's band.
  const OpenLoopResult open = evaluate_open_loop(model, point, problem.requirements);
  const EquivalentSystemResult es =
      closed_loop_equivalent_system(open, problem.controller, gains, problem.requirements,
                                    equivalent_system_options(problem.requirements));
  ASSERT_TRUE(es.applicable);
  EXPECT_EQ(es.fit.q.hos.omega_rad_s.front(), 1.0);
  EXPECT_NEAR(with.equivalent_system_margin, std::clamp(es.qualities.margin, -10.0, 10.0), 1e-6);
  EXPECT_NEAR(with.quality_margin, std::min(without.quality_margin, with.equivalent_system_margin),
              1e-12);
  EXPECT_EQ(with.level1, without.level1 && es.qualities.level1());
}

}  // namespace
}  // namespace morphfq
