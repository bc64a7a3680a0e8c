#include "support/eigen_reference.hpp"

#include <Eigen/Dense>

#include "morphfq/core/eigen_decomposition.hpp"
#include "morphfq/model/longitudinal_equations.hpp"

namespace morphfq::test {

Shares eigenvector_shares(const Eigen::MatrixXd& A, std::complex<double> s) {
  const EigenDecomposition eigen = eigen_decomposition(A);
  const Eigen::MatrixXcd& right = eigen.right;
  const Eigen::MatrixXcd& left = eigen.left;
  Eigen::Index i = 0;
  (eigen.values.array() - s).abs().minCoeff(&i);
  double total = 0.0;
  Eigen::VectorXd p(A.rows());
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    p[k] = std::abs(left(i, k) * right(k, i));
    total += p[k];
  }
  return {(p[kAlpha] + p[kQ]) / total, (p[kV] + p[kTheta]) / total};
}

double distance_to_set(std::complex<double> s, const Eigen::VectorXcd& set) {
  return (set.array() - s).abs().minCoeff();
}

}  // namespace morphfq::test
