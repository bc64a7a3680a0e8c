#include "morphfq/report/robust_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/json_number.hpp"
#include "morphfq/io/gnuplot.hpp"
#include "morphfq/robust/sampling.hpp"

namespace morphfq {

using nlohmann::json;

namespace {

using detail::number;  // non-finite as null

constexpr int kDeviationsShown = 8;

// The largest deviations of x in standard deviations, by |value|.
json deviations_json(const UncertaintyModel& uncertainty, const Eigen::VectorXd& x) {
  std::vector<int> order(static_cast<std::size_t>(uncertainty.dimension()));
  std::iota(order.begin(), order.end(), 0);
  const auto sigma = [&](int i) {
    return x[i] * uncertainty.parameters()[static_cast<std::size_t>(i)].sigma_per_unit;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::abs(sigma(a)) > std::abs(sigma(b)); });
  json out = json::array();
  for (std::size_t k = 0; k < order.size() && k < kDeviationsShown; ++k) {
    out.push_back({{"name", uncertainty.parameters()[static_cast<std::size_t>(order[k])].name},
                   {"sigma", number(sigma(order[k]))}});
  }
  return out;
}

json margins_json(const CandidateEvaluation& e, const DesignOptions& options) {
  const auto margins = requirement_margins(e);
  const auto required = required_requirements(options);
  json out = json::object();
  for (std::size_t k = 0; k < margins.size(); ++k) {
    if (required[k]) out[std::string(kRequirementNames[k])] = number(margins[k]);
  }
  return out;
}

}  // namespace

json uncertainty_json(const UncertaintyModel& uncertainty) {
  json parameters = json::array();
  for (const UncertainParameter& p : uncertainty.parameters()) {
    parameters.push_back({{"name", p.name},
                          {"distribution", to_string(p.distribution)},
                          {"sigma_per_unit", p.sigma_per_unit}});
  }
  return {{"dimension", uncertainty.dimension()}, {"parameters", parameters}};
}

json monte_carlo_json(const MonteCarloResult& mc, const UncertaintyModel& uncertainty,
                      unsigned seed) {
  json out;
  out["samples"] = mc.samples;
  out["seed"] = seed;
  out["passed"] = mc.passed;
  out["probability"] = {{"estimate", mc.probability.estimate},
                        {"lower", mc.probability.lower},
                        {"upper", mc.probability.upper},
                        {"one_sided_lower", mc.probability.one_sided_lower},
                        {"confidence", mc.probability.confidence},
                        {"method", "Clopper-Pearson"}};
  out["level1_share"] = static_cast<double>(mc.level1) / mc.samples;
  out["untrimmable_share"] = mc.untrimmable_share;
  out["samples_for_reliability"] = {{"reliability", mc.reliability},
                                    {"confidence", mc.probability.confidence},
                                    {"samples", mc.samples_for_reliability}};
  json failures = json::object();
  failures["trim"] = mc.untrimmable;
  for (std::size_t k = 0; k < mc.failures.size(); ++k) {
    failures[std::string(kRequirementNames[k])] = mc.failures[k];
  }
  out["failures"] = failures;
  json percentiles = json::object();
  for (const FigurePercentiles& p : mc.percentiles) {
    percentiles[p.name] = {{"p1", number(p.values[0])},
                           {"p5", number(p.values[1])},
                           {"p50", number(p.values[2])},
                           {"p95", number(p.values[3])},
                           {"p99", number(p.values[4])}};
  }
  out["percentiles"] = percentiles;
  out["worst"] = {{"sample", mc.worst},
                  {"margin", number(clearance_margin(mc.worst_evaluation))},
                  {"trimmed", mc.worst_evaluation.trimmed},
                  {"failed_requirement", mc.worst_failed},
                  {"deviations_sigma", deviations_json(uncertainty, mc.worst_x)}};
  json influence = json::array();
  for (const ParameterInfluence& p : mc.influence) {
    influence.push_back(
        {{"name", uncertainty.parameters()[static_cast<std::size_t>(p.parameter)].name},
         {"correlation", number(p.correlation)}});
  }
  out["influence"] = influence;
  out["time_s"] = mc.time_s;
  return out;
}

json worst_case_json(const WorstCaseResult& worst, const UncertaintyModel& uncertainty,
                     const DesignOptions& options, double k, double monte_carlo_worst_margin) {
  return {{"k", k},
          {"margin", number(worst.margin)},
          {"trimmed", worst.evaluation.trimmed},
          {"margins", margins_json(worst.evaluation, options)},
          {"failed_requirement", std::string(failed_requirement(worst.evaluation, options))},
          {"deviations_sigma", deviations_json(uncertainty, worst.x)},
          {"evaluations", worst.evaluations},
          {"result", worst.result_text},
          {"monte_carlo_worst_margin", number(monte_carlo_worst_margin)}};
}

json sensitivity_json(const SensitivityResult& sensitivity, const UncertaintyModel& uncertainty,
                      const DesignOptions& options) {
  const auto required = required_requirements(options);
  json out = json::array();
  for (const ParameterSensitivity& p : sensitivity.parameters) {
    json per = json::object();
    for (std::size_t k = 0; k < p.per_sigma.size(); ++k) {
      if (required[k]) per[std::string(kRequirementNames[k])] = number(p.per_sigma[k]);
    }
    out.push_back({{"name", uncertainty.parameters()[static_cast<std::size_t>(p.parameter)].name},
                   {"design_margin_per_sigma", number(p.design_margin_per_sigma)},
                   {"per_sigma", per}});
  }
  return out;
}

json robust_design_json(const RobustDesignResult& r) {
  return {{"scenarios", to_string(r.set)},
          {"k", r.k},
          {"count", r.scenarios},
          {"nominal_margin", number(r.nominal_margin)},
          {"worst_margin", number(r.worst_margin)},
          {"worst_scenario", r.worst_scenario},
          {"feasible_on_every_scenario", r.design.feasible}};
}

std::string robust_samples_data(const MonteCarloResult& mc, const UncertaintyModel& uncertainty,
                                unsigned seed, int a, int b) {
  std::ostringstream s;
  s << "# sample level pass margin";
  for (const auto name : kRequirementNames) s << ' ' << name;
  s << " x_a_sigma x_b_sigma\n";
  char buffer[64];
  const auto put = [&](double v) {
    // No figure (an untrimmed sample): gnuplot's missing value, see `set datafile missing`.
    if (!std::isfinite(v)) {
      s << " NaN";
      return;
    }
    std::snprintf(buffer, sizeof buffer, " %.6g", v);
    s << buffer;
  };
  const double sa =
      a >= 0 ? uncertainty.parameters()[static_cast<std::size_t>(a)].sigma_per_unit : 0.0;
  const double sb =
      b >= 0 ? uncertainty.parameters()[static_cast<std::size_t>(b)].sigma_per_unit : 0.0;
  for (std::size_t i = 0; i < mc.evaluations.size(); ++i) {
    const CandidateEvaluation& e = mc.evaluations[i];
    const Eigen::VectorXd x = draw_sample(uncertainty, seed, i);
    // Level 1 only when every requirement of the design holds; a Level-1 sample that fails
    // its loop margins or decay rate is shown as Level 2.
    const int level = e.feasible ? 1 : (e.trimmed ? std::max(e.level, 2) : 5);
    s << i << ' ' << level << ' ' << (e.feasible ? 1 : 0);
    // An untrimmed sample has no margins (requirement_margins' -10 ranks it, it is no figure).
    constexpr double kNoMargin = std::numeric_limits<double>::quiet_NaN();
    put(e.trimmed ? clearance_margin(e) : kNoMargin);
    for (const double m : requirement_margins(e)) put(e.trimmed ? m : kNoMargin);
    put(a >= 0 ? x[a] * sa : 0.0);
    put(b >= 0 ? x[b] * sb : 0.0);
    s << '\n';
  }
  return s.str();
}

std::string robust_histogram_script(const std::string& data_path, const std::string& title,
                                    const DesignOptions& options) {
  const auto required = required_requirements(options);
  std::vector<std::size_t> shown;
  for (std::size_t k = 0; k < required.size(); ++k) {
    if (required[k]) shown.push_back(k);
  }
  const std::size_t columns = 2;
  const std::size_t rows = (shown.size() + columns - 1) / columns;
  std::ostringstream s;
  // The second title line says how to read the panels: a normalised margin is >= 0 where
  // the requirement is met, and +10 is the clamp (far from the limit, or no crossover).
  // NaN (a sample without the figure) is missing data: neither binned nor counted (without
  // this an undefined point would split the data and `smooth frequency` count bins per piece).
  s << "set datafile missing 'NaN'\n";
  s << "set multiplot layout " << rows << "," << columns << " title \"" << gnuplot_escape(title)
    << "\\nnormalised margins (met at >= 0, red line: the Level-1 limit; +10: clamped, far from "
       "the limit or no crossover)\"\nset style fill solid 0.6\nset ylabel 'samples'\nset arrow "
       "from 0, graph 0 to 0, "
       "graph 1 nohead lw 2 lc rgb '#d62728'\nbin(x, w) = w * floor(x / w) + w / 2\n";
  for (const std::size_t k : shown) {
    const std::size_t column = 5 + k;  // sample level pass margin, then the requirements
    // The x range always holds the Level-1 limit at 0.
    s << "stats '" << data_path << "' using " << column << " nooutput\n"
      << "w = (STATS_max > STATS_min) ? (STATS_max - STATS_min) / 40.0 : 0.1\n"
      << "lo = (STATS_min < 0) ? STATS_min : 0\nhi = (STATS_max > 0) ? STATS_max : 0\n"
      << "set xrange [lo - 0.05 * (hi - lo) - w : hi + 0.05 * (hi - lo) + w]\n"
      << "set xlabel \"" << gnuplot_escape(std::string(kRequirementNames[k]))
      << " margin (Level-1 limit at 0)\"\n"
      << "plot '" << data_path << "' using (bin($" << column
      << ", w)):(1.0) smooth frequency with boxes lc rgb '#1f77b4' notitle\n";
  }
  s << "unset multiplot\n";
  return s.str();
}

std::string robust_scatter_script(const std::string& data_path, const std::string& title,
                                  const std::string& name_a, const std::string& name_b) {
  std::ostringstream s;
  s << "set title \"" << gnuplot_escape(title) << "\"\n"
    << "set xlabel \"" << gnuplot_escape(name_a) << " (standard deviations)\"\n"
    << "set ylabel \"" << gnuplot_escape(name_b) << " (standard deviations)\"\n"
    << "set cbrange [0.5:5.5]\nset cbtics ('Level 1' 1, 'Level 2' 2, 'Level 3' 3, 'worse' 4, "
       "'no trim' 5)\n"
    << "set palette defined (0.5 '#2e9e44', 1.5 '#2e9e44', 1.5 '#f2d43d', 2.5 '#f2d43d', "
       "2.5 '#f08a24', 3.5 '#f08a24', 3.5 '#d62728', 4.5 '#d62728', 4.5 '#9e9e9e', 5.5 '#9e9e9e')\n"
    // Columns: sample level pass margin, the kRequirementCount margins, x_a, x_b.
    << "plot '" << data_path << "' using " << 5 + kRequirementCount << ':' << 6 + kRequirementCount
    << ":2 with points pt 7 ps 0.4 palette notitle\n";
  return s.str();
}

}  // namespace morphfq
