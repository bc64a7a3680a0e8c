#include "morphfq/report/json_report.hpp"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/json_number.hpp"
#include "morphfq/analysis/routh_hurwitz.hpp"
#include "morphfq/control/trim_reserve.hpp"
#include "morphfq/core/units.hpp"

namespace morphfq {

using nlohmann::json;

namespace {
using detail::number;  // non-finite as null
}  // namespace

json matrix_json(const Eigen::MatrixXd& matrix) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) row.push_back(number(matrix(i, j)));
    rows.push_back(row);
  }
  return rows;
}

json eigenvalues_json(const Eigen::VectorXcd& eigenvalues) {
  json list = json::array();
  for (Eigen::Index i = 0; i < eigenvalues.size(); ++i) {
    list.push_back({{"re", number(eigenvalues[i].real())}, {"im", number(eigenvalues[i].imag())}});
  }
  return list;
}

json mode_json(const Mode& mode) {
  json roots = {{{"re", number(mode.root1.real())}, {"im", number(mode.root1.imag())}}};
  if (!mode.single_root) {
    roots.push_back({{"re", number(mode.root2.real())}, {"im", number(mode.root2.imag())}});
  }
  return {{"found", mode.found},
          {"oscillatory", mode.oscillatory},
          {"single_root", mode.single_root},
          {"wn_rad_s", number(mode.wn_rad_s)},
          {"zeta", number(mode.zeta)},
          {"period_s", number(mode.period_s)},
          {"time_to_half_s", number(mode.time_to_half_s)},
          {"time_to_double_s", number(mode.time_to_double_s)},
          {"stable", mode.stable},
          {"roots", roots}};
}

json quality_json(const QualityCheck& check) {
  return {{"value", number(check.value)},          {"level", check.level},
          {"margin", number(check.margin)},        {"required", check.required},
          {"requirement", check.requirement()},    {"level1_min", number(check.level1_min)},
          {"level1_max", number(check.level1_max)}};
}

json flying_qualities_json(const FlyingQualities& q) {
  json checks = json::object();
  for (const QualityCheck* c : q.checks()) {
    checks[c->name] = quality_json(*c);
  }
  return {{"level", q.level},
          {"margin", number(q.margin)},
          {"limiting", q.limiting},
          {"checks", checks}};
}

json trim_json(const Trim& t) {
  return {{"alpha_rad", number(t.alpha_rad)},
          {"alpha_deg", number(rad_to_deg(t.alpha_rad))},
          {"elevator_rad", number(t.elevator_rad)},
          {"elevator_deg", number(rad_to_deg(t.elevator_rad))},
          {"throttle", number(t.throttle)},
          {"thrust_N", number(t.thrust_N)},
          {"theta_rad", number(t.theta_rad)},
          {"CL", number(t.CL)},
          {"CD", number(t.CD)},
          {"lift_N", number(t.lift_N)},
          {"drag_N", number(t.drag_N)},
          {"residual_N", number(t.residual_norm)}};
}

json fit_json(const AeroFit& fit, const AeroTable& table) {
  json coefficients = json::object();
  for (int k = 0; k < kCoefficientCount; ++k) {
    const SurfaceFit& f = fit.coefficients[k];
    json values = json::array(), errors = json::array();
    for (Eigen::Index t = 0; t < f.values.size(); ++t) {
      values.push_back(number(f.values[t]));
      errors.push_back(number(f.standard_errors[t]));
    }
    json at = nullptr;
    if (f.max_residual_index >= 0 && f.max_residual_index < int(table.rows.size())) {
      const AeroTableRow& row = table.rows[f.max_residual_index];
      at = {{"lambda", row.lambda}, {"rho", row.rho}, {"line", row.line}};
    }
    coefficients[std::string(kCoefficientNames[k])] = {{"basis", to_string(f.basis)},
                                                       {"terms", f.terms},
                                                       {"values", values},
                                                       {"stderr", errors},
                                                       {"rmse", number(f.rmse)},
                                                       {"r2", number(f.r2)},
                                                       {"max_residual", number(f.max_residual)},
                                                       {"max_residual_at", at},
                                                       {"loo_rmse", number(f.loo_rmse)}};
  }
  return {{"table", table.source},
          {"angle_unit", to_string(fit.angle_unit)},
          {"points", table.rows.size()},
          {"coefficients", coefficients}};
}

json open_loop_json(const OpenLoopResult& r) {
  json out;
  out["condition"] = {{"speed_m_s", r.point.speed_m_s},
                      {"altitude_m", r.point.altitude_m},
                      {"flight_path_deg", rad_to_deg(r.point.flight_path_rad)},
                      {"density_kg_m3", r.point.density_kg_m3},
                      {"lambda", r.point.lambda},
                      {"rho", r.point.rho}};
  out["trim"] = trim_json(r.trim.trim);
  out["trim"]["ok"] = r.trim.ok();
  if (!r.ok()) {
    // No trim: its figures are null (not the zeros of an empty Trim); the message says why.
    for (auto& value : out["trim"].items()) {
      if (value.key() != "ok") value.value() = nullptr;
    }
    out["trim"]["failure"] = to_string(r.trim.failure);
    out["trim"]["message"] = r.trim.message;
    return out;
  }
  const StateSpace model = r.model.state_space();
  out["state_space"] = {{"states", model.states},    {"inputs", model.inputs},
                        {"outputs", model.outputs},  {"A", matrix_json(model.A)},
                        {"B", matrix_json(model.B)}, {"C", matrix_json(model.C)},
                        {"D", matrix_json(model.D)}};
  out["eigenvalues"] = eigenvalues_json(r.modes.eigenvalues);
  json phugoid = mode_json(r.modes.phugoid);
  phugoid["level"] = r.qualities.phugoid_damping.level;
  phugoid["margin"] = number(r.qualities.phugoid_damping.margin);
  json short_period = mode_json(r.modes.short_period);
  short_period["level"] = std::max(
      {r.qualities.short_period_damping.level, r.qualities.cap.level,
       r.qualities.short_period_frequency.required ? r.qualities.short_period_frequency.level : 1});
  short_period["damping_level"] = r.qualities.short_period_damping.level;
  short_period["margin"] = number(r.qualities.short_period_damping.margin);
  short_period["cap"] = number(r.qualities.cap.value);
  short_period["cap_level"] = r.qualities.cap.level;
  out["modes"] = {{"phugoid", phugoid}, {"short_period", short_period}};
  out["level"] = r.qualities.level;
  out["margin"] = number(r.qualities.margin);
  out["flying_qualities"] = flying_qualities_json(r.qualities);
  out["n_alpha_g_per_rad"] = number(r.n_alpha_g_per_rad);
  const StabilityDerivatives d = stability_derivatives(r.model, r.plant, r.point);
  out["stability_derivatives"] = {
      {"X_V", d.X_V},         {"X_alpha", d.X_alpha}, {"X_theta", d.X_theta},
      {"X_de", d.X_de},       {"X_dt", d.X_dt},       {"Z_V", d.Z_V},
      {"Z_alpha", d.Z_alpha}, {"Z_q", d.Z_q},         {"Z_de", d.Z_de},
      {"M_V", d.M_V},         {"M_alpha", d.M_alpha}, {"M_alpha_dot", d.M_alpha_dot},
      {"M_q", d.M_q},         {"M_de", d.M_de},       {"M_dt", d.M_dt}};
  const ModeApproximations approx =
      classical_approximations(r.model.A, r.point.speed_m_s, r.trim.trim.CL, r.trim.trim.CD);
  auto relative_error = [](double approx_value, double exact) {
    return exact != 0.0 ? number((approx_value - exact) / exact) : json(nullptr);
  };
  out["approximations"] = {
      {"phugoid",
       {{"wn_rad_s", number(approx.phugoid_wn_rad_s)},
        {"zeta", number(approx.phugoid_zeta)},
        {"wn_error", relative_error(approx.phugoid_wn_rad_s, r.modes.phugoid.wn_rad_s)},
        {"zeta_error", relative_error(approx.phugoid_zeta, r.modes.phugoid.zeta)}}},
      {"short_period",
       {{"wn_rad_s", number(approx.short_period_wn_rad_s)},
        {"zeta", number(approx.short_period_zeta)},
        {"wn_error", relative_error(approx.short_period_wn_rad_s, r.modes.short_period.wn_rad_s)},
        {"zeta_error", relative_error(approx.short_period_zeta, r.modes.short_period.zeta)}}}};
  const RouthHurwitzResult rh = routh_hurwitz_quartic(r.model.A);
  out["routh_hurwitz"] = {{"a3", rh.a3},
                          {"a2", rh.a2},
                          {"a1", rh.a1},
                          {"a0", rh.a0},
                          {"a3_a2_gt_a1", rh.second_condition},
                          {"a3_a2_a1_gt_a1sq_plus_a3sq_a0", rh.third_condition},
                          {"stable", rh.stable()},
                          {"eigenvalues_stable", r.modes.stable}};
  return out;
}

json closed_loop_poles_json(const ClosedLoopPoles& poles) {
  json list = json::array();
  for (const ClosedLoopPole& p : poles.poles) {
    list.push_back({{"re", number(p.root.real())},
                    {"im", number(p.root.imag())},
                    {"kind", p.kind},
                    {"oscillatory", p.oscillatory},
                    {"dominant_state", p.dominant_state},
                    {"participation", number(p.participation)},
                    {"aircraft_share", number(p.aircraft_share)},
                    {"theta_share", number(p.theta_share)},
                    {"wn_rad_s", number(p.wn_rad_s)},
                    {"zeta", number(p.zeta)},
                    {"time_constant_s", number(p.time_constant_s)},
                    {"time_to_decay_s", number(p.time_to_decay_s)},
                    {"classical", p.classical},
                    {"judged", p.judged},
                    {"met", p.met},
                    {"margin", number(p.margin)}});
  }
  return list;
}

json bandwidth_json(const BandwidthResult& b, FlightCategory category, bool required,
                    const CommandPath& path) {
  const BandwidthBoundaries limits = bandwidth_boundaries(category);
  return {{"omega_bw_phase_rad_s", number(b.omega_bw_phase_rad_s)},
          {"omega_bw_gain_rad_s", number(b.omega_bw_gain_rad_s)},
          {"omega_bw_rad_s", number(b.omega_bw_rad_s)},
          {"omega_180_rad_s", number(b.omega_180_rad_s)},
          {"gain_180_db", number(b.gain_180_db)},
          {"tau_p_s", number(b.tau_p_s)},
          {"level", b.level},
          {"margin", number(b.margin)},
          {"required", required},
          {"input", path.input},
          {"through_prefilter", path.through_prefilter},
          {"boundaries",
           {{"level1_min_bandwidth_rad_s", limits.level1_min_bandwidth_rad_s},
            {"level1_max_phase_delay_s", limits.level1_max_phase_delay_s},
            {"level2_min_bandwidth_rad_s", limits.level2_min_bandwidth_rad_s},
            {"level2_max_phase_delay_s", limits.level2_max_phase_delay_s},
            {"confirmed", limits.confirmed},
            {"source", limits.source}}}};
}

json dropback_json(const DropbackResult& d, const DropbackOptions& options) {
  return {{"available", d.available},
          {"q_ss", number(d.q_ss)},
          {"q_peak", number(d.q_peak)},
          {"dropback_rad", number(d.dropback_rad)},
          {"dropback_ratio_s", number(d.dropback_ratio_s)},
          {"peak_ratio", number(d.peak_ratio)},
          {"satisfactory", d.satisfactory},
          {"hold_time_s", options.hold_time_s},
          {"source", kDropbackSource}};
}

BandwidthResult bandwidth_from_json(const json& block) {
  const auto value = [&](const char* key) {
    const json& v = block.at(key);
    return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
  };
  BandwidthResult b;
  b.omega_bw_phase_rad_s = value("omega_bw_phase_rad_s");
  b.omega_bw_gain_rad_s = value("omega_bw_gain_rad_s");
  b.omega_bw_rad_s = value("omega_bw_rad_s");
  b.omega_180_rad_s = value("omega_180_rad_s");
  b.gain_180_db = value("gain_180_db");
  b.tau_p_s = value("tau_p_s");
  b.level = block.at("level").get<int>();
  b.margin = value("margin");
  b.found = std::isfinite(b.omega_bw_rad_s);  // omega_BW,phase or omega_BW,gain found
  return b;
}

void add_response_analysis_json(json& report, const AircraftLinearModel& aircraft,
                                const ControllerSpec& controller, const Gains& gains,
                                const ModeAnalysis& modes, const RequirementsSpec& requirements) {
  const CommandPath path = command_path(aircraft, controller, gains);
  const ClosedLoopPoleRequirement& rule = requirements.closed_loop_poles;
  const ClosedLoopPoles poles = judge_closed_loop_poles(path, modes, rule);
  report["closed_loop"]["poles"] = closed_loop_poles_json(poles);
  report["closed_loop"]["poles_requirement"] = {{"required", rule.required},
                                                {"min_zeta", rule.min_zeta},
                                                {"theta_share_limit", rule.theta_share_limit},
                                                {"max_time_constant_s", rule.max_time_constant_s},
                                                {"met", poles.met},
                                                {"margin", number(poles.margin)},
                                                {"limiting", poles.limiting}};
  report["bandwidth"] = bandwidth_json(pitch_bandwidth(path, requirements.category),
                                       requirements.category, requirements.bandwidth, path);
  if (controller.structure == ControllerStructure::pitch_damper) {
    const DropbackOptions options;
    report["dropback"] = dropback_json(gibson_dropback(path, options), options);
  }
}

void add_trim_reserves_json(json& report, const Trim& trim, const TrimLimits& limits,
                            const RequirementsSpec& requirements) {
  if (const std::optional<double> reserve = requirements.throttle_reserve) {
    report["throttle_reserve_requirement"] = {
        {"reserve", *reserve},
        {"throttle", number(trim.throttle)},
        {"margin", number(throttle_reserve_margin(trim.throttle, limits, *reserve))}};
  }
  if (const std::optional<double> reserve = requirements.elevator_reserve_rad) {
    report["elevator_reserve_requirement"] = {
        {"reserve_deg", rad_to_deg(*reserve)},
        {"elevator_deg", number(rad_to_deg(trim.elevator_rad))},
        {"margin", number(elevator_reserve_margin(trim.elevator_rad, limits, *reserve))}};
  }
}

}  // namespace morphfq
