// morphfq design (and `morphfq` alone): the NLopt search for the morphing state and gains,
// then the time-domain validation of the result.
#include <cmath>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/command_response_summary.hpp"
#include "cli/overrides.hpp"
#include "morphfq/control/design.hpp"
#include "morphfq/control/gains_at_bounds.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/report/design_report.hpp"
#include "morphfq/report/design_run.hpp"
#include "morphfq/report/html_report.hpp"
#include "morphfq/report/loes_report.hpp"
#include "morphfq/report/robust_report.hpp"
#include "morphfq/robust/robust_design.hpp"
#include "morphfq/simulation/linear_validity.hpp"
#include "morphfq/simulation/validation.hpp"

namespace morphfq::cli {

namespace {

struct DesignCommand {
  CommonOptions common;
  std::optional<std::string> objective, algorithm, local, fix_morphing;
  std::optional<int> max_evaluations;
  std::optional<unsigned> seed;
  std::optional<double> time_limit_s;
  bool fix_gains = false;
  bool no_validation = false;
  bool report = false;  ///< also write report.html (into --out, default morphfq-report)
};

// "L,R" -> (lambda, rho), each in [0, 1].
std::pair<double, double> parse_morphing(const std::string& text) {
  std::stringstream in(text);
  double lambda = 0.0, rho = 0.0;
  char comma = 0;
  if (!(in >> lambda >> comma >> rho) || comma != ',' || !(in >> std::ws).eof()) {
    throw InputError("option --fix-morphing: expected L,R (e.g. 0.3,0.6), got '" + text + "'");
  }
  return {checked_option("--fix-morphing lambda", lambda, 0.0, 1.0),
          checked_option("--fix-morphing rho", rho, 0.0, 1.0)};
}

// A pair as wn and zeta; a lone real root (the non-oscillatory phugoid of attitude hold) as
// the root and its time constant T = -1/s, which say more than its zeta of 1.
std::string mode_cell(const Mode& m) {
  if (!m.found) return "-";
  if (m.single_root) {
    const double s = m.root1.real();
    return s < 0.0 ? format("real %.4g  T %.3g s", s, -1.0 / s) : format("real %+.4g", s);
  }
  return format("wn %.3f  zeta %.3f", m.wn_rad_s, m.zeta);
}

// A validation message joins its findings with "; ": one finding per line, the later ones
// indented under the first.
void print_findings(const std::string& message) {
  std::size_t begin = 0;
  for (int line = 0;; ++line) {
    const std::size_t end = message.find("; ", begin);
    std::cout << (line == 0 ? "  " : "    ") << message.substr(begin, end - begin) << "\n";
    if (end == std::string::npos) return;
    begin = end + 2;
  }
}

// The first lines: the flight condition and the verdict.
void print_verdict(const Problem& problem, const DesignResult& r, const DesignOptions& options) {
  const OperatingPoint& p = r.open_loop.point;
  std::cout << format("MorphFQ design: %s at %.1f m/s, %.0f m, category %s, class %s\n",
                      problem.name.c_str(), p.speed_m_s, p.altitude_m,
                      to_string(options.requirements.category).c_str(),
                      to_string(options.requirements.aircraft_class).c_str());
  // The verdict; the design, its trim and its margin follow on lines of their own.
  if (r.feasible) {
    std::cout << "  Level-1 design found (category " << to_string(options.requirements.category)
              << ")";
    if (options.objective == DesignObjective::min_power)
      std::cout << format(", power required %.4g kW", 1e-3 * r.evaluation.power_W);
    if (options.objective == DesignObjective::min_effort)
      std::cout << format(", gain effort %.4g", r.evaluation.effort);
    std::cout << "\n";
  } else {
    std::cout << "  " << r.message << "\n";
  }
}

// A check as value (level, margin).
std::string check_cell(const QualityCheck& check) {
  return format("%.4g (L%d, %+.2f)", check.value, check.level, check.margin);
}

// The closed loop's check of `qualities`. Its phugoid damping of a lone real root is 1 by
// definition (MIL-F-8785C 3.2.1.2 asks zeta_p of an oscillation): shown as "real root" rather
// than as a margin like +24 that never limits the design.
std::string closed_check_cell(const FlyingQualities& qualities, const QualityCheck& check,
                              const Mode& phugoid) {
  if (&check == &qualities.phugoid_damping && phugoid.found && phugoid.single_root) {
    return format("real root (L%d, pole table)", check.level);
  }
  return check_cell(check);
}

// Open and closed loop side by side: the modes, each required check, the level and the loop
// margins (only when the design point trims).
void print_qualities_table(const DesignResult& r, const DesignOptions& options) {
  if (!r.open_loop.ok()) return;
  std::cout << "\n";
  const FlyingQualities& o = r.open_loop.qualities;
  const FlyingQualities& c = r.closed_loop.qualities;
  TextTable table({"", "open loop", "closed loop", "Level-1 requirement"});
  table.add_row({"phugoid", mode_cell(r.open_loop.modes.phugoid),
                 mode_cell(r.closed_loop.modes.phugoid), ""});
  table.add_row({"short period", mode_cell(r.open_loop.modes.short_period),
                 mode_cell(r.closed_loop.modes.short_period), ""});
  const auto open_checks = o.checks();
  const auto closed_checks = c.checks();
  for (int i = 0; i < 4; ++i) {
    if (!closed_checks[i]->required) continue;
    table.add_row({std::string(closed_checks[i]->name),
                   check_cell(*open_checks[i]),
                   closed_check_cell(c, *closed_checks[i], r.closed_loop.modes.phugoid),
                   closed_checks[i]->requirement()});
  }
  table.add_row({"level", level_name(o.level), level_name(c.level), ""});
  table.add_row({"gain margin", "-", format("%.1f dB", r.closed_loop.margins.gain_margin_db),
                 options.require_loop_margins
                     ? format("|GM| >= %.0f dB (MIL-F-9490D)", options.min_gain_margin_db)
                     : ""});
  table.add_row({"phase margin", "-", format("%.1f deg", r.closed_loop.margins.phase_margin_deg),
                 options.require_loop_margins
                     ? format("|PM| >= %.0f deg (MIL-F-9490D)", options.min_phase_margin_deg)
                     : ""});
  table.print(std::cout);
}

// The design (morphing state and the law's gains), its trim, its margin and the search.
void print_design_and_trim(const DesignResult& r, const DesignOptions& options) {
  const Gains& g = r.design.gains;
  std::cout << format("\nDesign: lambda %.4f, rho %.4f", r.design.lambda, r.design.rho);
  for (const GainInfo& gain : kGainTable) {
    if (!gain_in_use(gain, options.controller)) continue;
    std::cout << ", " << gain.name << format(" %.4g", g.*(gain.gain));
    if (!gain.unit.empty()) std::cout << ' ' << gain.unit;
  }
  std::cout << "\n";
  // Without a trim the search found nothing to rank: the gains are where it started.
  const std::string at_bounds =
      r.open_loop.ok() ? gains_at_bounds_text(gains_at_bounds(r.design, options)) : "";
  if (!at_bounds.empty()) std::cout << "Gains at a bound: " << at_bounds << "\n";
  if (r.open_loop.ok()) {
    const Trim& t = r.open_loop.trim.trim;
    std::cout << format("Trim: alpha %.3f deg, elevator %.3f deg, throttle %.3f, drag %.1f N\n",
                        rad_to_deg(t.alpha_rad), rad_to_deg(t.elevator_rad), t.throttle, t.drag_N);
  }
  // Without a trim the margin sits at its floor -10 (design.hpp): a bound, not a figure.
  std::cout << (r.open_loop.ok()
                    ? format("Margin %+.3f (limited by %s)\n", r.margin, r.limiting.c_str())
                    : "Margin -10, the floor: the aircraft does not trim\n");
  if (r.open_loop.ok() && options.requirements.sampled_loop_tolerance) {
    std::cout << format("Sampled loop at T = %.3g s: margin %+.3f (short period and phugoid zeta, "
                        "wn within %.3g %% of the continuous loop's)\n",
                        options.sample_time_s, r.evaluation.sampled_loop_margin,
                        100.0 * *options.requirements.sampled_loop_tolerance);
  }
  if (r.open_loop.ok() && options.requirements.throttle_reserve) {
    std::cout << format(
        "Throttle reserve: trim throttle %.3f leaves %.3f free below and %.3f "
        "above (required %.3g each side): margin %+.3f\n",
        r.evaluation.throttle, r.evaluation.throttle, 1.0 - r.evaluation.throttle,
        *options.requirements.throttle_reserve, r.evaluation.throttle_margin);
  }
  if (r.open_loop.ok() && options.requirements.elevator_reserve_rad) {
    const Trim& t = r.open_loop.trim.trim;
    std::cout << format(
        "Elevator reserve: trim elevator %.2f deg leaves %.2f deg of the %.0f deg "
        "travel (required %.3g deg): margin %+.3f\n",
        rad_to_deg(t.elevator_rad),
        rad_to_deg(r.open_loop.plant.limits.elevator_limit_rad - std::abs(t.elevator_rad)),
        rad_to_deg(r.open_loop.plant.limits.elevator_limit_rad),
        rad_to_deg(*options.requirements.elevator_reserve_rad), r.evaluation.elevator_margin);
  }
  std::cout << format("Search: %s + %s, %d evaluations, %.3f s: %s\n",
                      r.optimizer.algorithm.c_str(), r.optimizer.local.c_str(),
                      r.optimizer.evaluations, r.optimizer.time_s, r.optimizer.result_text.c_str());
}

// The airspeed in the command step (exact, per degree) and, with the auto-throttle, the speed
// loop's own step.
void print_speed_response(const SpeedResponse& v, double trim_speed_m_s) {
  if (!v.computed) return;
  std::cout << "Speed in the command step (exact): ";
  if (std::isfinite(v.peak_time_s)) {
    std::cout << format("largest change %+.2f m/s per deg at %.1f s, ",
                        v.peak_speed_change_m_s_per_deg, v.peak_time_s);
  }
  std::cout << format("final %+.2f m/s per deg", v.final_speed_change_m_s_per_deg);
  if (!v.speed_command) {
    std::cout << " (no auto-throttle: the attitude hold trades speed for the climb)";
  }
  std::cout << "\n";
  // The linear model holds while |dV| stays within the simulation's validity limit.
  const double fraction = LinearValidityLimits{}.speed_fraction;
  const double largest = std::abs(v.peak_speed_change_m_s_per_deg);
  if (largest > 0.0 && fraction * trim_speed_m_s / largest < 5.0) {
    std::cout << format("  the linear model holds for commands up to %.1f deg (|dV| <= %.0f %% of "
                        "%.0f m/s)\n",
                        fraction * trim_speed_m_s / largest, 100.0 * fraction, trim_speed_m_s);
  }
  if (v.speed_command && v.speed_step.computed && v.speed_step.reaches_command) {
    const CommandResponse& c = v.speed_step;
    std::cout << format("Speed step (exact, V_ref, auto-throttle): rise %.2f s, %.3g %% settling "
                        "%.2f s, overshoot %.1f %%\n",
                        c.rise_time_s, c.settling_band_pct, c.settling_time_s, c.overshoot_pct);
  }
}

// The command step: the exact linear figures and, when validated, the sampled, limited ones.
void print_command_steps(const DesignResult& r, const DesignOptions& options,
                         const ValidationResult* validation) {
  if (r.open_loop.ok() && options.controller.structure == ControllerStructure::pitch_attitude_pid) {
    const CommandResponse& c = r.closed_loop.command;
    const CommandResponseRequirement& q = options.requirements.command_response;
    const auto limit = [](const std::optional<double>& v, const char* unit) {
      return v ? format(" (<= %.3g ", *v) + unit + ")" : std::string();
    };
    if (c.computed && c.reaches_command) {
      std::cout << format("Command step (exact): rise %.2f s", c.rise_time_s)
                << limit(q.rise_time_s, "s")
                << format(", %.3g %% settling %.2f s", c.settling_band_pct, c.settling_time_s)
                << limit(q.settling_time_s, "s") << format(", overshoot %.1f %%", c.overshoot_pct)
                << limit(q.overshoot_pct, "%")
                << format(", elevator %.2f deg/deg", c.peak_elevator_per_command) << "\n";
    } else {
      std::cout << (std::isfinite(c.final_value)
                        ? format("Command step (exact): theta does not reach the command (final "
                                 "%.3g of it)\n",
                                 c.final_value)
                        : std::string("Command step (exact): theta does not reach the command (no "
                                      "steady state)\n"));
    }
  }
  if (validation && validation->step_response.available) {
    const TrackingCheck& s = validation->step_response.linear;
    if (s.reaches_command) {
      std::cout << format("Command step (sampled, limited, %.1f deg): rise %.2f s",
                          rad_to_deg(s.step_rad), s.theta.rise_time_s)
                << format(", settling %.2f s, overshoot %.1f %%", s.theta.settling_time_s,
                          s.theta.overshoot_pct)
                << "\n";
    }
    if (validation->step_response.throttle_saturated_fraction > 0.0) {
      std::cout << format(
          "  the auto-throttle sat on a throttle limit (idle or full) for %.0f %% "
          "of that step: the speed loop held nothing there (max |dV| %.1f m/s)\n",
          100.0 * validation->step_response.throttle_saturated_fraction,
          validation->step_response.linear_validity.max_speed_deviation_m_s);
    }
    const LinearValidity& v = validation->step_response.linear_validity;
    if (!v.within) {
      const bool after = std::isfinite(s.theta.settling_time_s) &&
                         v.first_exceeded_s > s.theta.settling_time_s;
      const LinearValidityLimits limits;
      std::cout << format("  that step leaves the linear model's range at t = %.1f s (",
                          v.first_exceeded_s)
                << (v.exceeded == "speed"
                        ? format("|dV| over %.0f %% of the trim speed",
                                 100.0 * limits.speed_fraction)
                        : format("|d alpha| over %.0f deg", rad_to_deg(limits.alpha_deviation_rad)))
                << ")"
                << (after ? std::string(", after theta settled: the figures above hold")
                          : format(": the figures after it are not the aircraft's (the nonlinear "
                                   "check flies %.1f deg)",
                                   rad_to_deg(validation->step_response.nonlinear.step_rad)))
                << "\n";
    }
  }
  if (r.open_loop.ok() && options.controller.structure == ControllerStructure::pitch_attitude_pid) {
    print_speed_response(r.closed_loop.speed, r.open_loop.point.speed_m_s);
  }
}

// Why no Level-1 design was found: the budget ran out, or none exists inside the bounds.
void print_infeasible(const DesignResult& r, const DesignOptions& options) {
  if (r.feasible) return;
  if (r.optimizer.evaluations >= options.max_evaluations) {
    std::cout << format(
        "No Level-1 design found: the evaluation budget (%d) ran out first, so a "
        "Level-1 point may still exist (raise --max-evals)\n",
        options.max_evaluations);
  } else {
    std::cout << "No Level-1 design inside the bounds: the best design is "
              << level_name(r.best_level) << "\n";
  }
  std::cout << "Failed requirement " << r.failed_requirement << ": " << r.failed_requirement_text
            << "\n";
}

void print_summary(const Problem& problem, const DesignResult& r, const DesignOptions& options,
                   const nlohmann::json& report, const ValidationResult* validation) {
  print_verdict(problem, r, options);
  print_qualities_table(r, options);
  print_design_and_trim(r, options);
  print_command_steps(r, options, validation);
  print_infeasible(r, options);
  print_command_response(std::cout, report);
  if (validation) {
    const ValidationResult& v = *validation;
    std::cout << "Validation: " << (v.passed ? "passed" : "FAILED") << "\n";
    std::cout << format(
        "  damping, simulated vs eigenvalues (tolerance %.3g %%): zeta_sp %.3g vs %.3g, "
        "zeta_ph %.3g vs %.3g\n",
        100.0 * v.tolerances.mode_relative, v.short_period.zeta_sim, v.short_period.zeta_eig,
        v.phugoid.zeta_sim, v.phugoid.zeta_eig);
    print_findings(v.sampled_loop.message);
    print_findings(v.nonlinear.message);
  }
}

// The command line's search options applied to the problem's design section, each checked.
void apply_design_options(const DesignCommand& command, Problem& problem) {
  if (command.objective)
    problem.design.objective = design_objective_from_string(*command.objective);
  if (command.algorithm) problem.design.algorithm = *command.algorithm;
  if (command.local) problem.design.local = *command.local;
  if (command.max_evaluations) {
    if (*command.max_evaluations < 1) {
      throw InputError(
          format("option --max-evals: must be >= 1 evaluation; got %d", *command.max_evaluations));
    }
    problem.design.max_evaluations = *command.max_evaluations;
  }
  if (command.seed) problem.design.seed = *command.seed;
  if (command.time_limit_s)
    problem.design.time_limit_s = checked_option("--time-limit", *command.time_limit_s, 1e-3, 1e6);
  if (command.fix_morphing && (command.fix_gains || problem.design.fix_gains)) {
    throw InputError(
        std::string("option --fix-morphing: cannot be combined with ") +
        (command.fix_gains ? "--fix-gains" : "design.fix_gains: true in the problem") +
        ": with both the morphing state and the gains fixed there is nothing to design "
        "(`morphfq simulate --lambda L --rho R --gains ...` flies a given design)");
  }
  if (command.fix_gains && problem.design.fix_morphing) {
    throw InputError(
        "option --fix-gains: cannot be combined with design.fix_morphing: true in the "
        "problem: with both fixed there is nothing to design");
  }
  if (command.fix_morphing) {
    const auto [lambda, rho] = parse_morphing(*command.fix_morphing);
    problem.flight_condition.lambda = lambda;
    problem.flight_condition.rho = rho;
    problem.design.fix_morphing = true;
  }
  if (command.fix_gains) problem.design.fix_gains = true;
}

int run(DesignCommand command, bool default_job) {
  if (command.report && !command.common.out_dir) command.common.out_dir = "morphfq-report";
  StageLog stages(command.common);
  prepare_out(command.common);
  Problem problem = load_problem(command.common);
  stages.done("loaded " + problem.source);
  apply_design_options(command, problem);

  DesignRun run = run_design(problem, !command.no_validation);
  const DesignOptions& options = run.options;
  const DesignResult& result = run.result;
  const std::optional<RobustDesignResult>& robust = run.robust;
  const std::optional<ValidationResult>& validation = run.validation;
  nlohmann::json& report = run.report;
  stages.done("searched (" + std::to_string(result.optimizer.evaluations) + " evaluations)" +
              (validation ? " and validated the design in the time domain" : " the design"));
  std::vector<std::string> written;
  std::string plot_note;
  if (command.common.out_dir && result.open_loop.ok()) {
    const std::string title =
        format("%s: theta/command of the design (category %s)", problem.name.c_str(),
               to_string(options.requirements.category).c_str());
    written = write_bode_plot(
        command.common,
        command_path(result.open_loop.model, options.controller, result.design.gains), report,
        options.requirements.category, title, plot_note);
  }
  if (command.common.out_dir) {
    write_output(command.common, "design.json", report.dump(2) + "\n");
    if (command.report) {
      write_output(command.common, "report.html", html_report(html_report_input(problem, report)));
    }
    written = finish_out(command.common);
  }
  if (command.common.json) {
    print_json(report);
  } else if (!command.common.quiet) {
    print_summary(problem, result, options, report, validation ? &*validation : nullptr);
    if (robust) {
      std::cout << format(
          "Robust design over %d %s scenarios (k = %g): nominal margin %+.3f, "
          "worst-scenario margin %+.3f (scenario %d)\n",
          robust->scenarios, to_string(robust->set).c_str(), robust->k, robust->nominal_margin,
          robust->worst_margin, robust->worst_scenario);
    }
    for (const std::string& f : written) std::cout << "wrote " << f << "\n";
    if (!plot_note.empty()) std::cout << plot_note << "\n";
    if (default_job) {
      std::cout << "\n(morphfq --help lists the commands: fit, analyze, map, design, simulate, "
                   "schedule, robust, pareto, loes, report, bench)\n";
    }
  }
  const bool met = result.feasible && (!validation || validation->passed);
  return verdict_exit_code(met);
}

}  // namespace

void register_design(CLI::App& app, int& exit_code) {
  auto command = std::make_shared<DesignCommand>();
  CLI::App* sub = app.add_subcommand(
      "design",
      "Search morphing state and gains for Level-1 flying qualities (NLopt), then validate");
  add_common_options(*sub, command->common);
  sub->add_option(
      "--objective", command->objective,
      "max_margin (default), min_drag, min_power (power required D V / eta) or min_effort");
  // The help lists what design.cpp accepts, so the two cannot drift apart.
  const auto join = [](const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
    return text;
  };
  sub->add_option(
      "--algorithm", command->algorithm,
      "Global NLopt algorithm (default GN_DIRECT_L): " + join(global_algorithm_names()));
  sub->add_option("--local", command->local,
                  "Local polish (default LN_COBYLA): " + join(local_algorithm_names()));
  sub->add_option("--max-evals", command->max_evaluations, "Evaluation budget, both phases");
  sub->add_option("--time-limit", command->time_limit_s, "Wall-time budget, s");
  sub->add_option("--seed", command->seed, "Random seed (same seed, same result)");
  sub->add_option("--fix-morphing", command->fix_morphing,
                  "L,R: design the gains only, at lambda = L, rho = R");
  sub->add_flag("--fix-gains", command->fix_gains,
                "Design the morphing state only, with the problem's controller gains");
  sub->add_flag("--no-validation", command->no_validation, "Skip the time-domain validation");
  sub->add_flag(
      "--report", command->report,
      "Also write report.html, the HTML design report (into --out, default morphfq-report)");
  sub->callback([command, &exit_code] { exit_code = run(*command, false); });
}

int run_default_job(const CommonOptions& options) {
  DesignCommand command;
  command.common = options;
  return run(command, true);
}

}  // namespace morphfq::cli
