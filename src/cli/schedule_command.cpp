// morphfq schedule: morphing schedule synthesis over the flight envelope (docs/schedule.md).
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <tuple>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/overrides.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/gnuplot.hpp"
#include "morphfq/io/mat_export.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/report/schedule_report.hpp"
#include "morphfq/robust/robust_design.hpp"
#include "morphfq/schedule/pinned_bounds.hpp"
#include "morphfq/schedule/schedule.hpp"
#include "morphfq/schedule/schedule_benefit.hpp"
#include "morphfq/schedule/single_point_check.hpp"

namespace morphfq::cli {

namespace {

// The benefit plot's title: the problem, the points only morphing makes Level 1 (when any),
// and the drag line, one per line.
std::string benefit_title(const std::string& problem_name, const EnvelopeBenefit& grid) {
  std::string title = problem_name + ": ";
  if (grid.enabling_points > 0) {
    title += "only the morphed aircraft meets every requirement at " +
             std::to_string(grid.enabling_points) + " of " + std::to_string(grid.points.size()) +
             " grid points\n";
  }
  return title + grid.note;
}

struct ScheduleCommand {
  CommonOptions common;
  std::optional<std::string> grid;
  int jobs = 1;
  std::optional<int> fit_degree;
  std::optional<int> refine;
  std::optional<int> repair_rounds;
  std::optional<double> transition_altitude_m;
  bool independent = false;
  bool no_transition = false;
};

// "NV,NH" with each count in [1, 101].
std::pair<int, int> parse_grid(const std::string& text) {
  const auto fail = [&text](const std::string& rule) {
    throw InputError("--grid: " + rule + " (got '" + text + "')");
  };
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) fail("expected NV,NH: speed and altitude point counts, e.g. 9,5");
  const auto count = [&](const std::string& part) {
    errno = 0;
    char* end = nullptr;
    const long value = std::strtol(part.c_str(), &end, 10);
    if (part.empty() || *end != '\0' || errno != 0)
      fail("expected NV,NH as two integers, e.g. 9,5");
    if (value < 1 || value > 101) fail("each count must lie in [1, 101]");
    return static_cast<int>(value);
  };
  return {count(text.substr(0, comma)), count(text.substr(comma + 1))};
}

std::string gains_text(const DesignPoint& p, const ScheduleFit& fit) {
  std::string s;
  for (const ScheduledQuantity& q : fit.quantities) {
    if (q.name == "lambda" || q.name == "rho") continue;
    s += (s.empty() ? "" : " ") + q.name + format("=%.3f", scheduled_value(p, q.name));
  }
  return s;
}

// "gains at a box bound of the search (the optimum may lie beyond): Ki at its upper bound 20 at
// 4 of 45 grid points", "gains at a sign bound (...): Kd at its lower bound 0 at 26 of 45 grid
// points", both joined by "; ", or "no designed gain at a bound of the search".
std::string pinned_text(const ScheduleResult& r) {
  std::string box, sign;
  for (const PinnedBound& b : pinned_bounds(r)) {
    std::string& s = b.sign_bound ? sign : box;
    s += (s.empty() ? "" : "; ") + b.gain +
         format(" at its %s bound %g", b.upper ? "upper" : "lower", b.bound) +
         format(" at %d of %zu grid points", b.points, r.points.size());
  }
  if (box.empty() && sign.empty()) return "no designed gain at a bound of the search";
  std::string text;
  if (!box.empty()) text = "gains at a box bound of the search (the optimum may lie beyond): " + box;
  if (!sign.empty()) {
    text += (text.empty() ? "" : "; ") +
            std::string("gains at a sign bound (0: that feedback path off, a wider box cannot "
                        "help, past it the feedback reverses sign): ") +
            sign;
  }
  return text;
}

void print_grid(const ScheduleResult& r, const ScheduleOptions& o, const Problem& problem) {
  std::cout << format(
      "Morphing schedule of %s over %.0f-%.0f m/s x %.0f-%.0f m (%d x %d grid, %s, smoothness "
      "%.3g)\n",
      problem.name.c_str(), o.envelope.speed_min_m_s, o.envelope.speed_max_m_s,
      o.envelope.altitude_min_m, o.envelope.altitude_max_m, o.envelope.speed_points,
      o.envelope.altitude_points, o.continuation ? "continuation" : "independent designs",
      o.envelope.smoothness_weight);
  TextTable table(
      {"V (m/s)", "h (m)", "cat", "level", "margin", "lambda", "rho", "gains", "start", "evals"});
  for (const SchedulePoint& p : r.points) {
    table.add_row({format("%.1f", p.speed_m_s), format("%.0f", p.altitude_m), to_string(p.category),
                   std::to_string(p.level) + (p.feasible ? "" : " (" + p.failed_requirement + ")"),
                   std::isfinite(p.margin) ? format("%.3f", p.margin) : std::string("-"),
                   format("%.3f", p.design.lambda), format("%.3f", p.design.rho),
                   gains_text(p.design, r.fit), p.start, std::to_string(p.evaluations)});
  }
  table.print(std::cout);
  std::cout << format("%d of %zu grid points Level 1 (%d evaluations, %.2f s, %d thread%s)\n",
                      r.feasible_points(), r.points.size(), r.evaluations, r.design_time_s,
                      r.threads, r.threads == 1 ? "" : "s");
  std::cout << pinned_text(r) << "\n";
  for (const SchedulePoint& p : r.points) {
    if (!p.feasible) {
      std::cout << format("  no Level-1 design at %.1f m/s, %.0f m: best Level %d; misses %s: ",
                          p.speed_m_s, p.altitude_m, p.level, p.failed_requirement.c_str())
                << p.failed_requirement_text << "\n";
    }
  }
}

void print_fit(const ScheduleFit& fit) {
  std::string terms;
  for (const std::string& t : fit.terms) terms += (terms.empty() ? "" : ", ") + t;
  std::cout << format(
      "\nFitted schedule: degree-%d polynomials (terms %s) in v = (V - %.4g)/%.4g and "
      "h = (altitude - %.4g)/%.4g, fitted to %d Level-1 grid point%s\n",
      fit.degree, terms.c_str(), fit.speed_offset_m_s, fit.speed_scale_m_s, fit.altitude_offset_m,
      fit.altitude_scale_m, fit.points_used, fit.points_used == 1 ? "" : "s");
  TextTable table({"quantity", "RMSE", "max residual", "at V (m/s)", "at h (m)"});
  for (std::size_t k = 0; k < fit.surfaces.size(); ++k) {
    table.add_row({fit.quantities[k].name, format("%.4g", fit.surfaces[k].rmse),
                   format("%.4g", fit.surfaces[k].max_residual),
                   format("%.1f", fit.max_residual_speed_m_s[k]),
                   format("%.0f", fit.max_residual_altitude_m[k])});
  }
  table.print(std::cout);
  if (fit.form == ScheduleForm::bilinear) {
    std::cout
        << "The schedule flown and verified: the grid designs interpolated bilinearly in each cell "
           "(envelope.schedule: bilinear; the table: schedule_table.csv); the polynomials above "
           "are for comparison\n";
  }
}

// The verification repair's line, when it ran (verification_repair.hpp).
void print_repair(const ScheduleRepair& repair, const Verification& v) {
  if (!repair.ran()) return;
  if (repair.rounds == 0) {
    std::cout << format("Repair: no re-design of the failing points' cell corners improved the "
                        "verification (%d evaluations, %.2f s)\n",
                        repair.evaluations, repair.time_s);
    return;
  }
  std::cout << format("Repair: the gains of %d grid design%s re-designed in %d round",
                      repair.points, repair.points == 1 ? "" : "s", repair.rounds)
            << (repair.rounds == 1 ? "" : "s")
            << format(" (%d evaluations, %.2f s): ", repair.evaluations, repair.time_s)
            << format("%d -> %d verification points below the requirement, ",
                      repair.failures_before, v.failures)
            << format("smallest margin %.3f -> %.3f\n", repair.min_margin_before, v.min_margin);
}

void print_verification(const Verification& v, bool verbose) {
  std::cout << format(
      "\nVerification of the fitted schedule at %zu point%s (each cell split %d x %d): %d below "
      "Level 1",
      v.points.size(), v.points.size() == 1 ? "" : "s", v.refinement, v.refinement, v.failures);
  if (v.min_margin_index >= 0) {
    const VerificationPoint& p = v.points[static_cast<std::size_t>(v.min_margin_index)];
    std::cout << format("; smallest margin %.3f at %.1f m/s, %.0f m", v.min_margin, p.speed_m_s,
                        p.altitude_m);
  }
  std::cout << format("; %d point%s clamped into the bounds\n", v.clamped_points,
                      v.clamped_points == 1 ? "" : "s");
  for (const VerificationPoint& p : v.points) {
    if (!p.feasible) {
      std::cout << format("  %.2f m/s, %.0f m: Level %d, misses %s: ", p.speed_m_s, p.altitude_m,
                          p.level, p.requirement.c_str())
                << p.requirement_text << "\n";
    } else if (verbose && !p.clamped.empty()) {
      std::cout << format("  %.2f m/s, %.0f m: clamped", p.speed_m_s, p.altitude_m);
      for (const std::string& q : p.clamped) std::cout << " " << q;
      std::cout << "\n";
    }
  }
}

void print_transition(const TransitionResult& t, const ScheduleOptions& o) {
  std::cout << "\nTransition: ";
  if (!t.ran) {
    std::cout << t.message << "\n";
    return;
  }
  std::cout
      << format("%.1f -> %.1f m/s at %.0f m, ", t.speed_start_m_s, t.speed_end_m_s, t.altitude_m)
      << format("%.2f m/s^2 speed ramp, morphing rate limit %.3g 1/s, %.0f s: ",
                o.transition.acceleration_m_s2, o.envelope.morphing_rate_limit_1_s, t.duration_s)
      << to_string(t.status) << (t.diverged() ? " (" + t.message + ")" : "") << "\n"
      << format("  max |alpha - alpha_trim(V)| %.3f deg (tolerance %.2f), max |q| %.3f deg/s, ",
                rad_to_deg(t.max_alpha_deviation_rad), rad_to_deg(o.transition.alpha_tolerance_rad),
                rad_to_deg(t.max_abs_q_rad_s))
      << format("final speed error %.3f m/s (tolerance %.2f)\n", t.final_speed_error_m_s,
                o.transition.final_speed_tolerance_m_s)
      << format("  max morphing rates: lambda %.3f 1/s, rho %.3f 1/s; ", t.max_lambda_rate_1_s,
                t.max_rho_rate_1_s)
      << format("elevator saturated %.1f %%, throttle saturated %.1f %% of the samples: ",
                100.0 * t.elevator_saturated_fraction, 100.0 * t.throttle_saturated_fraction)
      << (t.passed ? "passed" : "FAILED") << "\n";
}

void print_single_point_check(const SinglePointCheck& single, const ScheduleOptions& o) {
  std::cout << "\nSingle-point check (" << format("%.2f s", single.time_s)
            << "; single: the same margin reserve as the grid designs, reserve cost: against a "
               "design without it):\n";
  TextTable check({"V (m/s)", "h (m)", "grid lambda", "grid rho", "grid", "single lambda",
                   "single rho", "single", "excess", "verdict", "reserve cost"});
  const char* unit = o.design.objective == DesignObjective::min_power ? " W" : " N";
  const auto figure = [unit](bool feasible, double value) {
    return feasible && std::isfinite(value) ? format("%.1f", value) + unit
                                            : std::string("no Level 1");
  };
  const auto percent = [](double value) {
    return std::isfinite(value) ? format("%+.2f %%", value) : std::string("-");
  };
  for (const SinglePointComparison& c : single.points) {
    check.add_row({format("%.1f", c.speed_m_s), format("%.0f", c.altitude_m),
                   format("%.3f", c.grid.lambda), format("%.3f", c.grid.rho),
                   figure(c.grid_feasible, c.grid_objective), format("%.3f", c.single.lambda),
                   format("%.3f", c.single.rho), figure(c.single_feasible, c.single_objective),
                   percent(c.excess_pct), c.passed ? "ok" : "WORSE", percent(c.reserve_cost_pct)});
  }
  check.print(std::cout);
}

void print_text(const ScheduleResult& r, const ScheduleOptions& o, const Problem& problem,
                bool verbose, const SinglePointCheck& single) {
  print_grid(r, o, problem);
  if (!r.fit.ok) {
    std::cout << "No schedule fit: " << r.fit.message << "\n";
    return;
  }
  print_fit(r.fit);
  print_verification(r.verification, verbose);
  print_repair(r.repair, r.verification);
  if (o.transition.enabled) print_transition(r.transition, o);
  if (single.ran) print_single_point_check(single, o);
  const bool passed = r.passed() && single.passed();
  std::cout << "\n"
            << (passed ? "Schedule holds Level 1 over the envelope: " : "Requirement not met: ")
            << r.summary() << "\n";
  if (single.ran) std::cout << "Single-point check: " << single.summary() << "\n";
}

// The problem's schedule options with the command line's grid, jobs, fit degree, refinement
// and transition settings.
ScheduleOptions command_options(const ScheduleCommand& command, const Problem& problem) {
  ScheduleOptions options = schedule_options_from_problem(problem);
  if (command.grid) {
    const auto [speeds, altitudes] = parse_grid(*command.grid);
    options.envelope.speed_points = speeds;
    options.envelope.altitude_points = altitudes;
  }
  const auto check_count = [](const char* option, int value, int lo, int hi) {
    if (value < lo || value > hi) {
      throw InputError(std::string(option) + ": must lie in [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "] (got " + std::to_string(value) + ")");
    }
    return value;
  };
  options.threads = check_count("--jobs", command.jobs, 1, 256);
  if (command.fit_degree)
    options.fit_degree = check_count("--fit-degree", *command.fit_degree, 0, 6);
  if (command.refine)
    options.verification_refinement = check_count("--refine", *command.refine, 1, 20);
  if (command.repair_rounds)
    options.repair_rounds = check_count("--repair-rounds", *command.repair_rounds, 0, 10);
  if (command.transition_altitude_m) {
    options.transition.altitude_m =
        checked_option("--transition-altitude", *command.transition_altitude_m,
                       options.envelope.altitude_min_m, options.envelope.altitude_max_m);
  }
  options.continuation = !command.independent;
  options.transition.enabled = !command.no_transition;
  validate(options);
  return options;
}

// schedule.csv, schedule_fit.csv, schedule_table.csv (bilinear), verification.csv,
// transition.csv and schedule.mat; returns the written paths.
std::vector<std::string> write_tables(const CommonOptions& common, const ScheduleResult& result,
                                      const ScheduleBenefit& benefit) {
  std::vector<std::string> written;
  written.push_back(
      write_output(common, "schedule.csv", schedule_points_csv(result, &benefit.grid)));
  written.push_back(write_output(common, "schedule_fit.csv", schedule_fit_csv(result.fit)));
  if (result.fit.ok && result.fit.form == ScheduleForm::bilinear) {
    written.push_back(write_output(common, "schedule_table.csv", schedule_table_csv(result.fit)));
  }
  written.push_back(
      write_output(common, "verification.csv", verification_csv(result, &benefit.verification)));
  if (result.transition.ran) {
    written.push_back(write_output(common, "transition.csv", transition_csv(result.transition)));
  }
  common.output->guard("schedule.mat");  // before the MAT writer renames it into place
  write_schedule_mat(staged_path(common, "schedule.mat"), result);
  written.push_back(common.output->adopt("schedule.mat"));
  return written;
}

// schedule.png/svg, benefit.png/svg and transition.png/svg (needs gnuplot).
std::vector<std::string> write_schedule_plots(const CommonOptions& common, const Problem& problem,
                                              const ScheduleResult& result,
                                              const ScheduleBenefit& benefit) {
  std::vector<std::string> written;
  const auto add = [&written](const std::vector<std::string>& files) {
    written.insert(written.end(), files.begin(), files.end());
  };
  // The plot tables are the CSVs' data in gnuplot's layout: scratch, not report files.
  const std::string grid =
      write_plot_data(common, "schedule_grid.dat", schedule_grid_plot_data(result));
  const std::string fit =
      write_plot_data(common, "schedule_fit.dat", schedule_fit_plot_data(result));
  const std::string verify =
      write_plot_data(common, "schedule_verification.dat", schedule_verification_plot_data(result));
  const std::string title =
      problem.name +
      ": morphing schedule over the envelope (lines: the schedule flown, points: grid designs)";
  add(write_plots(common, schedule_gnuplot_script(result, grid, fit, verify, title), "schedule",
                  1200, 900));
  if (benefit.grid.comparable_points > 0) {
    const std::string data =
        write_plot_data(common, "benefit.dat", benefit_plot_data(benefit, result));
    add(write_plots(common,
                    benefit_gnuplot_script(data, benefit_title(problem.name, benefit.grid), result),
                    "benefit", 1000, 600));
  }
  // A transition that could not start has no samples: nothing to plot.
  if (result.transition.ran && result.transition.history.size() > 1) {
    const std::string csv = staged_path(common, "transition.csv");
    const std::string transition_title =
        problem.name + format(": transition %.4g -> %.4g m/s at %.4g m along the schedule",
                              result.transition.speed_start_m_s, result.transition.speed_end_m_s,
                              result.transition.altitude_m);
    add(write_plots(common, transition_gnuplot_script(result.transition, csv, transition_title),
                    "transition", 1200, 900));
  }
  return written;
}

int run(ScheduleCommand command) {
  if (!command.common.out_dir) command.common.out_dir = "morphfq-schedule";
  StageLog stages(command.common);
  prepare_out(command.common);
  const Problem problem = load_problem(command.common);
  stages.done("loaded " + problem.source);
  ScheduleOptions options = command_options(command, problem);

  const AircraftModel model = AircraftModel::from_problem(problem);
  // design.robust: every grid point's search maximises the worst margin over the scenarios.
  options.design.scenarios = scenario_models(problem, model);
  const int total = options.envelope.speed_points * options.envelope.altitude_points;
  Progress progress("schedule: grid points", total, command.common.quiet);
  options.progress = [&progress](int done, int) { progress.update(done); };
  const ScheduleResult result = synthesize_schedule(model, options);
  progress.finish();
  stages.done(format("designed %zu grid points (%d evaluations, %d thread%s)", result.points.size(),
                     result.evaluations, result.threads, result.threads == 1 ? "" : "s"),
              result.design_time_s);
  stages.done("fitted the schedule", result.fit_time_s);
  stages.done(
      format("verified the fitted schedule at %zu points", result.verification.points.size()),
      result.verification_time_s);
  if (result.transition.ran) stages.done("flew the transition", result.transition_time_s);
  // What morphing buys: the scheduled shape against the unmorphed aircraft with its own gains.
  const ScheduleBenefit benefit = schedule_benefit(model, options, result);
  stages.done("compared with the unmorphed aircraft");
  // min_drag / min_power: the grid designs against independent single-point designs.
  const SinglePointCheck single = check_single_point(model, options, result);
  if (single.ran)
    stages.done("checked the grid designs against single-point designs", single.time_s);
  const bool passed = result.passed() && single.passed();

  nlohmann::json report = schedule_json(result, options);
  report["benefit"] = schedule_benefit_json(benefit);
  report["single_point_check"] = single_point_check_json(single);
  report["passed"] = passed;
  std::vector<std::string> written = write_tables(command.common, result, benefit);
  std::string plot_note;
  if (gnuplot_available()) {
    for (const std::string& f : write_schedule_plots(command.common, problem, result, benefit))
      written.push_back(f);
  } else {
    plot_note =
        "gnuplot is not installed: wrote the tables only (apt-get install gnuplot-nox for the "
        "plots)";
  }
  written.push_back((std::filesystem::path(*command.common.out_dir) / "schedule.json").string());
  report["files"] = written;
  if (!plot_note.empty()) report["note"] = plot_note;
  write_output(command.common, "schedule.json", report.dump(2) + "\n");
  written = finish_out(command.common);
  stages.done("wrote the tables and plots");

  if (command.common.json) {
    print_json(report);
  } else if (!command.common.quiet) {
    print_text(result, options, problem, command.common.verbose, single);
    for (const auto& [where, e] :
         {std::pair{"grid", &benefit.grid}, std::pair{"verification", &benefit.verification}}) {
      std::cout << "Benefit at the " << where << " points: ";
      if (!e->enabling_note.empty()) std::cout << e->enabling_note << "; ";
      std::cout << e->note << "\n";
    }
    if (!plot_note.empty()) std::cout << plot_note << "\n";
    for (const std::string& f : written) std::cout << "wrote " << f << "\n";
  }
  return verdict_exit_code(passed);
}

}  // namespace

void register_schedule(CLI::App& app, int& exit_code) {
  auto command = std::make_shared<ScheduleCommand>();
  CLI::App* sub =
      app.add_subcommand("schedule",
                         "Morphing schedule over the flight envelope: designs on a (V, h) grid by "
                         "continuation, a fitted "
                         "schedule, its off-grid verification and a transition flown along it");
  add_common_options(*sub, command->common);
  sub->add_option("--grid", command->grid,
                  "Grid points NV,NH in speed and altitude (each 1..101; default: the problem's "
                  "envelope.grid, 9,5)");
  sub->add_option("--jobs", command->jobs,
                  "Worker threads for the grid designs and the verification (1..256, default 1); "
                  "the result does not depend on it");
  sub->add_option("--fit-degree", command->fit_degree,
                  "Total degree of the fitted polynomials in normalised V and h (0..6, default 2)");
  sub->add_option("--refine", command->refine,
                  "Verification grid: intervals per grid cell side (1..20, default 2: grid points, "
                  "edge and cell midpoints)");
  sub->add_option("--repair-rounds", command->repair_rounds,
                  "Verification repair of a bilinear schedule: at most this many rounds of "
                  "re-designing the gains around failing verification points (0..10, default 3; "
                  "0: off)");
  sub->add_option("--transition-altitude", command->transition_altitude_m,
                  "Altitude of the transition, m (default: the grid altitude nearest mid-range)");
  sub->add_flag(
      "--independent", command->independent,
      "Design every grid point from scratch without the smoothness term (for comparison)");
  sub->add_flag("--no-transition", command->no_transition, "Skip the transition simulation");
  sub->callback([command, &exit_code] { exit_code = run(*command); });
}

}  // namespace morphfq::cli
