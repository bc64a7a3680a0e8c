#include "morphfq/report/design_report.hpp"

#include <array>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "core/json_number.hpp"
#include "morphfq/control/gains_at_bounds.hpp"
#include "morphfq/core/eigen_decomposition.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/report/json_report.hpp"
#include "morphfq/report/simulation_report.hpp"

namespace morphfq {

using nlohmann::json;

namespace {

using detail::number;  // non-finite as null

json modes_with_levels(const ModeAnalysis& modes, const FlyingQualities& q) {
  json phugoid = mode_json(modes.phugoid);
  phugoid["level"] = q.phugoid_damping.level;
  phugoid["margin"] = number(q.phugoid_damping.margin);
  json short_period = mode_json(modes.short_period);
  int sp_level = std::max(q.short_period_damping.level, q.cap.level);
  if (q.short_period_frequency.required)
    sp_level = std::max(sp_level, q.short_period_frequency.level);
  short_period["level"] = sp_level;
  short_period["damping_level"] = q.short_period_damping.level;
  short_period["margin"] = number(q.short_period_damping.margin);
  short_period["cap"] = number(q.cap.value);
  short_period["cap_level"] = q.cap.level;
  return {{"phugoid", phugoid}, {"short_period", short_period}};
}

json mode_validation_json(const ModeValidation& m) {
  return {{"found", m.found},
          {"oscillatory", m.oscillatory},
          {"zeta_sim", number(m.zeta_sim)},
          {"zeta_eig", number(m.zeta_eig)},
          {"wn_sim", number(m.wn_sim)},
          {"wn_eig", number(m.wn_eig)},
          {"zeta_error", number(m.zeta_error)},
          {"wn_error", number(m.wn_error)},
          {"tolerance", number(m.tolerance)},
          {"passed", m.passed},
          {"note", m.note}};
}

json sampled_mode_json(const SampledModeComparison& m) {
  return {{"found", m.found},
          {"zeta_continuous", number(m.zeta_continuous)},
          {"zeta_sampled", number(m.zeta_sampled)},
          {"wn_continuous", number(m.wn_continuous)},
          {"wn_sampled", number(m.wn_sampled)},
          {"zeta_change", number(m.zeta_change)},
          {"wn_change", number(m.wn_change)},
          {"passed", m.passed}};
}

}  // namespace

json gains_json(const Gains& g, const ControllerSpec& c) {
  json out = json::object();
  for (const GainInfo& gain : kGainTable) {
    if (gain_in_use(gain, c)) out[std::string(gain.name)] = g.*(gain.gain);
  }
  return out;
}

json command_response_json(const CommandResponse& c, const CommandResponseRequirement& q) {
  const auto limit = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  const auto margins = command_response_margins(c, q);
  const std::array<const std::optional<double>*, kCommandMarginCount> required = {
      &q.settling_time_s, &q.overshoot_pct, &q.rise_time_s, &q.steady_state_error_pct};
  json margin = json::object();
  for (int k = 0; k < kCommandMarginCount; ++k) {
    margin[kCommandMarginNames[k]] = *required[k] ? number(margins[k]) : json(nullptr);
  }
  bool met = c.computed && c.reaches_command;
  for (int k = 0; k < kCommandMarginCount; ++k) met = met && margins[k] >= 0.0;
  return {{"computed", c.computed},
          {"stable", c.stable},
          {"reaches_command", c.reaches_command},
          {"final_value", number(c.final_value)},
          {"steady_state_error_pct", number(c.steady_state_error_pct)},
          {"rise_time_s", number(c.rise_time_s)},
          {"settling_time_s", number(c.settling_time_s)},
          {"settling_band_pct", number(c.settling_band_pct)},
          {"overshoot_pct", number(c.overshoot_pct)},
          {"peak_time_s", number(c.peak_time_s)},
          {"peak_elevator_deg_per_deg", number(c.peak_elevator_per_command)},
          {"peak_elevator_rate_deg_s_per_deg", number(c.peak_elevator_rate_per_command_1_s)},
          {"requirement",
           {{"settling_time_s", limit(q.settling_time_s)},
            {"overshoot_pct", limit(q.overshoot_pct)},
            {"rise_time_s", limit(q.rise_time_s)},
            {"steady_state_error_pct", limit(q.steady_state_error_pct)},
            {"settling_band_pct", q.settling_band_pct}}},
          {"margin", margin},
          {"met", met}};
}

json speed_response_json(const SpeedResponse& r) {
  json step = nullptr;
  if (r.speed_command) {
    const CommandResponse& c = r.speed_step;
    step = {{"computed", c.computed},
            {"reaches_command", c.reaches_command},
            {"final_value", number(c.final_value)},
            {"rise_time_s", number(c.rise_time_s)},
            {"settling_time_s", number(c.settling_time_s)},
            {"settling_band_pct", number(c.settling_band_pct)},
            {"overshoot_pct", number(c.overshoot_pct)},
            {"peak_time_s", number(c.peak_time_s)}};
  }
  return {{"computed", r.computed},
          {"peak_speed_change_m_s_per_deg", number(r.peak_speed_change_m_s_per_deg)},
          {"peak_time_s", number(r.peak_time_s)},
          {"final_speed_change_m_s_per_deg", number(r.final_speed_change_m_s_per_deg)},
          {"speed_command", r.speed_command},
          {"speed_step", step}};
}

namespace {

// The eigenvalues of the closed loop's A. The mode analysis leaves out the states outside the
// loop (the command prefilter of the two-degree-of-freedom law): then A's own are listed.
Eigen::VectorXcd eigenvalues_of_a(const ClosedLoopResult& r) {
  if (r.modes.eigenvalues.size() == r.system.A.rows()) return r.modes.eigenvalues;
  return eigenvalues_of(r.system.A);
}

}  // namespace

json closed_loop_json(const ClosedLoopResult& r) {
  return {{"states", r.system.states},
          {"inputs", r.system.inputs},
          {"A", matrix_json(r.system.A)},
          {"B", matrix_json(r.system.B)},
          {"eigenvalues", eigenvalues_json(eigenvalues_of_a(r))},
          {"stable", r.modes.stable},
          {"modes", modes_with_levels(r.modes, r.qualities)},
          {"flying_qualities", flying_qualities_json(r.qualities)},
          {"gain_margin_db", number(r.margins.gain_margin_db)},
          {"phase_margin_deg", number(r.margins.phase_margin_deg)},
          {"gain_crossover_rad_s", number(r.margins.gain_crossover_rad_s)},
          {"phase_crossover_rad_s", number(r.margins.phase_crossover_rad_s)}};
}

namespace {

json tracking_json(const TrackingCheck& c) {
  return {{"step_deg", rad_to_deg(c.step_rad)},
          {"rise_time_s", number(c.theta.rise_time_s)},
          {"settling_time_s", number(c.theta.settling_time_s)},
          {"overshoot_pct", number(c.theta.overshoot_pct)},
          {"steady_state_error_pct", number(c.steady_state_error_pct)},
          {"reaches_command", c.reaches_command},
          {"passed", c.passed},
          {"message", c.message}};
}

}  // namespace

json validation_json(const ValidationResult& v) {
  json sweep = json::array();
  for (const PerturbationCase& c : v.nonlinear.sweep) {
    sweep.push_back({{"perturbation_deg", rad_to_deg(c.alpha_perturbation_rad)},
                     {"max_deviation", number(c.max_deviation)},
                     {"max_deviation_alpha", number(c.max_deviation_alpha)},
                     {"saturated", c.saturated},
                     {"diverged", c.diverged},
                     {"agrees", c.agrees},
                     {"elevator_at_limit_fraction", number(c.elevator_at_limit_fraction)},
                     {"max_abs_alpha_deg", number(rad_to_deg(c.max_abs_alpha_rad))},
                     {"status", c.status}});
  }
  const StepResponseValidation& s = v.step_response;
  json step = {{"available", s.available}, {"note", s.note}};
  if (s.available) {
    step.update({{"step_deg", rad_to_deg(s.step_rad)},
                 {"rise_time_s", number(s.theta.rise_time_s)},
                 {"settling_time_s", number(s.theta.settling_time_s)},
                 {"overshoot_pct", number(s.theta.overshoot_pct)},
                 {"settled", s.theta.settled},
                 {"peak_elevator_deg", number(rad_to_deg(s.peak_elevator_rad))},
                 {"peak_elevator_rate_deg_s", number(rad_to_deg(s.peak_elevator_rate_rad_s))},
                 {"elevator_at_limit_fraction", number(s.elevator_at_limit_fraction)},
                 {"throttle_saturated_fraction", number(s.throttle_saturated_fraction)},
                 {"passed", s.passed},
                 {"linear", tracking_json(s.linear)},
                 {"nonlinear", tracking_json(s.nonlinear)},
                 {"linear_validity", linear_validity_json(s.linear_validity)}});
  }
  return {{"passed", v.passed},
          {"message", v.message},
          {"tolerances",
           {{"mode_relative", v.tolerances.mode_relative},
            {"nonlinear_relative", v.tolerances.nonlinear_relative},
            {"sampled_relative", v.tolerances.sampled_relative}}},
          {"phugoid", mode_validation_json(v.phugoid)},
          {"short_period", mode_validation_json(v.short_period)},
          {"nonlinear",
           {{"passed", v.nonlinear.passed},
            {"perturbation_deg", rad_to_deg(v.nonlinear.perturbation_rad)},
            {"max_deviation", number(v.nonlinear.max_deviation)},
            {"max_deviation_alpha", number(v.nonlinear.max_deviation_alpha)},
            {"tolerance", number(v.nonlinear.tolerance)},
            {"agrees_up_to_deg", rad_to_deg(v.nonlinear.agrees_up_to_rad)},
            {"message", v.nonlinear.message},
            {"sweep", sweep}}},
          {"sampled_loop",
           {{"sample_time_s", v.sampled_loop.sample_time_s},
            {"stable", v.sampled_loop.stable},
            {"spectral_radius", number(v.sampled_loop.spectral_radius)},
            {"phugoid", sampled_mode_json(v.sampled_loop.phugoid)},
            {"short_period", sampled_mode_json(v.sampled_loop.short_period)},
            {"tolerance", number(v.sampled_loop.tolerance)},
            {"passed", v.sampled_loop.passed},
            {"message", v.sampled_loop.message}}},
          {"step_response", step},
          {"fit",
           {{"method", v.fit.method},
            {"converged", v.fit.converged},
            {"relative_rms_residual", number(v.fit.relative_rms_residual)}}},
          {"time_s", v.time_s}};
}

json design_json(const DesignResult& r, const DesignOptions& options) {
  json out;
  out["design"] = {{"lambda", r.design.lambda},
                   {"rho", r.design.rho},
                   {"gains", gains_json(r.design.gains, options.controller)},
                   {"structure", to_string(options.controller.structure)},
                   {"auto_throttle", options.controller.auto_throttle},
                   {"actuator_time_constant_s", options.controller.actuator_time_constant_s}};
  out["gains_at_bounds"] = json::array();  // empty without a trim: nothing was ranked
  for (const GainAtBound& g :
       r.open_loop.ok() ? gains_at_bounds(r.design, options) : std::vector<GainAtBound>{}) {
    out["gains_at_bounds"].push_back(
        {{"gain", g.gain}, {"upper", g.upper}, {"bound", g.bound}, {"sign_bound", g.sign_bound}});
  }
  out["feasible"] = r.feasible;
  out["message"] = r.message;
  out["category"] = to_string(options.requirements.category);
  out["class"] = to_string(options.requirements.aircraft_class);
  out["trim"] = trim_json(r.open_loop.trim.trim);
  out["trim"]["ok"] = r.open_loop.trim.ok();
  if (!r.open_loop.trim.ok()) out["trim"]["message"] = r.open_loop.trim.message;
  if (r.open_loop.ok()) {
    out["open_loop"] = {{"A", matrix_json(r.open_loop.model.A)},
                        {"B", matrix_json(r.open_loop.model.B)},
                        {"eigenvalues", eigenvalues_json(r.open_loop.modes.eigenvalues)},
                        {"modes", modes_with_levels(r.open_loop.modes, r.open_loop.qualities)},
                        {"level", r.open_loop.qualities.level},
                        {"margin", number(r.open_loop.qualities.margin)}};
    out["closed_loop"] = closed_loop_json(r.closed_loop);
    if (options.controller.structure == ControllerStructure::pitch_attitude_pid) {
      out["command_response"] =
          command_response_json(r.closed_loop.command, options.requirements.command_response);
      out["speed_response"] = speed_response_json(r.closed_loop.speed);
    }
    add_response_analysis_json(out, r.open_loop.model, options.controller, r.design.gains,
                               r.closed_loop.modes, options.requirements);
  }
  out["level"] = r.best_level;
  // A design that does not trim has no margin (failed_requirement "trim" says why).
  out["margin"] = r.open_loop.ok() ? number(r.margin) : json(nullptr);
  out["limiting"] = r.limiting;
  if (options.requirements.sampled_loop_tolerance && r.open_loop.ok()) {
    out["sampled_loop_requirement"] = {{"tolerance", *options.requirements.sampled_loop_tolerance},
                                       {"sample_time_s", options.sample_time_s},
                                       {"margin", number(r.evaluation.sampled_loop_margin)}};
  }
  if (r.open_loop.ok()) {
    add_trim_reserves_json(out, r.open_loop.trim.trim, r.open_loop.plant.limits,
                           options.requirements);
  }
  if (!r.feasible) {
    out["failed_requirement"] = r.failed_requirement;
    out["failed_requirement_text"] = r.failed_requirement_text;
  }
  out["objective"] = {{"name", to_string(options.objective)}, {"value", number(r.objective)}};
  const OptimizerSummary& o = r.optimizer;
  out["optimizer"] = {{"algorithm", o.algorithm},
                      {"local", o.local},
                      {"evaluations", o.evaluations},
                      {"global_evaluations", o.global_evaluations},
                      {"local_evaluations", o.local_evaluations},
                      {"result", o.result},
                      {"result_text", o.result_text},
                      {"global_result", o.global_result_text},
                      {"local_result", o.local_result_text},
                      {"seed", options.seed},
                      {"max_evaluations", options.max_evaluations},
                      {"time_s", o.time_s}};
  return out;
}

}  // namespace morphfq
