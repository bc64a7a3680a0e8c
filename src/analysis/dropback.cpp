#include "morphfq/analysis/dropback.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "morphfq/analysis/modes.hpp"
#include "morphfq/core/eigen_decomposition.hpp"

namespace morphfq {

namespace {

// Gibson's criterion judges the short-term attitude response: with the whole aircraft
// (the four aircraft states first), the phugoid's part of q and theta is taken out, in modal
// form: a mode s_i with residue r_i = (c v_i)(w_i b) adds r_i (e^(s_i t) - 1)/s_i while the
// unit input is held (t <= T) and r_i (e^(s_i T) - 1)/s_i e^(s_i (t - T)) after the release.
struct PhugoidPart {
  Eigen::VectorXcd poles, q_residues, theta_residues;  // of the phugoid roots only
  // The phugoid's part of c z at time t for hold time T (residues of c).
  double at(const Eigen::VectorXcd& residues, double t, double T) const {
    std::complex<double> y = 0.0;
    for (Eigen::Index i = 0; i < poles.size(); ++i) {
      const std::complex<double> s = poles[i];
      y += t <= T ? residues[i] * (std::exp(s * t) - 1.0) / s
                  : residues[i] * (std::exp(s * T) - 1.0) / s * std::exp(s * (t - T));
    }
    return y.real();
  }
};

PhugoidPart phugoid_part(const CommandPath& path) {
  PhugoidPart part;
  if (path.A.rows() < 4 || path.A.rows() > kMaxModeStates) return part;
  const ModeAnalysis modes = identify_modes(path.A);
  if (!modes.phugoid.found) return part;
  std::vector<std::complex<double>> roots{modes.phugoid.root1};
  if (!modes.phugoid.single_root) roots.push_back(modes.phugoid.root2);
  const EigenDecomposition eigen = eigen_decomposition(path.A);
  const Eigen::VectorXcd& s = eigen.values;
  const Eigen::MatrixXcd& right = eigen.right;
  const Eigen::MatrixXcd& left = eigen.left;
  part.poles.resize(Eigen::Index(roots.size()));
  part.q_residues.resize(part.poles.size());
  part.theta_residues.resize(part.poles.size());
  for (std::size_t k = 0; k < roots.size(); ++k) {
    Eigen::Index nearest = 0;
    for (Eigen::Index i = 1; i < s.size(); ++i) {
      if (std::abs(s[i] - roots[k]) < std::abs(s[nearest] - roots[k])) nearest = i;
    }
    const std::complex<double> wb = (left.row(nearest) * path.b.cast<std::complex<double>>())(0);
    part.poles[Eigen::Index(k)] = s[nearest];
    part.q_residues[Eigen::Index(k)] =
        (path.c_q.cast<std::complex<double>>() * right.col(nearest))(0) * wb;
    part.theta_residues[Eigen::Index(k)] =
        (path.c_theta.cast<std::complex<double>>() * right.col(nearest))(0) * wb;
  }
  if ((part.poles.array() == std::complex<double>(0.0)).any()) return {};  // no modal form
  return part;
}

}  // namespace

bool dropback_satisfactory(double x, double y) {
  return x >= 0.0 && y >= 1.0 && y <= 3.0 && x <= 0.3 - 0.12 * (y - 1.0);
}

DropbackResult gibson_dropback(const CommandPath& path, const DropbackOptions& options) {
  const double T = options.hold_time_s;
  if (!(T > 0.0) || !std::isfinite(T)) {
    throw std::invalid_argument("gibson_dropback: hold_time_s must be finite and > 0");
  }
  const Eigen::Index n = path.A.rows();
  // Exact step response on a grid: the augmented exponential exp([[A, b], [0, 0]] h) gives
  // z(k+1) = Phi z(k) + Gamma u for a held input.
  constexpr int kSteps = 2000;
  const double h = T / kSteps;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M.topLeftCorner(n, n) = path.A * h;
  M.topRightCorner(n, 1) = path.b * h;
  const Eigen::MatrixXd E = M.exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(n, n);
  const Eigen::VectorXd Gamma = E.topRightCorner(n, 1);
  const PhugoidPart phugoid = phugoid_part(path);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  DropbackResult r;
  double q_peak = 0.0;
  for (int k = 1; k <= kSteps; ++k) {  // held: u = 1
    z = Phi * z + Gamma;
    const double q = path.c_q.dot(z) - phugoid.at(phugoid.q_residues, k * h, T);
    if (std::abs(q) > std::abs(q_peak)) q_peak = q;
  }
  const double q_ss = path.c_q.dot(z) - phugoid.at(phugoid.q_residues, T, T);
  const double theta_release = path.c_theta.dot(z) - phugoid.at(phugoid.theta_residues, T, T);
  for (int k = 0; k < kSteps; ++k) z = Phi * z;  // released: u = 0, as long again
  const double theta_after = path.c_theta.dot(z) - phugoid.at(phugoid.theta_residues, 2.0 * T, T);
  if (!std::isfinite(q_ss) || q_ss == 0.0) return r;
  r.available = true;
  r.q_ss = q_ss;
  r.q_peak = q_peak;
  r.dropback_rad = theta_release - theta_after;
  r.dropback_ratio_s = r.dropback_rad / q_ss;
  r.peak_ratio = q_peak / q_ss;
  r.satisfactory = dropback_satisfactory(r.dropback_ratio_s, r.peak_ratio);
  return r;
}

}  // namespace morphfq
