#pragma once
// Second methods for the mode tests: Eigen's eigen-solver and its eigenvectors.
#include <complex>

#include <Eigen/Core>

namespace morphfq::test {

/// Participation shares of one root in (alpha, q) and in (V, theta).
struct Shares {
  double short_period = 0.0, phugoid = 0.0;
};

/// The shares of the eigenvalue of A nearest s from Eigen's eigenvectors: p_k = |w_k v_k|
/// with the left eigenvectors the rows of the inverse of the right ones.
Shares eigenvector_shares(const Eigen::MatrixXd& A, std::complex<double> s);

/// The distance from s to the nearest element of set.
double distance_to_set(std::complex<double> s, const Eigen::VectorXcd& set);

}  // namespace morphfq::test
