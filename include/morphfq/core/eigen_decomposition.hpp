#pragma once
// The eigenvalues and eigenvectors of a real square matrix, A = V diag(lambda) V^-1.
// Eigen's EigenSolver is instantiated once, in src/core/eigen_decomposition.cpp: a translation
// unit that instantiates it itself pays about 10 s of compile time at -O3, and nine did.
#include <Eigen/Core>

namespace morphfq {

struct EigenDecomposition {
  Eigen::VectorXcd values;  ///< lambda_i
  Eigen::MatrixXcd right;   ///< V: column i is the right eigenvector of lambda_i
  Eigen::MatrixXcd left;    ///< V^-1: row i is the left eigenvector of lambda_i (w_i v_i = 1)
};

/// The eigenvalues of A, without eigenvectors (Hessenberg reduction and real Schur form).
Eigen::VectorXcd eigenvalues_of(const Eigen::MatrixXd& A);

/// The eigenvalues of A with its right eigenvectors V and left eigenvectors V^-1 (V inverted
/// by LU with partial pivoting).
EigenDecomposition eigen_decomposition(const Eigen::MatrixXd& A);

}  // namespace morphfq
