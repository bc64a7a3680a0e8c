#include "morphfq/simulation/damping_estimate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <ceres/ceres.h>
#include <ceres/dynamic_numeric_diff_cost_function.h>
#include <Eigen/Dense>
#include <Eigen/SVD>

#include "core/complex_magnitude.hpp"
#include "morphfq/core/eigen_decomposition.hpp"
#include "morphfq/core/error.hpp"

namespace morphfq {

namespace {

/// Pairs once (Im > 0) then real poles, each sorted by |s|.
std::vector<std::complex<double>> canonical_poles(const std::vector<std::complex<double>>& poles) {
  std::vector<std::complex<double>> pairs, reals;
  for (const auto& s : poles) {
    if (is_real(s)) {
      reals.emplace_back(s.real(), 0.0);
    } else {
      pairs.emplace_back(s.real(), std::abs(s.imag()));
    }
  }
  // A pair given by both members appears twice: keep one of each.
  std::vector<std::complex<double>> unique_pairs;
  for (const auto& s : pairs) {
    const bool duplicate = std::any_of(unique_pairs.begin(), unique_pairs.end(), [&](auto u) {
      return std::abs(u - s) <= 1e-12 * std::max(1.0, std::abs(s));
    });
    if (!duplicate) unique_pairs.push_back(s);
  }
  auto by_magnitude = [](auto a, auto b) { return std::abs(a) < std::abs(b); };
  std::sort(unique_pairs.begin(), unique_pairs.end(), by_magnitude);
  std::sort(reals.begin(), reals.end(), by_magnitude);
  unique_pairs.insert(unique_pairs.end(), reals.begin(), reals.end());
  return unique_pairs;
}

struct Layout {
  int pairs = 0, reals = 0;
  int parameters() const { return 2 * pairs + reals; }
  int terms() const { return 2 * pairs + reals; }
};

Layout layout_of(const std::vector<std::complex<double>>& poles) {
  Layout l;
  for (const auto& s : poles) (is_real(s) ? l.reals : l.pairs) += 1;
  return l;
}

/// Parameters [sigma_0, omega_0, ..., s_0, ...] from canonical poles (pairs first).
std::vector<double> to_parameters(const std::vector<std::complex<double>>& poles) {
  std::vector<double> p;
  for (const auto& s : poles) {
    if (!is_real(s)) {
      p.push_back(s.real());
      p.push_back(s.imag());
    }
  }
  for (const auto& s : poles) {
    if (is_real(s)) p.push_back(s.real());
  }
  return p;
}

std::vector<std::complex<double>> to_poles(const double* p, const Layout& l) {
  std::vector<std::complex<double>> poles;
  for (int j = 0; j < l.pairs; ++j) poles.emplace_back(p[2 * j], std::abs(p[2 * j + 1]));
  for (int j = 0; j < l.reals; ++j) poles.emplace_back(p[2 * l.pairs + j], 0.0);
  return poles;
}

/// Basis functions at the sample times: per pair e^{st}cos, e^{st}sin; per real e^{st}.
bool fill_basis(const double* p, const Layout& l, const Eigen::VectorXd& t,
                Eigen::MatrixXd& basis) {
  basis.resize(t.size(), l.terms());
  for (int j = 0; j < l.pairs; ++j) {
    const double sigma = p[2 * j], omega = p[2 * j + 1];
    for (Eigen::Index i = 0; i < t.size(); ++i) {
      const double envelope = std::exp(sigma * t[i]);
      basis(i, 2 * j) = envelope * std::cos(omega * t[i]);
      basis(i, 2 * j + 1) = envelope * std::sin(omega * t[i]);
    }
  }
  for (int j = 0; j < l.reals; ++j) {
    const double s = p[2 * l.pairs + j];
    for (Eigen::Index i = 0; i < t.size(); ++i) basis(i, 2 * l.pairs + j) = std::exp(s * t[i]);
  }
  return basis.allFinite();
}

/// Variable projection residual: Y - Phi(p) Phi(p)^+ Y, flattened column-major.
struct VarProResidual {
  const Eigen::MatrixXd* data = nullptr;  // N x C, normalised
  const Eigen::VectorXd* t = nullptr;
  Layout layout;

  bool operator()(double const* const* parameters, double* residuals) const {
    Eigen::MatrixXd basis;
    if (!fill_basis(parameters[0], layout, *t, basis)) return false;
    const Eigen::MatrixXd amplitudes = basis.colPivHouseholderQr().solve(*data);
    Eigen::Map<Eigen::MatrixXd> r(residuals, data->rows(), data->cols());
    r = *data - basis * amplitudes;
    return r.allFinite();
  }
};

struct Projection {
  Eigen::MatrixXd amplitudes;        // terms x C
  std::vector<double> energy_share;  // per pole
  double relative_rms_residual = 0.0;
};

Projection project(const std::vector<double>& p, const Layout& l, const Eigen::VectorXd& t,
                   const Eigen::MatrixXd& data) {
  Projection r;
  Eigen::MatrixXd basis;
  const double data_energy = data.squaredNorm();
  if (!fill_basis(p.data(), l, t, basis)) {
    r.energy_share.assign(l.pairs + l.reals, 0.0);
    r.relative_rms_residual = std::numeric_limits<double>::infinity();
    return r;
  }
  r.amplitudes = basis.colPivHouseholderQr().solve(data);
  r.relative_rms_residual = std::sqrt((data - basis * r.amplitudes).squaredNorm() / data_energy);
  for (int j = 0; j < l.pairs; ++j) {
    const Eigen::MatrixXd term = basis.middleCols(2 * j, 2) * r.amplitudes.middleRows(2 * j, 2);
    r.energy_share.push_back(term.squaredNorm() / data_energy);
  }
  for (int j = 0; j < l.reals; ++j) {
    const int c = 2 * l.pairs + j;
    const Eigen::MatrixXd term = basis.col(c) * r.amplitudes.row(c);
    r.energy_share.push_back(term.squaredNorm() / data_energy);
  }
  return r;
}

Eigen::MatrixXd normalised(const Eigen::MatrixXd& samples) {
  Eigen::MatrixXd y = samples;
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    const double rms = std::sqrt(y.col(c).squaredNorm() / double(y.rows()));
    if (rms > 0.0) y.col(c) /= rms;
  }
  return y;
}

void check_samples(const Eigen::MatrixXd& samples, double sample_time_s, const char* what) {
  std::ostringstream message;
  if (!(sample_time_s > 0.0) || !std::isfinite(sample_time_s)) {
    message << what << ": the sample time must be finite and > 0 s (got " << sample_time_s << ")";
  } else if (samples.rows() < 8 || samples.cols() < 1) {
    message << what << ": needs at least 8 samples of at least one channel (got " << samples.rows()
            << " x " << samples.cols() << ")";
  } else if (!samples.allFinite()) {
    message << what << ": every sample must be finite";
  } else if (samples.squaredNorm() == 0.0) {
    message << what << ": every channel is identically zero";
  } else {
    return;
  }
  throw InputError(message.str());
}

}  // namespace

std::vector<std::complex<double>> matrix_pencil_poles(const Eigen::MatrixXd& samples,
                                                      double sample_time_s, int order,
                                                      double singular_value_tolerance,
                                                      int max_samples) {
  check_samples(samples, sample_time_s, "matrix_pencil_poles");
  const Eigen::Index step = std::max<Eigen::Index>(
      1, (samples.rows() + std::max(max_samples, 8) - 1) / std::max(max_samples, 8));
  const Eigen::Index n = (samples.rows() - 1) / step + 1;
  const double dt = sample_time_s * double(step);
  Eigen::MatrixXd y(n, samples.cols());
  for (Eigen::Index i = 0; i < n; ++i) y.row(i) = samples.row(i * step);
  y = normalised(y);

  // Stacked Hankel matrix: channel c contributes rows [y_c(i), ..., y_c(i + L)], i < n - L.
  const Eigen::Index L = std::max<Eigen::Index>(1, n / 3);
  const Eigen::Index rows_per_channel = n - L;
  Eigen::MatrixXd hankel(rows_per_channel * y.cols(), L + 1);
  for (Eigen::Index c = 0; c < y.cols(); ++c) {
    for (Eigen::Index i = 0; i < rows_per_channel; ++i) {
      hankel.row(c * rows_per_channel + i) = y.col(c).segment(i, L + 1).transpose();
    }
  }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(hankel, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  Eigen::Index M = order;
  if (M <= 0) {
    M = 0;
    while (M < sv.size() && sv[M] > singular_value_tolerance * sv[0]) ++M;
  }
  M = std::min<Eigen::Index>(M, L);
  if (M == 0) return {};
  const Eigen::MatrixXd V = svd.matrixV().leftCols(M);
  // Shift invariance of the signal subspace: V2 = V1 Psi, eig(Psi) = z.
  const Eigen::MatrixXd psi = V.topRows(L).colPivHouseholderQr().solve(V.bottomRows(L));
  const Eigen::VectorXcd z = eigenvalues_of(psi);
  std::vector<std::complex<double>> poles;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (!(std::abs(z[i]) > 1e-300)) continue;
    // A real negative z is an oscillation at the (decimated) Nyquist frequency with no
    // conjugate partner: no continuous pole, an artefact of the order; drop it.
    if (is_real(z[i]) && z[i].real() < 0.0) continue;
    poles.push_back(std::log(z[i]) / dt);
  }
  return canonical_poles(poles);
}

DampingFit fit_damped_modes(const Eigen::MatrixXd& samples, double sample_time_s,
                            const DampingEstimateOptions& options) {
  check_samples(samples, sample_time_s, "fit_damped_modes");
  const auto start = std::chrono::steady_clock::now();
  DampingFit fit;
  std::vector<std::complex<double>> poles;
  if (options.initial_poles.empty()) {
    fit.method = "matrix pencil (Hua & Sarkar 1990) initial poles, Ceres variable-projection fit";
    poles = matrix_pencil_poles(samples, sample_time_s, options.pencil_order,
                                options.singular_value_tolerance, options.pencil_max_samples);
  } else {
    fit.method = "given initial poles, Ceres variable-projection fit";
    poles = canonical_poles(options.initial_poles);
  }
  const Eigen::MatrixXd data = normalised(samples);
  const Eigen::VectorXd t =
      Eigen::VectorXd::LinSpaced(samples.rows(), 0.0, sample_time_s * double(samples.rows() - 1));

  // Drop the poles the data do not carry (they would make the fit ill-posed).
  {
    const Layout l = layout_of(poles);
    const Projection p = project(to_parameters(poles), l, t, data);
    std::vector<std::complex<double>> kept;
    const std::vector<std::complex<double>> ordered = to_poles(to_parameters(poles).data(), l);
    for (std::size_t j = 0; j < ordered.size(); ++j) {
      if (p.energy_share[j] >= options.min_energy_share) kept.push_back(ordered[j]);
    }
    poles = kept;
  }
  fit.initial_poles = poles;
  if (poles.empty()) {
    fit.message = "no pole carries a significant share of the response";
    return fit;
  }

  const Layout layout = layout_of(poles);
  std::vector<double> parameters = to_parameters(poles);
  auto* functor = new VarProResidual{&data, &t, layout};
  auto* cost = new ceres::DynamicNumericDiffCostFunction<VarProResidual, ceres::CENTRAL>(functor);
  cost->AddParameterBlock(layout.parameters());
  cost->SetNumResiduals(static_cast<int>(data.size()));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, parameters.data());
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.gradient_tolerance = 1e-16;
  solver_options.logging_type = ceres::SILENT;
  solver_options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);

  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.message = summary.message;
  fit.iterations = static_cast<int>(summary.iterations.size());
  const Projection p = project(parameters, layout, t, data);
  fit.relative_rms_residual = p.relative_rms_residual;
  const std::vector<std::complex<double>> fitted = to_poles(parameters.data(), layout);
  for (std::size_t j = 0; j < fitted.size(); ++j) {
    fit.poles.push_back({fitted[j], int(j) < layout.pairs, p.energy_share[j]});
  }
  fit.fit_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return fit;
}

Mode fitted_mode(const DampingFit& fit, const Mode& reference) {
  if (!reference.found) return {};
  auto nearest = [&](std::complex<double> target, bool oscillatory, int exclude) {
    int best = -1;
    double distance = std::numeric_limits<double>::infinity();
    for (int j = 0; j < int(fit.poles.size()); ++j) {
      if (j == exclude || fit.poles[j].oscillatory != oscillatory) continue;
      const double d = std::abs(fit.poles[j].s - target);
      if (d < distance) {
        distance = d;
        best = j;
      }
    }
    return best;
  };
  if (reference.oscillatory) {
    const std::complex<double> target(reference.root1.real(), std::abs(reference.root1.imag()));
    const int j = nearest(target, true, -1);
    if (j < 0) return {};
    return mode_from_roots(fit.poles[j].s, std::conj(fit.poles[j].s));
  }
  const int a = nearest(reference.root1, false, -1);
  if (a < 0) return {};
  if (reference.single_root) return mode_from_root(fit.poles[a].s);
  const int b = nearest(reference.root2, false, a);
  if (b < 0) return {};
  return mode_from_roots(fit.poles[a].s, fit.poles[b].s);
}

Mode dominant_oscillatory_mode(const DampingFit& fit) {
  int best = -1;
  for (int j = 0; j < int(fit.poles.size()); ++j) {
    if (fit.poles[j].oscillatory &&
        (best < 0 || fit.poles[j].energy_share > fit.poles[best].energy_share)) {
      best = j;
    }
  }
  if (best < 0) return {};
  return mode_from_roots(fit.poles[best].s, std::conj(fit.poles[best].s));
}

}  // namespace morphfq
