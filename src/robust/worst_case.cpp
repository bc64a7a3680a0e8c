#include "morphfq/robust/worst_case.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

#include <nlopt.hpp>

#include "morphfq/core/error.hpp"
#include "morphfq/robust/sensitivity.hpp"

namespace morphfq {

namespace {

// Shared state of the NLopt callbacks: one reusable model copy and the best
// point seen.
struct Search {
  const UncertaintyModel* uncertainty = nullptr;
  const DesignOptions* options = nullptr;
  const OperatingPoint* point = nullptr;
  const DesignPoint* design = nullptr;
  std::vector<bool> normal;
  double k = 3.0;
  AircraftModel model;
  int evaluations = 0;
  WorstCaseResult best;
  bool has_best = false;
  std::exception_ptr error;

  double evaluate(const double* x) {
    uncertainty->apply(x, model);
    const CandidateEvaluation e = evaluate_candidate(model, *options, *point, *design);
    ++evaluations;
    const double m = clearance_margin(e);
    // COBYLA may step slightly outside the ball: only points inside the set
    // count.
    double radius2 = 0.0;
    for (std::size_t i = 0; i < normal.size(); ++i) {
      if (normal[i]) radius2 += x[i] * x[i];
    }
    const bool inside = radius2 <= k * k * (1.0 + 1e-9);
    if (inside && (!has_best || m < best.margin)) {
      best.x = Eigen::Map<const Eigen::VectorXd>(x, uncertainty->dimension());
      best.evaluation = e;
      best.margin = m;
      has_best = true;
    }
    return m;
  }
};

double objective(unsigned, const double* x, double*, void* data) {
  auto* s = static_cast<Search*>(data);
  try {
    return s->evaluate(x);
  } catch (...) {
    s->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

// |z|^2 - k^2 <= 0 over the normal coordinates.
double ball(unsigned n, const double* x, double*, void* data) {
  const auto* s = static_cast<const Search*>(data);
  double sum = 0.0;
  for (unsigned i = 0; i < n; ++i) {
    if (s->normal[i]) sum += x[i] * x[i];
  }
  return sum - s->k * s->k;
}

}  // namespace

double clearance_margin(const CandidateEvaluation& e) {
  return e.trimmed ? e.margin : -10.0 - e.trim_excess;
}

Eigen::VectorXd project_into_set(const UncertaintyModel& uncertainty, Eigen::VectorXd x, double k) {
  double sum = 0.0;
  const auto& parameters = uncertainty.parameters();
  for (int i = 0; i < x.size(); ++i) {
    if (parameters[static_cast<std::size_t>(i)].distribution == Distribution::normal) {
      sum += x[i] * x[i];
    } else {
      x[i] = std::clamp(x[i], -1.0, 1.0);
    }
  }
  const double radius = std::sqrt(sum);
  if (radius > k) {
    for (int i = 0; i < x.size(); ++i) {
      if (parameters[static_cast<std::size_t>(i)].distribution == Distribution::normal)
        x[i] *= k / radius;
    }
  }
  return x;
}

namespace {

void check_worst_case_options(const WorstCaseOptions& worst) {
  if (!(worst.k > 0.0) || !std::isfinite(worst.k)) {
    throw InputError("--k: the worst-case radius must be a finite number > 0; got " +
                     std::to_string(worst.k));
  }
  if (worst.max_evaluations < 1) {
    throw InputError("worst-case max_evaluations: must be >= 1; got " +
                     std::to_string(worst.max_evaluations));
  }
}

// Linearised worst case: against the gradient g of the design margin, x = -k g
// / |g| over the normal coordinates (onto the ball) and x_i = -sign(g_i) over
// the uniform ones (the box corner). The gradient's evaluations are added to
// s.evaluations.
Eigen::VectorXd linearised_worst_case(Search& s, double k) {
  const int n = s.uncertainty->dimension();
  const SensitivityResult gradient =
      margin_sensitivity(*s.uncertainty, *s.options, *s.point, *s.design, {});
  s.evaluations += gradient.evaluations;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  for (const ParameterSensitivity& p : gradient.parameters) {
    g[p.parameter] =
        p.design_margin_per_sigma *
        s.uncertainty->parameters()[static_cast<std::size_t>(p.parameter)].sigma_per_unit;
  }
  Eigen::VectorXd linear = Eigen::VectorXd::Zero(n);
  double normal_norm = 0.0;
  for (int i = 0; i < n; ++i) {
    if (s.normal[static_cast<std::size_t>(i)]) normal_norm += g[i] * g[i];
  }
  normal_norm = std::sqrt(normal_norm);
  for (int i = 0; i < n; ++i) {
    if (s.normal[static_cast<std::size_t>(i)]) {
      linear[i] = normal_norm > 0.0 ? -k * g[i] / normal_norm : 0.0;
    } else {
      linear[i] = g[i] > 0.0 ? -1.0 : (g[i] < 0.0 ? 1.0 : 0.0);
    }
  }
  return linear;
}

// Local polish from the best point seen (COBYLA: the ball |z| <= k over the
// normal coordinates is a nonlinear inequality, the uniform ones are bounded by
// [-1, 1]). Returns NLopt's code.
int polish_worst_case(Search& s, const WorstCaseOptions& worst) {
  const int n = s.uncertainty->dimension();
  nlopt::opt opt(nlopt::LN_COBYLA, static_cast<unsigned>(n));
  std::vector<double> lower(static_cast<std::size_t>(n)), upper(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const bool normal = s.normal[static_cast<std::size_t>(i)];
    lower[static_cast<std::size_t>(i)] = normal ? -worst.k : -1.0;
    upper[static_cast<std::size_t>(i)] = normal ? worst.k : 1.0;
  }
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(objective, &s);
  opt.add_inequality_constraint(ball, &s, 1e-9);
  opt.set_maxeval(worst.max_evaluations);
  opt.set_xtol_abs(1e-4);
  opt.set_initial_step(std::min(0.5, 0.25 * worst.k));
  std::vector<double> x(s.best.x.data(), s.best.x.data() + n);
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] =
        std::clamp(x[static_cast<std::size_t>(i)], lower[static_cast<std::size_t>(i)],
                   upper[static_cast<std::size_t>(i)]);
  }
  double f = 0.0;
  try {
    return static_cast<int>(opt.optimize(x, f));
  } catch (const nlopt::forced_stop&) {
    return static_cast<int>(nlopt::FORCED_STOP);
  } catch (const nlopt::roundoff_limited&) {
    return static_cast<int>(nlopt::ROUNDOFF_LIMITED);
  } catch (const std::runtime_error&) {
    return static_cast<int>(nlopt::FAILURE);
  }
}

}  // namespace

// The nominal model, the linearised worst case and the given starts (projected
// into the set), then a local polish from the best of them.
WorstCaseResult find_worst_case(const UncertaintyModel& uncertainty, const DesignOptions& options,
                                const OperatingPoint& point, const DesignPoint& design,
                                const WorstCaseOptions& worst) {
  check_worst_case_options(worst);
  const int n = uncertainty.dimension();
  Search s;
  s.uncertainty = &uncertainty;
  s.options = &options;
  s.point = &point;
  s.design = &design;
  s.k = worst.k;
  s.model = uncertainty.nominal();
  for (const UncertainParameter& p : uncertainty.parameters()) {
    s.normal.push_back(p.distribution == Distribution::normal);
  }
  const Eigen::VectorXd nominal = Eigen::VectorXd::Zero(n);
  s.evaluate(nominal.data());
  if (n == 0) {
    s.best.evaluations = s.evaluations;
    s.best.result_text = "no uncertain parameter: the nominal model is the only case";
    return s.best;
  }
  const Eigen::VectorXd linear = linearised_worst_case(s, worst.k);
  s.evaluate(linear.data());
  for (const Eigen::VectorXd& start : worst.starts) {
    const Eigen::VectorXd x = project_into_set(uncertainty, start, worst.k);
    s.evaluate(x.data());
  }
  const int code = polish_worst_case(s, worst);
  if (s.error) std::rethrow_exception(s.error);
  s.best.evaluations = s.evaluations;
  s.best.result_text = nlopt_result_text(code);
  return s.best;
}

}  // namespace morphfq
