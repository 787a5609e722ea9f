#include "engine/newmark.hpp"

#include <stdexcept>

namespace viaduct {

NewmarkIntegrator::NewmarkIntegrator(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                                     const Eigen::SparseMatrix<double>& K, NewmarkParameters p)
    : M_(M), C_(C), K_(K), p_(p), recurrence_(p.dt_s, p.beta, p.gamma, p.alpha_m) {
  const NewmarkRecurrence& r = recurrence_;
  Eigen::SparseMatrix<double> K_eff = K + r.m0 * M + r.c1 * C;
  effective_ = LdltFactor(K_eff, FillOrdering::amd, "Newmark: effective matrix K + M/(β dt²) + γC/(β dt)");
  inertia_damping_ = PermutedPairRows(M, C, effective_.permutation());
  const auto n = K.rows();
  u_ = w_ = w2_ = rhs_ = Eigen::VectorXd::Zero(n);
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
  const NewmarkRecurrence& c = recurrence_;
  w_ = c.m0 * u_ + c.m2 * v0 + c.m3 * a0;
  w2_ = c.c1 * u_ + c.c4 * v0 + c.c5 * a0;
}

void NewmarkIntegrator::step(const Eigen::VectorXd& f_next) {
  // Forward substitution with M w₁ + C w₂ taken row by row, then the backward one with the update of
  // u and of the next step's w₁, w₂ DOF by DOF: no pass of its own over the state.
  effective_.forward_newmark(inertia_damping_, f_next, w_, w2_, rhs_);
  max_abs_displacement_ = effective_.backward_newmark(rhs_, recurrence_, u_.data(), w_.data(), w2_.data());
  t_ += p_.dt_s;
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
