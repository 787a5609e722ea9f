#include "engine/modes.hpp"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/MatOp/SymShiftInvert.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "engine/sparse_ldlt.hpp"

namespace viaduct {
namespace {

// y = (K − σM)⁻¹ x for Spectra's shift-invert mode, with a CHOLMOD factorisation: K − σM is symmetric
// positive definite for σ < 0, and the AMD ordering (deterministic, unlike CHOLMOD's default choice that
// may call METIS) keeps the factor sparse.
class CholmodShiftInvert {
 public:
  using Scalar = double;
  CholmodShiftInvert(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M) : K_(K), M_(M) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    chol_ = LdltFactor(K_ - sigma * M_, FillOrdering::amd, "compute_modes: K - sigma*M");
    x_.resize(rows());
    y_.resize(rows());
  }
  void perform_op(const double* x_in, double* y_out) {
    x_ = Eigen::Map<const Eigen::VectorXd>(x_in, rows());
    chol_.solve(x_, y_);
    Eigen::Map<Eigen::VectorXd>(y_out, rows()) = y_;
  }

 private:
  const Eigen::SparseMatrix<double>& K_;
  const Eigen::SparseMatrix<double>& M_;
  LdltFactor chol_;
  Eigen::VectorXd x_, y_;
};

// Eigenpairs in ascending order, shapes M-normalised explicitly.
ModalResult sorted_modes(const Eigen::VectorXd& lambda, const Eigen::MatrixXd& vecs, const Eigen::SparseMatrix<double>& M) {
  std::vector<int> order(lambda.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return lambda[a] < lambda[b]; });
  ModalResult out;
  out.shapes.resize(vecs.rows(), static_cast<Eigen::Index>(order.size()));
  for (std::size_t k = 0; k < order.size(); ++k) {
    Eigen::VectorXd phi = vecs.col(order[k]);
    phi /= std::sqrt(phi.dot(M * phi));
    out.shapes.col(static_cast<Eigen::Index>(k)) = phi;
    out.frequencies_hz.push_back(std::sqrt(std::max(0.0, lambda[order[k]])) / (2 * M_PI));
  }
  return out;
}

}  // namespace

ModalResult compute_modes(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M, int n_modes) {
  const int n = static_cast<int>(K.rows());
  if (n_modes < 1 || n_modes >= n) throw std::invalid_argument("compute_modes: 1 <= n_modes < n_dofs");
  ModalResult out;

  if (n <= 400) {
    // Small systems: dense generalized solver, exact and simple.
    const Eigen::MatrixXd Kd(K), Md(M);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kd, Md);
    if (es.info() != Eigen::Success) throw std::runtime_error("compute_modes: dense eigensolver failed");
    out.shapes = es.eigenvectors().leftCols(n_modes);
    for (int k = 0; k < n_modes; ++k) out.frequencies_hz.push_back(std::sqrt(std::max(0.0, es.eigenvalues()[k])) / (2 * M_PI));
    return out;
  }

  // Shift below zero so that K − σM is positive definite even for a structure with rigid-body modes.
  const double sigma = -1.0;
  using OpType = CholmodShiftInvert;
  using BOpType = Spectra::SparseSymMatProd<double>;
  OpType op(K, M);
  BOpType bop(M);
  // A generous subspace: track models have dense clusters of sleeper/ballast modes that stall a small one.
  const int ncv = std::min(n, std::max(3 * n_modes + 1, n_modes + 60));
  Spectra::SymGEigsShiftSolver<OpType, BOpType, Spectra::GEigsMode::ShiftInvert> solver(op, bop, n_modes, ncv, sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 5000, 1e-11);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw std::runtime_error("compute_modes: shift-invert Lanczos did not converge");
  return sorted_modes(solver.eigenvalues(), solver.eigenvectors(), M);
}

ModalResult compute_modes_near(const Eigen::SparseMatrix<double>& K, const Eigen::SparseMatrix<double>& M, int n_modes,
                               double target_hz) {
  const int n = static_cast<int>(K.rows());
  if (n_modes < 1 || n_modes >= n) throw std::invalid_argument("compute_modes_near: 1 <= n_modes < n_dofs");
  const double sigma = std::pow(2 * M_PI * target_hz, 2);
  using OpType = Spectra::SymShiftInvert<double, Eigen::Sparse, Eigen::Sparse>;
  using BOpType = Spectra::SparseSymMatProd<double>;
  OpType op(K, M);
  BOpType bop(M);
  const int ncv = std::min(n, std::max(3 * n_modes + 1, n_modes + 40));
  Spectra::SymGEigsShiftSolver<OpType, BOpType, Spectra::GEigsMode::ShiftInvert> solver(op, bop, n_modes, ncv, sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, 5000, 1e-10);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw std::runtime_error("compute_modes_near: shift-invert Lanczos did not converge");
  return sorted_modes(solver.eigenvalues(), solver.eigenvectors(), M);
}

}  // namespace viaduct
