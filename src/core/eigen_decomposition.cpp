#include "morphfq/core/eigen_decomposition.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

namespace morphfq {

Eigen::VectorXcd eigenvalues_of(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
}

EigenDecomposition eigen_decomposition(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A, true);
  EigenDecomposition d;
  d.values = solver.eigenvalues();
  d.right = solver.eigenvectors();
  d.left = d.right.inverse();
  return d;
}

}  // namespace morphfq
