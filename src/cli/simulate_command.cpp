// morphfq simulate: the sampled, limited control loop flown on the linear (or nonlinear)
// aircraft, against the open loop; CSV time histories, plots and a JSON summary.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "cli/design_input.hpp"
#include "cli/overrides.hpp"
#include "morphfq/control/design.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/core/units.hpp"
#include "morphfq/io/gnuplot.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/report/design_report.hpp"
#include "morphfq/report/simulation_report.hpp"
#include "morphfq/simulation/linear_validity.hpp"
#include "morphfq/simulation/simulation.hpp"

namespace morphfq::cli {

namespace {

struct SimulateCommand {
  CommonOptions common;
  std::optional<std::string> design_file, gains, scenario;
  std::optional<double> lambda, rho, duration_s, sample_time_s;
  bool nonlinear = false;
};

std::string history_csv(const SimulationResult& closed, const SimulationResult& open) {
  std::ostringstream out;
  out << "t_s,V_m_s,alpha_deg,q_deg_s,theta_deg,elevator_deg,throttle,nz_g,theta_ref_deg,"
         "open_V_m_s,open_alpha_deg,open_q_deg_s,open_theta_deg,open_nz_g\n";
  const TimeHistory& h = closed.history;
  const TimeHistory& o = open.history;
  const TrimReference& r = closed.trim;
  for (std::size_t k = 0; k < h.size(); ++k) {
    out << format("%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", h.t[k], r.speed_m_s + h.V[k],
                  rad_to_deg(r.alpha_rad + h.alpha[k]), rad_to_deg(h.q[k]),
                  rad_to_deg(r.theta_rad + h.theta[k]), rad_to_deg(r.elevator_rad + h.elevator[k]),
                  r.throttle + h.throttle[k], r.load_factor + h.nz[k],
                  rad_to_deg(r.theta_rad + h.theta_ref[k]));
    if (k < o.size()) {
      out << format(",%.6f,%.6f,%.6f,%.6f,%.6f", r.speed_m_s + o.V[k],
                    rad_to_deg(r.alpha_rad + o.alpha[k]), rad_to_deg(o.q[k]),
                    rad_to_deg(r.theta_rad + o.theta[k]), r.load_factor + o.nz[k]);
    } else {
      out << ",,,,,";
    }
    out << "\n";
  }
  return out.str();
}

// What the elevator panel needs: the absolute elevator's range over the run and its limit.
struct ElevatorScale {
  double lowest_deg = 0.0, highest_deg = 0.0;  ///< absolute elevator, closed loop
  double limit_deg = 25.0;                     ///< |de| <= limit
};

// The six panels over the whole run and, when the run is long, two more over its first
// seconds (the short-period transient of a step, doublet or gust). Keys sit below the
// panels, off the curves; the elevator panel is scaled to the data and draws the travel
// limits only when the elevator comes within a third of them.
std::string plot_script(const std::string& csv, const std::string& title, const ElevatorScale& e,
                        double zoom_s) {
  std::ostringstream s;
  s << "set datafile separator ','\nset grid\nset key outside bottom center horizontal font ',8'\n"
    << "set multiplot layout " << (zoom_s > 0.0 ? 4 : 3) << ",2 title \"" << gnuplot_escape(title)
    << "\"\nset xlabel 't (s)'\n";
  const auto panels = [&](const std::string& range) {
    s << "set xrange " << range << "\n";
    s << "set ylabel 'V (m/s)'\nplot '" << csv
      << "' using 1:2 with lines lw 2 title 'closed loop', '' using 1:10 "
      << "with lines dt 2 title 'open loop'\n";
    s << "set ylabel '{/Symbol a} (deg)'\nplot '" << csv
      << "' using 1:3 with lines lw 2 title 'closed loop', '' "
      << "using 1:11 with lines dt 2 title 'open loop'\n";
  };
  panels("[*:*]");
  s << "set ylabel 'q (deg/s)'\nplot '" << csv
    << "' using 1:4 with lines lw 2 title 'closed loop', '' using 1:12 "
    << "with lines dt 2 title 'open loop'\n";
  s << "set ylabel '{/Symbol q} (deg)'\nplot '" << csv
    << "' using 1:5 with lines lw 2 title 'closed loop', '' "
    << "using 1:13 with lines dt 2 title 'open loop', '' using 1:9 with lines lc rgb 'black' dt 3 "
       "title "
    << "'{/Symbol q}_{ref}'\n";
  // The elevator: the data's range with 10 % padding (at least 0.2 deg), widened to the
  // limits when the elevator uses more than two thirds of its travel.
  const bool near_limit =
      std::max(std::abs(e.lowest_deg), std::abs(e.highest_deg)) > e.limit_deg * 2.0 / 3.0;
  const double pad = std::max(0.1 * (e.highest_deg - e.lowest_deg), 0.2);
  const double lo = near_limit ? -e.limit_deg - 1.0 : e.lowest_deg - pad;
  const double hi = near_limit ? e.limit_deg + 1.0 : e.highest_deg + pad;
  s << "set ylabel 'elevator (deg)'\nset yrange [" << lo << ":" << hi << "]\nplot '" << csv
    << "' using 1:6 with lines lw 2 title 'elevator'";
  if (near_limit) {
    s << ", " << e.limit_deg << " with lines lc rgb 'red' dt 3 title 'travel limit', "
      << -e.limit_deg << " with lines lc rgb 'red' dt 3 notitle";
  } else {
    s << format(", NaN with lines lc rgb 'red' dt 3 title 'travel limit ±%.3g deg: off scale'",
                e.limit_deg);
  }
  s << "\nset autoscale y\n";
  s << "set ylabel 'n_z (g)'\nplot '" << csv
    << "' using 1:8 with lines lw 2 title 'closed loop', '' using 1:14 "
    << "with lines dt 2 title 'open loop'\n";
  if (zoom_s > 0.0) {
    s << format("set xrange [0:%.4g]\n", zoom_s)
      << format("set ylabel '{/Symbol a} (deg), first %.3g s'\n", zoom_s) << "plot '" << csv
      << "' using 1:3 with lines lw 2 title 'closed loop', '' using 1:11 with lines dt 2 title "
         "'open loop'\n"
      << format("set ylabel 'q (deg/s), first %.3g s'\n", zoom_s) << "plot '" << csv
      << "' using 1:4 with lines lw 2 title 'closed loop', '' using 1:12 with lines dt 2 title "
         "'open loop'\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

// The short window: 10 s after the event ends (the short period has long settled by then),
// drawn only when the run is more than twice as long.
double zoom_window_s(const SimulationSpec& spec) {
  double event_s = 0.0;
  if (spec.scenario == Scenario::elevator_doublet) event_s = 2.0 * spec.doublet_half_period_s;
  if (spec.scenario == Scenario::vertical_gust) event_s = spec.gust_duration_s;
  const double window = event_s + 10.0;
  return spec.duration_s > 2.0 * window ? window : 0.0;
}

// The command line's scenario, duration and sample time applied to the problem, and the
// design options checked against each other (one design source, the morphing state whole).
void apply_simulate_options(const SimulateCommand& command, Problem& problem) {
  if (command.scenario) problem.simulation.scenario = scenario_from_string(*command.scenario);
  if (command.duration_s)
    problem.simulation.duration_s = checked_option("--duration", *command.duration_s, 1e-3, 3600.0);
  if (command.sample_time_s)
    problem.simulation.sample_time_s =
        checked_option("--sample-time", *command.sample_time_s, 1e-4, 1.0);
  if (problem.simulation.integration_step_s > problem.simulation.sample_time_s) {
    problem.simulation.integration_step_s = problem.simulation.sample_time_s;
  }
  if (command.design_file && (command.gains || command.lambda || command.rho)) {
    throw InputError("--design cannot be combined with --lambda, --rho or --gains");
  }
  if ((command.lambda || command.rho) && !command.gains) {
    throw InputError(
        std::string("option ") + (command.lambda ? "--lambda" : "--rho") +
        ": needs --gains (without them the design is searched, morphing state included)");
  }
  if (command.gains && bool(command.lambda) != bool(command.rho)) {
    throw InputError(std::string("option ") + (command.lambda ? "--lambda" : "--rho") + ": give " +
                     (command.lambda ? "--rho" : "--lambda") +
                     " too: the morphing state is the pair (lambda, rho), and half of it would "
                     "silently come from the problem file");
  }
}

// The design to fly and where it came from.
struct FlownDesign {
  DesignPoint point;
  std::string source;  ///< "design file F", "command line" or "morphfq design of the problem"
};

// The design from the file (whose control law replaces the problem's), from the command line,
// or designed first as `morphfq design` would.
FlownDesign flown_design(const SimulateCommand& command, const AircraftModel& model,
                         Problem& problem, StageLog& stages) {
  FlownDesign flown{
      {problem.flight_condition.lambda, problem.flight_condition.rho, problem.controller.gains},
      ""};
  if (command.design_file) {
    const DesignFile file = read_design_file(*command.design_file, problem.controller);
    flown.point = file.point;
    problem.controller = file.controller;
    flown.source = "design file " + *command.design_file;
  } else if (command.gains) {
    if (command.lambda) flown.point.lambda = checked_option("--lambda", *command.lambda, 0.0, 1.0);
    if (command.rho) flown.point.rho = checked_option("--rho", *command.rho, 0.0, 1.0);
    flown.point.gains = parse_gains(*command.gains, flown.point.gains);
    flown.source = "command line";
  } else {
    const OperatingPoint point = make_operating_point(problem.flight_condition);
    const DesignResult result =
        design_controller(model, point, design_options_from_problem(problem));
    if (!result.feasible) throw InfeasibleError("no design to simulate: " + result.message);
    flown.point = result.design;
    flown.source = "morphfq design of the problem";
    stages.done("designed the controller (" + std::to_string(result.optimizer.evaluations) +
                " evaluations)");
  }
  return flown;
}

// The closed loop with the design's gains and the open loop (zero gains), on the same plant.
struct SimulationRuns {
  SimulationResult closed, open;
  /// Where a linear run left the range its model holds in (empty for the nonlinear plant).
  std::optional<LinearValidity> closed_validity, open_validity;
};

SimulationRuns fly_closed_and_open_loop(const OpenLoopResult& open, const Problem& problem,
                                        const Gains& gains, PlantModel plant, bool quiet) {
  const SimulationOptions options = simulation_options(problem);
  Progress progress("simulate", 2, quiet);
  SimulationRuns runs;
  runs.closed = simulate(make_simulation_setup(open, problem.controller, gains), options, plant);
  progress.update(1);
  runs.open = simulate(make_simulation_setup(open, problem.controller, Gains{}), options, plant);
  progress.update(2);
  progress.finish();
  if (plant == PlantModel::linear) {
    runs.closed_validity = check_linear_validity(runs.closed);
    runs.open_validity = check_linear_validity(runs.open);
  }
  return runs;
}

// The absolute elevator's range over the closed-loop run, trim included, and its limit.
ElevatorScale elevator_scale(const SimulationResult& closed, double position_limit_rad) {
  ElevatorScale scale;
  scale.limit_deg = rad_to_deg(position_limit_rad);
  scale.lowest_deg = scale.highest_deg = rad_to_deg(closed.trim.elevator_rad);
  for (double de : closed.history.elevator) {
    scale.lowest_deg = std::min(scale.lowest_deg, rad_to_deg(closed.trim.elevator_rad + de));
    scale.highest_deg = std::max(scale.highest_deg, rad_to_deg(closed.trim.elevator_rad + de));
  }
  return scale;
}

// simulation.csv and the plots (or, without gnuplot, a note in the report); returns the files.
std::vector<std::string> write_histories_and_plots(const CommonOptions& common,
                                                   const Problem& problem, PlantModel plant,
                                                   const SimulationRuns& runs,
                                                   nlohmann::json& report) {
  std::vector<std::string> files;
  files.push_back(write_output(common, "simulation.csv", history_csv(runs.closed, runs.open)));
  if (gnuplot_available()) {
    const std::string csv = staged_path(common, "simulation.csv");
    const std::string title = format("%s: %s, %s aircraft, T = %.3g s", problem.name.c_str(),
                                     to_string(problem.simulation.scenario).c_str(),
                                     to_string(plant).c_str(), problem.simulation.sample_time_s);
    const ElevatorScale scale = elevator_scale(runs.closed, problem.elevator.position_limit_rad);
    const double zoom_s = zoom_window_s(problem.simulation);
    for (const auto& f : write_plots(common, plot_script(csv, title, scale, zoom_s), "simulation",
                                     1100, zoom_s > 0.0 ? 1150 : 900)) {
      files.push_back(f);
    }
  } else {
    report["note"] =
        "gnuplot is not installed: plots skipped, wrote the CSV only (apt-get install gnuplot-nox "
        "for them)";
  }
  return files;
}

// The human summary: scenario, design, both runs' one-liners, linear-validity warnings and,
// for a step, its rise and settling times.
void print_simulation_text(const Problem& problem, PlantModel plant, const FlownDesign& flown,
                           const SimulationRuns& runs, const nlohmann::json& report,
                           const std::vector<std::string>& files) {
  std::cout << format("Simulated %s on the %s aircraft: %.4g s, T = %.3g s\n",
                      to_string(problem.simulation.scenario).c_str(), to_string(plant).c_str(),
                      problem.simulation.duration_s, problem.simulation.sample_time_s);
  std::cout << format("  design: lambda %.3f, rho %.3f, from the %s\n", flown.point.lambda,
                      flown.point.rho, flown.source.c_str());
  std::cout << "  closed loop: " << runs.closed.summary.one_line() << "\n";
  std::cout << "  open loop:   " << runs.open.summary.one_line() << "\n";
  for (const auto& [name, validity] : {std::pair{"closed loop", runs.closed_validity},
                                       std::pair{"open loop", runs.open_validity}}) {
    if (validity && !validity->within) {
      std::cout << "  warning: the " << name << " " << validity->message << "\n";
    }
  }
  if (report.contains("step_info") && report["step_info"].contains("rise_time_s")) {
    const auto& s = report["step_info"];
    const auto seconds = [](const nlohmann::json& v) {
      return v.is_number() ? format("%.3g s", v.get<double>()) : std::string("not reached");
    };
    std::cout << "  theta step: rise " << seconds(s["rise_time_s"]) << ", settling (2 %) "
              << seconds(s["settling_time_s"])
              << format(", overshoot %.3g %%\n", s["overshoot_pct"].get<double>());
  }
  if (!gnuplot_available()) std::cout << "  " << report["note"].get<std::string>() << "\n";
  for (const auto& f : files) std::cout << "wrote " << f << "\n";
}

int run(SimulateCommand command) {
  if (!command.common.out_dir) command.common.out_dir = "morphfq-simulation";
  StageLog stages(command.common);
  prepare_out(command.common);
  Problem problem = load_problem(command.common);
  stages.done("loaded " + problem.source);
  apply_simulate_options(command, problem);
  const AircraftModel model = AircraftModel::from_problem(problem);
  const FlownDesign flown = flown_design(command, model, problem, stages);
  FlightCondition condition = problem.flight_condition;
  condition.lambda = flown.point.lambda;
  condition.rho = flown.point.rho;
  const OperatingPoint point = make_operating_point(condition);
  const OpenLoopResult open = evaluate_open_loop(model, point, problem.requirements);
  if (!open.ok()) throw InfeasibleError(open.trim.message);

  const PlantModel plant = command.nonlinear ? PlantModel::nonlinear : PlantModel::linear;
  const SimulationRuns runs = fly_closed_and_open_loop(open, problem, flown.point.gains, plant,
                                                       command.common.quiet || command.common.json);
  stages.done("simulated the closed and the open loop");

  nlohmann::json report =
      simulation_json(problem, flown.point, flown.source, plant, runs.closed, runs.open);
  std::vector<std::string> files =
      write_histories_and_plots(command.common, problem, plant, runs, report);
  stages.done("wrote the time histories and plots");
  report["files"] = files;
  write_output(command.common, "simulation.json", report.dump(2) + "\n");
  files = finish_out(command.common);
  report["files"] = files;
  if (command.common.json) {
    print_json(report);
  } else if (!command.common.quiet) {
    print_simulation_text(problem, plant, flown, runs, report, files);
  }
  return verdict_exit_code(runs.closed.summary.ok());
}

}  // namespace

void register_simulate(CLI::App& app, int& exit_code) {
  auto command = std::make_shared<SimulateCommand>();
  CLI::App* sub = app.add_subcommand(
      "simulate",
      "Fly the sampled, limited PID on the linear or nonlinear aircraft: CSV, plots, JSON");
  add_common_options(*sub, command->common);
  sub->add_option("--design", command->design_file,
                  "design.json written by `morphfq design --out`");
  sub->add_option("--lambda", command->lambda, "Morphing state lambda (with --gains)");
  sub->add_option("--rho", command->rho, "Morphing state rho (with --gains)");
  sub->add_option("--gains", command->gains,
                  "Gains as Kp=1,Ki=0.1,Kd=0.3 (any of Kp, Ki, Kd, b, c, Tf_s, Kq, Kp_V, Ki_V)");
  sub->add_option("--scenario", command->scenario,
                  "alpha_disturbance (default), pitch_step, elevator_doublet, vertical_gust");
  sub->add_option("--duration", command->duration_s, "Simulated time, s (default 120)");
  sub->add_option("--sample-time", command->sample_time_s,
                  "Controller sample time, s (default 0.02)");
  sub->add_flag("--nonlinear", command->nonlinear,
                "Fly the nonlinear equations instead of the linear model");
  sub->callback([command, &exit_code] { exit_code = run(*command); });
}

}  // namespace morphfq::cli
