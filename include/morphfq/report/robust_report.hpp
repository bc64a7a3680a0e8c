#pragma once
// Reports of the robust stage: the `morphfq robust --json` object and the data and scripts
// of its plots (margin histograms, scatter of the two most influential parameters).
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "morphfq/robust/monte_carlo.hpp"
#include "morphfq/robust/robust_design.hpp"
#include "morphfq/robust/sensitivity.hpp"
#include "morphfq/robust/worst_case.hpp"

namespace morphfq {

/// {"parameters": [{"name", "distribution", "sigma_per_unit"}], "dimension"}
nlohmann::json uncertainty_json(const UncertaintyModel& uncertainty);

/// {"samples", "seed", "passed", "probability": {"estimate", "lower", "upper",
/// "one_sided_lower", "confidence"}, "level1_share", "untrimmable_share",
/// "samples_for_reliability": {"reliability", "confidence", "samples"}, "failures": {name: n},
/// "percentiles": {figure: {"p1", "p5", "p50", "p95", "p99"}}, "worst": {"sample", "margin",
/// "failed_requirement", "deviations_sigma": {name: value}}, "influence": [{"name",
/// "correlation"}], "time_s"}
nlohmann::json monte_carlo_json(const MonteCarloResult& mc, const UncertaintyModel& uncertainty,
                                unsigned seed);

/// {"k", "margin", "failed_requirement", "deviations_sigma", "evaluations", "result",
/// "monte_carlo_worst_margin"}
nlohmann::json worst_case_json(const WorstCaseResult& worst, const UncertaintyModel& uncertainty,
                               const DesignOptions& options, double k,
                               double monte_carlo_worst_margin);

/// [{"name", "design_margin_per_sigma", "per_sigma": {requirement: value}}], ranked.
nlohmann::json sensitivity_json(const SensitivityResult& sensitivity,
                                const UncertaintyModel& uncertainty, const DesignOptions& options);

/// {"scenarios", "k", "count", "nominal_margin", "worst_margin", "worst_scenario"}
nlohmann::json robust_design_json(const RobustDesignResult& result);

/// Per sample: index, level (1 when every requirement holds, else the FQ level but at least
/// 2; 5 untrimmable), pass (0/1), the design margin, the
/// required margins (kRequirementNames order) and the two coordinates `a`, `b` in sigma; a
/// figure a sample does not have (a non-finite value, every margin of an untrimmed sample) is
/// NaN, gnuplot's missing value.
std::string robust_samples_data(const MonteCarloResult& mc, const UncertaintyModel& uncertainty,
                                unsigned seed, int a, int b);

/// Histograms of the required margins (columns of robust_samples_data), each with the
/// Level-1 limit (margin 0) marked; NaN cells are missing data, not binned or counted.
std::string robust_histogram_script(const std::string& data_path, const std::string& title,
                                    const DesignOptions& options);

/// The samples over the two coordinates `a`, `b` (in sigma), coloured by level.
std::string robust_scatter_script(const std::string& data_path, const std::string& title,
                                  const std::string& name_a, const std::string& name_b);

}  // namespace morphfq
