#pragma once
// The margin-drag Pareto front as JSON, CSV and a gnuplot picture.
#include <string>

#include <nlohmann/json.hpp>

#include "morphfq/control/pareto.hpp"

namespace morphfq {

/// {"objective", "points", "max_margin", "evaluations", "time_s", "front": [{"required_margin",
/// "margin", "limiting", "lambda", "rho", "gains", "drag_N", "power_W", "objective"}],
/// "designs": [... the same with "feasible", "dominated"], "max_margin_requirement",
/// "max_margin_reason"}; max_margin is null when the max_margin design does not trim, and the
/// two reasons (the failed requirement, e.g. "trim", and its text) are null when it does.
nlohmann::json pareto_json(const ParetoResult& result, const ParetoOptions& options,
                           const ControllerSpec& controller);

/// One row per epsilon-constraint design: required_margin, margin, feasible, dominated,
/// limiting, lambda, rho, the gains, drag_N, power_W.
std::string pareto_csv(const ParetoResult& result, const ControllerSpec& controller);

/// Whitespace-separated front for gnuplot: margin, objective, lambda, rho.
std::string pareto_gnuplot_data(const ParetoResult& result);

/// Two panels over the design margin: the objective (front and every design), and the
/// morphing ratios lambda and rho of the front, both over [0, 1.05 max_margin]. `data_path`
/// absolute.
std::string pareto_gnuplot_script(const std::string& data_path, const std::string& title,
                                  const std::string& objective_label, double max_margin);

}  // namespace morphfq
