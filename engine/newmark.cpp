#include "engine/newmark.hpp"

#include <stdexcept>
#include <string>

namespace viaduct {

PermutedPairRows::PermutedPairRows(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                                   const std::vector<int>& perm) {
  const int n = static_cast<int>(M.rows());
  // Row i of a symmetric matrix is its column i; explicit zeros are dropped.
  auto rows_of = [&](const Eigen::SparseMatrix<double>& A, std::vector<int>& p, std::vector<int>& col, std::vector<double>& val) {
    Eigen::SparseMatrix<double> S = A;
    S.makeCompressed();
    p.assign(n + 1, 0);
    for (int k = 0; k < n; ++k) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(S, perm[k]); it; ++it)
        if (it.value() != 0.0) {
          col.push_back(static_cast<int>(it.row()));
          val.push_back(it.value());
        }
      p[k + 1] = static_cast<int>(col.size());
    }
  };
  rows_of(M, mp_, mcol_, mval_);
  rows_of(C, cp_, ccol_, cval_);
}

kernels::FactorArrays PermutedPairRows::with(kernels::FactorArrays a) const {
  a.mp = mp_.data();
  a.mcol = mcol_.data();
  a.mval = mval_.data();
  a.cp = cp_.data();
  a.ccol = ccol_.data();
  a.cval = cval_.data();
  return a;
}

NewmarkSystem::NewmarkSystem(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& M,
                             const Eigen::SparseMatrix<double>& C, FillOrdering ordering, const char* what)
    : factor_(A, ordering, what), rows_(M, C, factor_.permutation()) {}

static void check_newmark_block(int k) {
  if (k < 1 || k > NewmarkSystem::max_block)
    throw std::invalid_argument("NewmarkSystem: block of " + std::to_string(k) + " columns, expected 1 to " +
                                std::to_string(NewmarkSystem::max_block));
}

void NewmarkSystem::forward(int k, const double* F, const double* W1, const double* W2, double* Z) const {
  check_newmark_block(k);
  kernels::kernels().forward_newmark(k, arrays(), F, W1, W2, Z);
}

void NewmarkSystem::backward_update(int k, double* Z, const NewmarkRecurrence& r, double* U, double* W1, double* W2,
                                    double* worst) const {
  check_newmark_block(k);
  kernels::kernels().backward_newmark(k, factor_.arrays(), Z, r, U, W1, W2, worst);
}

NewmarkIntegrator::NewmarkIntegrator(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                                     const Eigen::SparseMatrix<double>& K, const NewmarkRecurrence& scheme)
    : M_(M), C_(C), K_(K), scheme_(scheme), system_(M, C, K, scheme) {
  u_ = w_ = w2_ = rhs_ = f_prev_ = f_alpha_ = Eigen::VectorXd::Zero(K.rows());
}

void NewmarkIntegrator::initialise(const Eigen::VectorXd& u0, const Eigen::VectorXd& v0, const Eigen::VectorXd& f0) {
  u_ = u0;
  t_ = 0.0;
  const Eigen::VectorXd r = f0 - C_ * v0 - K_ * u0;
  Eigen::VectorXd a0 = Eigen::VectorXd::Zero(u0.size());
  if (r.squaredNorm() != 0.0) {  // at rest in equilibrium there is no need to factor M
    LdltFactor mass(M_, FillOrdering::amd, "Newmark: mass matrix");
    mass.solve(r, a0);
  }
  const NewmarkRecurrence& c = scheme_;
  w_ = c.m0 * u_ + c.m2 * v0 + c.m3 * a0;
  w2_ = c.c1 * u_ + c.d4 * v0 + c.d5 * a0;
  f_prev_ = f0;
}

void NewmarkIntegrator::step(const Eigen::VectorXd& f_next) {
  const double* f = f_next.data();
  if (scheme_.alpha_f != 0.0) {  // the load at the α_f point, f_{n+1−α_f} = (1 − α_f) f_{n+1} + α_f f_n
    f_alpha_ = (1 - scheme_.alpha_f) * f_next + scheme_.alpha_f * f_prev_;
    f_prev_ = f_next;
    f = f_alpha_.data();
  }
  system_.step(1, scheme_, f, u_.data(), w_.data(), w2_.data(), rhs_.data(), &max_abs_displacement_);
  t_ += scheme_.dt_s;
}

Eigen::VectorXd NewmarkIntegrator::velocity() const {
  Eigen::VectorXd v(u_.size());
  const NewmarkStateView s = state();
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = s.velocity()[static_cast<int>(i)];
  return v;
}

Eigen::VectorXd NewmarkIntegrator::acceleration() const {
  Eigen::VectorXd a(u_.size());
  const NewmarkStateView s = state();
  for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = s.acceleration()[static_cast<int>(i)];
  return a;
}

}  // namespace viaduct
