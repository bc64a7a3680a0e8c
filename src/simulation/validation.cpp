#include "morphfq/simulation/validation.hpp"
#include "morphfq/io/problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/analysis/modes.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/model/longitudinal_equations.hpp"
#include "morphfq/simulation/discretize.hpp"
#include "morphfq/simulation/sampled_loop.hpp"

namespace morphfq {

namespace {

double relative_error(double estimate, double reference) {
  return std::abs(estimate - reference) / std::max(std::abs(reference), 1e-12);
}

// Three significant digits; below 0.005 % (rounding noise of an unchanged figure) "0%".
std::string percent(double fraction) {
  std::ostringstream s;
  s.precision(3);
  s << (std::abs(100.0 * fraction) < 5e-3 ? 0.0 : 100.0 * fraction) << "%";
  return s.str();
}

ModeValidation validate_mode(const DampingFit& fit, const Mode& eig, double tolerance,
                             const char* name) {
  ModeValidation v;
  v.tolerance = tolerance;
  v.oscillatory = eig.oscillatory;
  v.zeta_eig = eig.zeta;
  v.wn_eig = eig.wn_rad_s;
  if (!eig.found) {
    v.note = std::string("the eigen-analysis found no ") + name;
    return v;
  }
  const Mode sim = fitted_mode(fit, eig);
  if (!sim.found) {
    v.note = std::string("the fitted response has no ") +
             (eig.oscillatory ? "oscillatory pair" : "pair of real poles") + " for the " + name;
    return v;
  }
  v.found = true;
  v.zeta_sim = sim.zeta;
  v.wn_sim = sim.wn_rad_s;
  v.zeta_error = relative_error(sim.zeta, eig.zeta);
  v.wn_error = relative_error(sim.wn_rad_s, eig.wn_rad_s);
  v.passed = v.zeta_error <= tolerance && v.wn_error <= tolerance;
  if (eig.single_root) {
    v.note = "not oscillatory: one real root, compared as wn = |s|";
  } else if (!eig.oscillatory) {
    v.note =
        "not oscillatory: two real roots, compared as wn = sqrt(s1 s2), "
        "zeta = -(s1 + s2)/(2 wn)";
  }
  return v;
}

SampledModeComparison compare_mode(const Mode& continuous, const Mode& sampled, double tolerance) {
  SampledModeComparison c;
  c.found = continuous.found && sampled.found;
  c.zeta_continuous = continuous.zeta;
  c.wn_continuous = continuous.wn_rad_s;
  c.zeta_sampled = sampled.zeta;
  c.wn_sampled = sampled.wn_rad_s;
  if (!c.found) return c;
  // The same change, against the same tolerance, as the design's sampled_loop_margin.
  c.zeta_change = sampled_relative_change(sampled.zeta, continuous.zeta);
  c.wn_change = sampled_relative_change(sampled.wn_rad_s, continuous.wn_rad_s);
  c.passed = std::abs(c.zeta_change) <= tolerance && std::abs(c.wn_change) <= tolerance;
  return c;
}

/// max_t |a - b| / max_t |b| over the common length.
double relative_deviation(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  double deviation = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    deviation = std::max(deviation, std::abs(a[i] - b[i]));
    peak = std::max(peak, std::abs(b[i]));
  }
  return peak > 0.0 ? deviation / peak : deviation;
}

}  // namespace

SampledLoopComparison compare_sampled_loop(const SimulationSetup& setup, double sample_time_s,
                                           double tolerance) {
  SampledLoopComparison c;
  c.sample_time_s = sample_time_s;
  c.tolerance = tolerance;
  const Eigen::MatrixXd sampled = sampled_closed_loop_transition(setup, sample_time_s);
  const StateSpace continuous = closed_loop_system(setup.aircraft, setup.controller, setup.gains);
  const ModeAnalysis continuous_modes = identify_modes(continuous.A);
  const SampledLoopModes sampled_modes =
      sampled_loop_modes(sampled, sample_time_s, continuous_modes);
  c.discrete_poles = sampled_modes.discrete_poles;
  c.equivalent_poles = sampled_modes.equivalent_poles;
  c.spectral_radius = sampled_modes.spectral_radius;
  c.stable = sampled_modes.stable;
  c.has_continuous_equivalent = sampled_modes.has_continuous_equivalent;
  std::ostringstream message;
  message << std::setprecision(3);  // what a reader compares with a tolerance
  message << "sampled loop at T = " << sample_time_s << " s: ";
  if (!c.has_continuous_equivalent) {
    message << "a discrete pole lies on the negative real axis (spectral radius "
            << c.spectral_radius << "): the loop has no continuous equivalent, the sample time "
            << "is far too long for the design";
    c.message = message.str();
    return c;
  }
  c.phugoid = compare_mode(continuous_modes.phugoid, sampled_modes.modes.phugoid, tolerance);
  c.short_period =
      compare_mode(continuous_modes.short_period, sampled_modes.modes.short_period, tolerance);
  c.passed = c.stable && c.phugoid.passed && c.short_period.passed;
  // An integrator without gain is a pole at z = 1 whatever the aircraft does: name it.
  const Gains& g = setup.gains;
  const bool pid = setup.controller.structure == ControllerStructure::pitch_attitude_pid;
  const bool idle_integrator =
      (pid && g.Ki == 0.0) || (setup.controller.auto_throttle && g.Ki_V == 0.0);
  if (!c.stable && idle_integrator && c.spectral_radius < 1.0 + 1e-9) {
    message << "not asymptotically stable: a pole at z = 1, the integrator without gain ("
            << (pid && g.Ki == 0.0 ? "Ki" : "Ki_V") << " = 0), not an unstable aircraft; ";
  } else if (!c.stable) {
    message << "UNSTABLE (spectral radius " << c.spectral_radius << "); ";
  }
  message << "zeta_sp " << c.short_period.zeta_continuous << " -> " << c.short_period.zeta_sampled
          << " (" << percent(c.short_period.zeta_change) << "), wn_sp "
          << c.short_period.wn_continuous << " -> " << c.short_period.wn_sampled << " rad/s ("
          << percent(c.short_period.wn_change) << "); zeta_ph " << c.phugoid.zeta_continuous
          << " -> " << c.phugoid.zeta_sampled << " (" << percent(c.phugoid.zeta_change) << ")";
  const bool modes_kept = c.phugoid.passed && c.short_period.passed;
  message << (modes_kept ? "; modes within " : "; DEGRADED beyond ") << percent(tolerance)
          << " of the continuous design";
  c.message = message.str();
  return c;
}

namespace {

// The tracking figures of a simulated step against the requirement.
TrackingCheck check_tracking(const SimulationResult& sim, double step_rad,
                             const StepInfoOptions& step,
                             const CommandResponseRequirement& requirement, const char* what) {
  TrackingCheck c;
  c.step_rad = step_rad;
  StepInfoOptions info_options = step;
  info_options.final_value = step_rad;
  info_options.settling_time_threshold = 0.01 * requirement.settling_band_pct;
  c.theta = step_info(sim.history.t, sim.history.theta, info_options);
  c.steady_state_error_pct =
      100.0 * std::abs(sim.history.theta.back() - step_rad) / std::abs(step_rad);
  c.reaches_command = sim.summary.ok() && !std::isnan(c.theta.rise_time_s) && c.theta.settled;
  std::ostringstream message;
  message << std::setprecision(3) << what << " " << rad_to_deg(step_rad) << " deg step: ";
  if (!c.reaches_command) {
    message << "theta never reaches the command (" << percent(0.01 * c.steady_state_error_pct)
            << " off at the end)";
    c.message = message.str();
    return c;
  }
  std::vector<std::string> failed;
  const auto check = [&](const char* name, const std::optional<double>& limit, double value,
                         const char* unit) {
    if (limit && !(value <= *limit)) {
      std::ostringstream f;
      f.precision(3);
      f << name << " " << value << " " << unit << " > " << *limit << " " << unit;
      failed.push_back(f.str());
    }
  };
  check("settling_time", requirement.settling_time_s, c.theta.settling_time_s, "s");
  check("overshoot", requirement.overshoot_pct, c.theta.overshoot_pct, "%");
  check("rise_time", requirement.rise_time_s, c.theta.rise_time_s, "s");
  check("steady_state_error", requirement.steady_state_error_pct, c.steady_state_error_pct, "%");
  c.passed = failed.empty();
  if (c.passed) {
    message << "meets the tracking requirements";
  } else {
    message << "misses";
    for (const std::string& f : failed) message << " " << f << ";";
  }
  c.message = message.str();
  return c;
}

}  // namespace

StepResponseValidation pitch_step_response(const SimulationSetup& setup,
                                           const SimulationOptions& options,
                                           const StepInfoOptions& step,
                                           const CommandResponseRequirement& requirement,
                                           double nonlinear_step_rad) {
  StepResponseValidation r;
  r.step_rad = options.spec.pitch_step_rad;
  if (setup.controller.structure != ControllerStructure::pitch_attitude_pid) {
    r.note = "the " + to_string(setup.controller.structure) + " has no theta_ref to step";
    return r;
  }
  if (options.spec.pitch_step_rad == 0.0) {
    r.note = "pitch_step_rad is zero";
    return r;
  }
  SimulationOptions o = options;
  o.spec.scenario = Scenario::pitch_step;
  o.event_time_s = 0.0;
  const SimulationResult sim = simulate_linear(setup, o);
  StepInfoOptions info_options = step;
  if (!info_options.final_value) info_options.final_value = r.step_rad;
  r.available = true;
  r.theta = step_info(sim.history.t, sim.history.theta, info_options);
  r.peak_elevator_rad = sim.summary.peak_elevator_rad;
  r.peak_abs_elevator_rad = sim.summary.peak_abs_elevator_rad;
  r.peak_elevator_rate_rad_s = sim.summary.peak_elevator_rate_rad_s;
  r.elevator_at_limit_fraction = sim.summary.elevator_at_limit_fraction;
  r.elevator_rate_limited_fraction = sim.summary.elevator_rate_limited_fraction;
  r.throttle_saturated_fraction = sim.summary.throttle_saturated_fraction;
  r.linear = check_tracking(sim, r.step_rad, step, requirement, "linear sampled loop,");
  r.linear_validity = check_linear_validity(sim);
  SimulationOptions small = o;
  small.spec.pitch_step_rad = nonlinear_step_rad;
  r.nonlinear = check_tracking(simulate_nonlinear(setup, small), nonlinear_step_rad, step,
                               requirement, "nonlinear loop,");
  r.passed = r.linear.passed && r.nonlinear.passed;
  r.note = "linear sampled loop with limits; " + sim.summary.message;
  return r;
}

NonlinearValidation compare_nonlinear(const SimulationSetup& setup,
                                      const SimulationOptions& options, double perturbation_rad,
                                      const std::vector<double>& sweep_rad, double tolerance) {
  NonlinearValidation v;
  v.perturbation_rad = perturbation_rad;
  v.tolerance = tolerance;
  auto run_case = [&](double alpha) {
    SimulationOptions o = options;
    o.spec.scenario = Scenario::alpha_disturbance;
    o.spec.alpha_disturbance_rad = alpha;
    const SimulationResult lin = simulate_linear(setup, o);
    const SimulationResult nl = simulate_nonlinear(setup, o);
    PerturbationCase c;
    c.alpha_perturbation_rad = alpha;
    c.max_deviation = relative_deviation(nl.history.theta, lin.history.theta);
    c.max_deviation_alpha = relative_deviation(nl.history.alpha, lin.history.alpha);
    c.elevator_at_limit_fraction = nl.summary.elevator_at_limit_fraction;
    c.elevator_rate_limited_fraction = nl.summary.elevator_rate_limited_fraction;
    c.saturated = nl.summary.elevator_at_limit_fraction > 0.0 ||
                  nl.summary.elevator_command_saturated_fraction > 0.0;
    c.diverged = !nl.summary.ok();
    c.agrees = !c.diverged && c.max_deviation <= tolerance;
    c.max_abs_alpha_rad = nl.summary.max_abs_alpha_rad;
    c.status = to_string(nl.summary.status) + ": " + nl.summary.message;
    return c;
  };
  const PerturbationCase small = run_case(perturbation_rad);
  v.max_deviation = small.max_deviation;
  v.max_deviation_alpha = small.max_deviation_alpha;
  v.passed = small.agrees;
  bool holding = true;
  for (double alpha : sweep_rad) {
    PerturbationCase c = alpha == perturbation_rad ? small : run_case(alpha);
    if (holding && c.agrees) {
      v.agrees_up_to_rad = alpha;
    } else {
      holding = false;
    }
    v.sweep.push_back(std::move(c));
  }
  std::ostringstream message;
  message << std::setprecision(3);  // what a reader compares with a tolerance
  message << "alpha perturbation " << rad_to_deg(perturbation_rad)
          << " deg: max |dtheta_nl - dtheta_lin| = " << percent(small.max_deviation)
          << " of the peak linear response (tolerance " << percent(tolerance) << ")"
          << (small.diverged ? ", nonlinear run " + small.status : "");
  for (const PerturbationCase& c : v.sweep) {
    if (c.agrees) continue;
    message << "; the linear verdict stops holding at " << rad_to_deg(c.alpha_perturbation_rad)
            << " deg (" << (c.diverged ? c.status : "deviation " + percent(c.max_deviation))
            << (c.saturated ? ", elevator saturated " + percent(c.elevator_at_limit_fraction) +
                                  " of the time"
                            : "")
            << ")";
    break;
  }
  v.message = message.str();
  return v;
}

ValidationOptions validation_options(const Problem& problem) {
  ValidationOptions o;
  o.simulation = simulation_options(problem);
  o.nonlinear_perturbation_rad = deg_to_rad(1.0);
  o.command_response = problem.requirements.command_response;
  // The design's sampled-loop requirement and this check judge one tolerance.
  if (problem.requirements.sampled_loop_tolerance) {
    o.tolerances.sampled_relative = *problem.requirements.sampled_loop_tolerance;
  }
  return o;
}

ValidationResult validate_design(const OpenLoopResult& open, const ControllerSpec& controller,
                                 const Gains& gains, const ValidationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  validate(options.simulation);
  const SimulationSetup setup = make_simulation_setup(open, controller, gains);
  ValidationResult r;
  r.tolerances = options.tolerances;

  // Modes from the continuous closed loop's free response to the alpha perturbation,
  // simulated by exact ZOH at the controller's sample time.
  const StateSpace closed = closed_loop_system(setup.aircraft, controller, gains);
  const ModeAnalysis eig = identify_modes(closed.A);
  const double T = options.simulation.spec.sample_time_s;
  const int steps = static_cast<int>(std::floor(options.simulation.spec.duration_s / T + 1e-9));
  const DiscreteStateSpace sampled = c2d(closed, T);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(closed.A.rows());
  x0[kAlpha] = options.nonlinear_perturbation_rad;
  const Eigen::MatrixXd states =
      discrete_state_response(sampled, x0, Eigen::MatrixXd::Zero(sampled.B.cols(), steps));
  Eigen::MatrixXd channels = states.topRows(4).transpose();
  channels.col(kV) /= setup.point.speed_m_s;
  DampingEstimateOptions fit_options;
  if (options.fit_from_eigenvalues) {
    fit_options.initial_poles.assign(eig.eigenvalues.data(),
                                     eig.eigenvalues.data() + eig.eigenvalues.size());
  } else {
    fit_options.pencil_order = static_cast<int>(closed.A.rows());
  }
  r.fit = fit_damped_modes(channels, T, fit_options);
  r.phugoid = validate_mode(r.fit, eig.phugoid, options.tolerances.mode_relative, "phugoid");
  r.short_period =
      validate_mode(r.fit, eig.short_period, options.tolerances.mode_relative, "short period");

  r.sampled_loop = compare_sampled_loop(setup, T, options.tolerances.sampled_relative);
  r.nonlinear =
      compare_nonlinear(setup, options.simulation, options.nonlinear_perturbation_rad,
                        options.sweep_perturbations_rad, options.tolerances.nonlinear_relative);
  r.step_response = pitch_step_response(setup, options.simulation, options.step,
                                        options.command_response, options.nonlinear_step_rad);

  r.passed = r.phugoid.passed && r.short_period.passed && r.nonlinear.passed &&
             r.sampled_loop.passed && r.step_response.passed;
  std::ostringstream message;
  message << std::setprecision(3);  // what a reader compares with a tolerance
  message << (r.passed ? "validation passed" : "validation FAILED") << ": zeta_sp "
          << r.short_period.zeta_sim << " (sim) vs " << r.short_period.zeta_eig
          << " (eig), zeta_ph " << r.phugoid.zeta_sim << " vs " << r.phugoid.zeta_eig
          << " (tolerance " << percent(r.tolerances.mode_relative) << "); "
          << r.sampled_loop.message << "; " << r.nonlinear.message;
  if (r.step_response.available) {
    message << "; " << r.step_response.linear.message << "; " << r.step_response.nonlinear.message;
  }
  r.message = message.str();
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace morphfq
