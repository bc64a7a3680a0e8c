// morphfq analyze: trim, exact linear model, modes and flying-quality levels at one point.
#include <cmath>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/command_response_summary.hpp"
#include "cli/overrides.hpp"
#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/analysis/open_loop.hpp"
#include "morphfq/analysis/routh_hurwitz.hpp"
#include "morphfq/control/trim_reserve.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/report/analyze_run.hpp"
#include "morphfq/report/design_report.hpp"
#include "morphfq/report/json_report.hpp"
#include "morphfq/report/loes_report.hpp"

namespace morphfq::cli {

namespace {

struct AnalyzeCommand {
  CommonOptions common;
  ConditionOverrides overrides;
};

void print_matrix(const char* name, const Eigen::MatrixXd& M, const std::vector<std::string>& rows,
                  const std::vector<std::string>& cols) {
  std::vector<std::string> header{name};
  header.insert(header.end(), cols.begin(), cols.end());
  TextTable table(header);
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    std::vector<std::string> row{rows[i]};
    // + 0.0 turns -0 into 0: an exact zero prints without a sign.
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(format("%.5g", M(i, j) + 0.0));
    table.add_row(row);
  }
  table.print(std::cout);
}

std::string mode_row_value(const Mode& m, double value) {
  return m.found ? format("%.4g", value) : "-";
}

// The trim reserves the problem requires, judged on the open-loop trim (the design's margins
// for them are the same: they depend on the trim alone).
void print_trim_reserves(const Trim& t, const TrimLimits& limits, const RequirementsSpec& q) {
  const auto verdict = [](double margin) { return margin >= 0.0 ? "met" : "NOT met"; };
  if (q.throttle_reserve) {
    const double m = throttle_reserve_margin(t.throttle, limits, *q.throttle_reserve);
    std::cout << format(
        "Throttle reserve %.3g each side (requirements.throttle_reserve): trim "
        "throttle %.4f, margin %+.3f, %s\n",
        *q.throttle_reserve, t.throttle, m, verdict(m));
  }
  if (q.elevator_reserve_rad) {
    const double m = elevator_reserve_margin(t.elevator_rad, limits, *q.elevator_reserve_rad);
    std::cout << format(
        "Elevator reserve %.3g deg (requirements.elevator_reserve_deg): trim "
        "elevator %.2f deg of +-%.0f, margin %+.3f, %s\n",
        rad_to_deg(*q.elevator_reserve_rad), rad_to_deg(t.elevator_rad),
        rad_to_deg(limits.elevator_limit_rad), m, verdict(m));
  }
}

void print_human(const OpenLoopResult& r, const Problem& problem, bool verbose) {
  const auto& p = r.point;
  std::cout << format(
      "Open loop of %s at V = %.2f m/s, h = %.0f m (density %.4f kg/m^3), "
      "gamma = %.2f deg, lambda = %.3f, rho = %.3f\n\n",
      problem.name.c_str(), p.speed_m_s, p.altitude_m, p.density_kg_m3,
      rad_to_deg(p.flight_path_rad), p.lambda, p.rho);
  const Trim& t = r.trim.trim;
  TextTable trim({"trim", "value", "unit"});
  trim.add_row({"alpha", format("%.4f", rad_to_deg(t.alpha_rad)), "deg"});
  trim.add_row({"elevator", format("%.4f", rad_to_deg(t.elevator_rad)), "deg"});
  trim.add_row({"throttle", format("%.4f", t.throttle), "-"});
  trim.add_row({"thrust", format("%.2f", t.thrust_N), "N"});
  trim.add_row({"CL", format("%.4f", t.CL), "-"});
  trim.add_row({"CD", format("%.5f", t.CD), "-"});
  trim.add_row({"residual", format("%.2e", t.residual_norm), "N"});
  trim.print(std::cout);
  print_trim_reserves(t, r.plant.limits, problem.requirements);
  std::cout << "\n";
  print_matrix("A", r.model.A, {"V", "alpha", "q", "theta"}, {"V", "alpha", "q", "theta"});
  std::cout << "\n";
  print_matrix("B", r.model.B, {"V", "alpha", "q", "theta"}, {"elevator", "throttle"});
  std::cout << "\n";
  const StabilityDerivatives d = stability_derivatives(r.model, r.plant, r.point);
  TextTable big({"derivative", "value", "", "derivative", "value"});
  big.add_row({"X_V", format("%.5g", d.X_V), "", "M_V", format("%.5g", d.M_V)});
  big.add_row({"X_alpha", format("%.5g", d.X_alpha), "", "M_alpha", format("%.5g", d.M_alpha)});
  big.add_row(
      {"X_theta", format("%.5g", d.X_theta), "", "M_alpha_dot", format("%.5g", d.M_alpha_dot)});
  big.add_row({"Z_V", format("%.5g", d.Z_V), "", "M_q", format("%.5g", d.M_q)});
  big.add_row({"Z_alpha", format("%.5g", d.Z_alpha), "", "M_de", format("%.5g", d.M_de)});
  big.add_row({"Z_de", format("%.5g", d.Z_de), "", "M_dt", format("%.5g", d.M_dt)});
  std::cout << "The course paper's derivatives (rows of A and B):\n";
  big.print(std::cout);
  std::cout << "\nEigenvalues:";
  for (Eigen::Index i = 0; i < r.modes.eigenvalues.size(); ++i) {
    std::cout << format("  %.5g%+.5gj", r.modes.eigenvalues[i].real(),
                        r.modes.eigenvalues[i].imag());
  }
  std::cout << "\n\n";
  const ModeApproximations approx = classical_approximations(r.model.A, p.speed_m_s, t.CL, t.CD);
  const Mode& ph = r.modes.phugoid;
  const Mode& sp = r.modes.short_period;
  TextTable modes(
      {"mode", "wn (rad/s)", "zeta", "period (s)", "t_half (s)", "approx wn", "approx zeta"});
  modes.add_row({"phugoid", mode_row_value(ph, ph.wn_rad_s), mode_row_value(ph, ph.zeta),
                 mode_row_value(ph, ph.period_s), mode_row_value(ph, ph.time_to_half_s),
                 format("%.4g", approx.phugoid_wn_rad_s), format("%.4g", approx.phugoid_zeta)});
  modes.add_row({"short period", mode_row_value(sp, sp.wn_rad_s), mode_row_value(sp, sp.zeta),
                 mode_row_value(sp, sp.period_s), mode_row_value(sp, sp.time_to_half_s),
                 format("%.4g", approx.short_period_wn_rad_s),
                 format("%.4g", approx.short_period_zeta)});
  modes.print(std::cout);
  std::cout << "\nFlying qualities (MIL-F-8785C, category "
            << to_string(problem.requirements.category) << ", class "
            << to_string(problem.requirements.aircraft_class) << "):\n";
  TextTable fq({"quantity", "value", "level", "margin", "Level-1 requirement"});
  for (const QualityCheck* c : r.qualities.checks()) {
    if (!c->required) continue;
    fq.add_row({std::string(c->name), format("%.4g", c->value), std::to_string(c->level),
                format("%+.3f", c->margin), c->requirement()});
  }
  fq.print(std::cout);
  std::cout << "\nOverall: " << level_name(r.qualities.level)
            << format(" (margin %+.3f, limited by %s)\n", r.qualities.margin,
                      std::string(r.qualities.limiting).c_str());
  if (verbose) {
    const RouthHurwitzResult rh = routh_hurwitz_quartic(r.model.A);
    std::cout << format("Routh-Hurwitz: a3 %.4g a2 %.4g a1 %.4g a0 %.4g -> %s (eigenvalues: %s)\n",
                        rh.a3, rh.a2, rh.a1, rh.a0, rh.stable() ? "stable" : "unstable",
                        r.modes.stable ? "stable" : "unstable");
  }
}

int run(AnalyzeCommand command) {
  StageLog stages(command.common);
  prepare_out(command.common);
  Problem problem = load_problem(command.common);
  stages.done("loaded " + problem.source);
  apply_overrides(command.overrides, problem);
  const AircraftModel model = AircraftModel::from_problem(problem);
  const OperatingPoint point = make_operating_point(problem.flight_condition);
  const OpenLoopResult result = evaluate_open_loop(model, point, problem.requirements);
  stages.done("trimmed, linearised and assessed the aircraft");
  const nlohmann::json report = analyze_run_json(result, problem);
  if (command.common.out_dir) {
    write_output(command.common, "analyze.json", report.dump(2) + "\n");
    if (result.ok()) {
      const AnalysedController a = analysed_controller(problem);
      std::string note;
      write_bode_plot(command.common, command_path(result.model, a.controller, a.gains), report,
                      problem.requirements.category,
                      problem.name + ": theta/command of the problem's controller", note);
      if (!note.empty() && !command.common.quiet && !command.common.json) std::cout << note << "\n";
    }
    for (const std::string& f : finish_out(command.common)) {
      if (!command.common.quiet && !command.common.json) std::cout << "wrote " << f << "\n";
    }
  }
  if (!result.ok()) {
    if (command.common.json) print_json(report);
    throw InfeasibleError(result.trim.message);
  }
  if (command.common.json) {
    print_json(report);
  } else if (!command.common.quiet) {
    print_human(result, problem, command.common.verbose);
    const nlohmann::json& controller = report["closed_loop"]["controller"];
    std::cout << "\nClosed loop (" << controller["structure"].get<std::string>() << " "
              << controller["gains"].dump() << "): " << controller["note"].get<std::string>()
              << "\n";
    print_command_response(std::cout, report);
  }
  return 0;
}

}  // namespace

void register_analyze(CLI::App& app, int& exit_code) {
  auto command = std::make_shared<AnalyzeCommand>();
  CLI::App* sub = app.add_subcommand(
      "analyze", "Trim, linearise and assess the open-loop aircraft at one flight condition");
  add_common_options(*sub, command->common);
  add_condition_overrides(*sub, command->overrides);
  sub->callback([command, &exit_code] { exit_code = run(*command); });
}

}  // namespace morphfq::cli
