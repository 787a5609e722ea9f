#pragma once
// Natural frequencies and mode shapes: K φ = ω² M φ, sparse, by shift-invert Lanczos (Spectra).

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

namespace viaduct {

struct ModalResult {
  std::vector<double> frequencies_hz;  // ascending
  Eigen::MatrixXd shapes;              // one column per mode, M-normalised: φᵀ M φ = 1
};

// The n_modes lowest modes of the symmetric pencil (K, M); M positive definite, K semi-definite.
// Throws std::runtime_error if the eigensolver does not converge.
ModalResult compute_modes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M, int n_modes);

// The n_modes modes nearest σ = (2π f_target)² (shift-invert with a sparse LU, K − σM indefinite).
ModalResult compute_modes_near(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M, int n_modes,
                               double target_hz);

}  // namespace viaduct
