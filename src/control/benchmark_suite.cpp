#include "morphfq/control/benchmark_suite.hpp"
#include "morphfq/io/problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <sstream>

#include <glob.h>

#include <nlohmann/json.hpp>

#include "core/csv_text.hpp"
#include "core/json_number.hpp"
#include "morphfq/control/design.hpp"
#include "morphfq/core/error.hpp"
#include "morphfq/fit/surface_fit.hpp"
#include "morphfq/model/plant.hpp"
#include "morphfq/simulation/validation.hpp"

namespace morphfq {

namespace {

std::string fmt(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

std::string trim_spaces(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

using detail::csv_text;
using detail::number;  // non-finite as null

std::string expectation_text(const std::optional<Expectation>& expected, double min_margin) {
  if (!expected) return "none";
  if (*expected != Expectation::level1) return to_string(*expected);
  return "level1, margin >= " + fmt("%.3g", min_margin);
}

// The figures of one design result, copied into its row.
void record_design(const DesignResult& result, BenchmarkRow& row) {
  row.outcome = benchmark_outcome(result);
  row.margin = result.open_loop.ok() ? result.margin : NAN;  // no trim, no margin
  row.objective = result.objective;
  row.best_level = result.best_level;
  row.limiting = result.limiting;
  row.failed_requirement = result.failed_requirement;
  row.message = result.message;
  row.lambda = result.design.lambda;
  row.rho = result.design.rho;
  row.gains = result.design.gains;
  row.evaluations = result.optimizer.evaluations;
  row.nlopt_result = result.optimizer.result_text;
}

// Compares the row's outcome with the expectation and says what differed.
void judge(BenchmarkRow& row) {
  if (!row.error.empty()) {
    row.met = false;
    row.miss_reason = "the design failed to run: " + row.error;
    return;
  }
  if (!row.expected) {
    row.met = true;
    return;
  }
  if (row.outcome != *row.expected) {
    row.met = false;
    row.miss_reason = "expected " + to_string(*row.expected) + ", got " + to_string(row.outcome) +
                      ": " + row.message;
    return;
  }
  if (row.outcome == Expectation::level1 && row.margin < row.expected_min_margin) {
    row.met = false;
    row.miss_reason = "Level 1, but the margin " + fmt("%.4g", row.margin) +
                      " is below the expected minimum " + fmt("%.4g", row.expected_min_margin);
    return;
  }
  row.met = true;
}

BenchmarkValidation validate_row(const DesignResult& result, const Problem& problem,
                                 const DesignOptions& design) {
  BenchmarkValidation v;
  if (!result.open_loop.ok()) {
    v.message = "not run: the design does not trim";
    return v;
  }
  try {
    const ValidationResult r = validate_design(result.open_loop, design.controller,
                                               result.design.gains, validation_options(problem));
    v.run = true;
    v.passed = r.passed;
    v.message = r.message;
  } catch (const std::exception& e) {
    v.message = std::string("not run: ") + e.what();
  }
  return v;
}

double rms_except(const Eigen::VectorXd& residuals, int skip) {
  double sum = 0.0;
  int n = 0;
  for (int i = 0; i < residuals.size(); ++i) {
    if (i == skip) continue;
    sum += residuals[i] * residuals[i];
    ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

}  // namespace

std::vector<std::string> find_problem_files(const std::string& pattern) {
  glob_t found{};
  const int code = ::glob(pattern.c_str(), 0, nullptr, &found);
  std::vector<std::string> paths;
  if (code == 0) {
    for (std::size_t i = 0; i < found.gl_pathc; ++i) paths.emplace_back(found.gl_pathv[i]);
  }
  ::globfree(&found);
  if (code == GLOB_NOMATCH || (code == 0 && paths.empty())) {
    throw InputError("no problem file matches the pattern '" + pattern + "'");
  }
  if (code != 0) {
    throw InputError("cannot expand the pattern '" + pattern + "': " +
                     (code == GLOB_NOSPACE ? "out of memory" : "a directory could not be read"));
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

std::vector<BenchmarkCase> load_benchmark_cases(const std::vector<std::string>& paths) {
  std::vector<BenchmarkCase> cases;
  cases.reserve(paths.size());
  for (const std::string& path : paths) cases.push_back({path, load_problem(path)});
  return cases;
}

std::vector<AlgorithmPair> parse_algorithm_pairs(std::string_view list, const std::string& option) {
  std::vector<AlgorithmPair> pairs;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = trim_spaces(list.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) {
      throw InputError(option +
                       ": empty item in the algorithm list (expected GLOBAL+LOCAL "
                       "pairs separated by commas, got '" +
                       std::string(list) + "')");
    }
    const std::size_t plus = item.find('+');
    AlgorithmPair pair{trim_spaces(item.substr(0, plus)),
                       plus == std::string::npos ? "none" : trim_spaces(item.substr(plus + 1))};
    if (pair.global.empty() || pair.local.empty() || pair.local.find('+') != std::string::npos) {
      throw InputError(option + ": '" + item +
                       "' is not a GLOBAL+LOCAL pair (e.g. GN_DIRECT_L+LN_COBYLA)");
    }
    DesignOptions check;
    check.algorithm = pair.global;
    check.local = pair.local;
    try {
      validate(check);
    } catch (const InputError& e) {
      throw InputError(option + ": '" + item + "': " + e.what());
    }
    for (const AlgorithmPair& earlier : pairs) {
      if (earlier.label() == pair.label()) {
        throw InputError(option + ": the pair '" + pair.label() + "' is listed twice");
      }
    }
    pairs.push_back(std::move(pair));
  }
  return pairs;
}

std::vector<AlgorithmPair> default_algorithm_pairs() {
  return {{"GN_DIRECT_L", "LN_COBYLA"},
          {"GN_CRS2_LM", "LN_COBYLA"},
          {"GN_ISRES", "LN_COBYLA"},
          {"MULTISTART_LN_COBYLA", "none"},
          {"GN_ESCH", "LN_SBPLX"}};
}

void validate(const BenchmarkOptions& options) {
  if (options.repeat < 1) {
    throw InputError("repeat: must be >= 1 (got " + std::to_string(options.repeat) + ")");
  }
  if (options.max_evaluations && *options.max_evaluations < 1) {
    throw InputError("max_evaluations: must be >= 1 (got " +
                     std::to_string(*options.max_evaluations) + ")");
  }
  if (options.time_limit_s &&
      !(*options.time_limit_s > 0.0 && std::isfinite(*options.time_limit_s))) {
    throw InputError("time_limit_s: must be a finite number > 0 (got " +
                     fmt("%g", *options.time_limit_s) + ")");
  }
}

BenchmarkOutcome benchmark_outcome(const DesignResult& result) {
  if (result.feasible) return BenchmarkOutcome::level1;
  if (!result.evaluation.trimmed) return BenchmarkOutcome::trim_infeasible;
  return BenchmarkOutcome::no_level1;
}

RobustFitCheck check_robust_fit(const Problem& problem) {
  RobustFitCheck check;
  const AerodynamicsSpec& aero = problem.aerodynamics;
  if (aero.model != AeroModelKind::table || aero.fit.loss == RobustLoss::none) return check;
  check.applicable = true;
  SurfaceFitOptions plain_options = aero.fit;
  plain_options.loss = RobustLoss::none;
  const AeroFit plain = fit_aero_table(aero.table, plain_options);
  const AeroFit robust = fit_aero_table(aero.table, aero.fit);

  // The point the plain fit misses most, in units of the loss scale (one scale for all seven).
  int k_worst = 0;
  for (int k = 1; k < kCoefficientCount; ++k) {
    if (plain.coefficients[k].max_residual > plain.coefficients[k_worst].max_residual) k_worst = k;
  }
  const SurfaceFit& p = plain.coefficients[k_worst];
  const SurfaceFit& r = robust.coefficients[k_worst];
  const int i = p.max_residual_index;
  check.coefficient = std::string(kCoefficientNames[k_worst]);
  check.lambda = aero.table.rows[i].lambda;
  check.rho = aero.table.rows[i].rho;
  check.plain_residual = p.residuals[i];
  check.robust_residual = r.residuals[i];
  check.plain_rms_others = rms_except(p.residuals, i);
  check.robust_rms_others = rms_except(r.residuals, i);
  check.down_weighted = std::abs(check.robust_residual) > std::abs(check.plain_residual) &&
                        check.robust_rms_others < check.plain_rms_others;
  std::ostringstream m;
  m.precision(3);
  m << check.coefficient << " at (lambda " << check.lambda << ", rho " << check.rho
    << "), the point the plain fit misses most: residual " << check.plain_residual
    << " with loss none, " << check.robust_residual << " with " << to_string(aero.fit.loss)
    << " (scale " << aero.fit.loss_scale << "); RMS residual of the other points "
    << check.plain_rms_others << " -> " << check.robust_rms_others << ": "
    << (check.down_weighted ? "the robust fit down-weights it"
                            : "the robust fit does not down-weight it");
  check.message = m.str();
  return check;
}

bool BenchmarkReport::default_met() const {
  return std::all_of(rows.begin(), rows.end(),
                     [](const BenchmarkRow& row) { return !row.default_algorithm || row.met; });
}

std::vector<std::string> BenchmarkReport::default_missed() const {
  std::vector<std::string> names;
  for (const BenchmarkRow& row : rows) {
    if (row.default_algorithm && !row.met) names.push_back(row.problem);
  }
  return names;
}

BenchmarkReport run_benchmark_suite(const std::vector<BenchmarkCase>& cases,
                                    const std::vector<AlgorithmPair>& pairs,
                                    const BenchmarkOptions& options) {
  using Clock = std::chrono::steady_clock;
  validate(options);
  if (pairs.empty()) throw InputError("algorithms: the list of algorithm pairs is empty");
  for (const AlgorithmPair& pair : pairs) parse_algorithm_pairs(pair.label(), "algorithms");

  const auto started = Clock::now();
  BenchmarkReport report;
  report.algorithms = pairs;
  report.repeat = options.repeat;
  report.max_evaluations = options.max_evaluations;
  const int total = static_cast<int>(cases.size() * pairs.size());
  int done = 0;

  for (const BenchmarkCase& c : cases) {
    const Problem& problem = c.problem;
    std::optional<AircraftModel> model;
    OperatingPoint point;
    std::string setup_error;
    try {
      model = AircraftModel::from_problem(problem);
      point = make_operating_point(problem.flight_condition);
    } catch (const std::exception& e) {
      setup_error = e.what();
    }
    if (setup_error.empty()) {
      const RobustFitCheck robust = check_robust_fit(problem);
      if (robust.applicable) report.robust_fits.push_back(robust);
    }

    for (std::size_t p = 0; p < pairs.size(); ++p) {
      BenchmarkRow row;
      row.problem = problem.name;
      row.path = c.path;
      row.algorithms = pairs[p];
      row.default_algorithm = p == 0;
      row.expected = problem.expect;
      row.expected_min_margin = problem.expect_min_margin;
      row.objective_name = to_string(problem.design.objective);
      row.error = setup_error;
      if (row.error.empty()) {
        DesignOptions design = design_options_from_problem(problem);
        design.algorithm = pairs[p].global;
        design.local = pairs[p].local;
        if (options.max_evaluations) design.max_evaluations = *options.max_evaluations;
        if (options.time_limit_s) design.time_limit_s = *options.time_limit_s;
        try {
          for (int k = 0; k < options.repeat; ++k) {
            const auto t0 = Clock::now();
            const DesignResult result = design_controller(*model, point, design);
            row.times_s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
            if (k > 0) continue;
            record_design(result, row);
            if (options.validate)
              row.validation = validate_row(result, problem, design);
            else
              row.validation.message = "not run: switched off";
          }
        } catch (const std::exception& e) {
          row.error = e.what();
        }
      }
      row.median_time_s = median(row.times_s);
      judge(row);
      report.rows.push_back(std::move(row));
      ++done;
      if (options.progress) options.progress(done, total);
    }
  }
  report.total_time_s = std::chrono::duration<double>(Clock::now() - started).count();
  return report;
}

std::string benchmark_markdown(const BenchmarkReport& report) {
  std::ostringstream out;
  out << "| problem | algorithms | expected | outcome | met | margin | objective | evaluations "
         "| time (s) | validation |\n"
      << "|---|---|---|---|---|---:|---:|---:|---:|---|\n";
  for (const BenchmarkRow& row : report.rows) {
    const bool ran = row.error.empty();
    out << "| " << row.problem << " | " << row.algorithms.label()
        << (row.default_algorithm ? " (default)" : "") << " | "
        << expectation_text(row.expected, row.expected_min_margin) << " | "
        << (ran ? to_string(row.outcome) : "error") << " | " << (row.met ? "yes" : "**no**")
        << " | "
        << (ran && std::isfinite(row.margin) ? fmt("%.3f", row.margin)
            : ran                            ? "-"
                                             : "")
        << " | " << (ran ? fmt("%.4g", row.objective) : "") << " | "
        << (ran ? std::to_string(row.evaluations) : "") << " | " << fmt("%.2f", row.median_time_s)
        << " | " << row.validation.verdict() << " |\n";
  }
  const std::vector<std::string> missed = report.default_missed();
  const std::string default_label =
      report.algorithms.empty() ? "none" : report.algorithms.front().label();
  out << "\nTime: median wall time of " << report.repeat << (report.repeat == 1 ? " run" : " runs")
      << " per row; evaluations: candidate designs evaluated";
  if (report.max_evaluations) out << " (budget " << *report.max_evaluations << " per design)";
  out << ".\n";
  if (missed.empty()) {
    out << "Every problem meets its expectation with the default algorithm (" << default_label
        << ").\n";
  } else {
    out << "Missed with the default algorithm (" << default_label << "):";
    for (const BenchmarkRow& row : report.rows) {
      if (row.default_algorithm && !row.met)
        out << "\n- " << row.problem << ": " << row.miss_reason;
    }
    out << "\n";
  }
  for (const RobustFitCheck& check : report.robust_fits)
    out << "Robust fit: " << check.message << ".\n";
  return out.str();
}

std::string benchmark_csv(const BenchmarkReport& report) {
  std::ostringstream out;
  out << "problem,path,global,local,default,expected,expected_min_margin,outcome,met,margin,"
         "objective,objective_name,best_level,limiting,failed_requirement,lambda,rho,";
  for (const GainInfo& gain : kGainTable) out << gain.name << ',';
  out << "evaluations,nlopt_result,median_time_s,repeat,validation,error\n";
  out.precision(10);
  for (const BenchmarkRow& row : report.rows) {
    const Gains& g = row.gains;
    out << csv_text(row.problem) << ',' << csv_text(row.path) << ',' << row.algorithms.global << ','
        << row.algorithms.local << ',' << (row.default_algorithm ? "true" : "false") << ','
        << (row.expected ? to_string(*row.expected) : "none") << ',' << row.expected_min_margin
        << ',' << to_string(row.outcome) << ',' << (row.met ? "true" : "false") << ','
        << (std::isfinite(row.margin) ? fmt("%.10g", row.margin) : "") << ',' << row.objective
        << ',' << row.objective_name << ',' << row.best_level << ',' << csv_text(row.limiting)
        << ',' << csv_text(row.failed_requirement) << ',' << row.lambda << ',' << row.rho << ',';
    for (const GainInfo& gain : kGainTable) out << g.*(gain.gain) << ',';
    out << row.evaluations << ',' << csv_text(row.nlopt_result) << ',' << row.median_time_s << ','
        << row.times_s.size() << ',' << row.validation.verdict() << ',' << csv_text(row.error)
        << '\n';
  }
  return out.str();
}

nlohmann::json benchmark_json(const BenchmarkReport& report) {
  nlohmann::json algorithms = nlohmann::json::array();
  for (const AlgorithmPair& pair : report.algorithms) algorithms.push_back(pair.label());
  nlohmann::json rows = nlohmann::json::array();
  for (const BenchmarkRow& row : report.rows) {
    nlohmann::json gains = nlohmann::json::object();
    for (const GainInfo& gain : kGainTable)
      gains[std::string(gain.name)] = number(row.gains.*(gain.gain));
    nlohmann::json times = nlohmann::json::array();
    for (double t : row.times_s) times.push_back(number(t));
    rows.push_back({
        {"problem", row.problem},
        {"path", row.path},
        {"global", row.algorithms.global},
        {"local", row.algorithms.local},
        {"default_algorithm", row.default_algorithm},
        {"expected",
         row.expected ? nlohmann::json(to_string(*row.expected)) : nlohmann::json(nullptr)},
        {"expected_min_margin", number(row.expected_min_margin)},
        {"outcome",
         row.error.empty() ? nlohmann::json(to_string(row.outcome)) : nlohmann::json(nullptr)},
        {"met", row.met},
        {"miss_reason", row.miss_reason},
        {"margin", number(row.margin)},
        {"objective", number(row.objective)},
        {"objective_name", row.objective_name},
        {"best_level", row.best_level},
        {"limiting", row.limiting},
        {"failed_requirement", row.failed_requirement},
        {"message", row.message},
        {"design", {{"lambda", number(row.lambda)}, {"rho", number(row.rho)}, {"gains", gains}}},
        {"evaluations", row.evaluations},
        {"nlopt_result", row.nlopt_result},
        {"times_s", times},
        {"median_time_s", number(row.median_time_s)},
        {"validation",
         {{"verdict", row.validation.verdict()}, {"message", row.validation.message}}},
        {"error", row.error.empty() ? nlohmann::json(nullptr) : nlohmann::json(row.error)},
    });
  }
  nlohmann::json robust = nlohmann::json::array();
  for (const RobustFitCheck& c : report.robust_fits) {
    robust.push_back({{"coefficient", c.coefficient},
                      {"lambda", c.lambda},
                      {"rho", c.rho},
                      {"plain_residual", number(c.plain_residual)},
                      {"robust_residual", number(c.robust_residual)},
                      {"plain_rms_others", number(c.plain_rms_others)},
                      {"robust_rms_others", number(c.robust_rms_others)},
                      {"down_weighted", c.down_weighted},
                      {"message", c.message}});
  }
  return {{"algorithms", algorithms},
          {"default_algorithm", report.algorithms.empty()
                                    ? nlohmann::json(nullptr)
                                    : nlohmann::json(report.algorithms.front().label())},
          {"repeat", report.repeat},
          {"max_evaluations", report.max_evaluations ? nlohmann::json(*report.max_evaluations)
                                                     : nlohmann::json(nullptr)},
          {"total_time_s", number(report.total_time_s)},
          {"default_met", report.default_met()},
          {"default_missed", report.default_missed()},
          {"rows", rows},
          {"robust_fits", robust}};
}

}  // namespace morphfq
