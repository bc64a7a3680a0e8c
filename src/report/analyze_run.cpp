#include "morphfq/report/analyze_run.hpp"

#include "morphfq/analysis/closed_loop.hpp"
#include "morphfq/io/problem.hpp"
#include "morphfq/report/design_report.hpp"
#include "morphfq/report/json_report.hpp"
#include "morphfq/report/loes_report.hpp"

namespace morphfq {

AnalysedController analysed_controller(const Problem& problem) {
  AnalysedController a{problem.controller, problem.controller.gains, false};
  a.no_gains = a.controller.structure == ControllerStructure::pitch_attitude_pid &&
               a.gains.Kp == 0.0 && a.gains.Ki == 0.0 && a.gains.Kd == 0.0;
  if (a.no_gains) {
    a.controller.structure = ControllerStructure::pitch_damper;
    a.gains.Kq = 0.0;
  }
  return a;
}

namespace {

void add_closed_loop(nlohmann::json& report, const OpenLoopResult& open, const Problem& problem) {
  const auto [controller, gains, no_gains] = analysed_controller(problem);
  const ClosedLoopResult closed =
      evaluate_closed_loop(open, controller, gains, problem.requirements);
  report["closed_loop"] = closed_loop_json(closed);
  report["closed_loop"]["controller"] = {
      {"structure", to_string(controller.structure)},
      {"gains", gains_json(gains, controller)},
      {"note", no_gains ? "no controller.gains for the pitch_attitude_pid: the bare airframe "
                          "with the pilot's command at the elevator actuator"
                        : "controller.gains of the problem"}};
  add_response_analysis_json(report, open.model, controller, gains, closed.modes,
                             problem.requirements);
  // theta's response to a theta_ref step of the problem's PID (exact), against
  // requirements.command_response.
  if (controller.structure == ControllerStructure::pitch_attitude_pid && !no_gains) {
    report["command_response"] =
        command_response_json(closed.command, problem.requirements.command_response);
    report["speed_response"] = speed_response_json(closed.speed);
  }
}

}  // namespace

nlohmann::json analyze_run_json(const OpenLoopResult& open, const Problem& problem) {
  nlohmann::json report = open_loop_json(open);
  if (open.ok()) {
    add_trim_reserves_json(report, open.trim.trim, open.plant.limits, problem.requirements);
    add_closed_loop(report, open, problem);
    // The closed loop with the problem's gains, for the pilot's input.
    report["equivalent_system"] = closed_loop_equivalent_system_json(
        open, problem.controller, problem.controller.gains, problem.requirements);
  }
  return report;
}

}  // namespace morphfq
