#include "engine/newmark.hpp"

#include <stdexcept>

namespace viaduct {

NewmarkIntegrator::NewmarkIntegrator(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                                     const Eigen::SparseMatrix<double>& K, NewmarkParameters p)
    : M_(M), C_(C), K_(K), p_(p) {
  if (!(p.dt_s > 0)) throw std::invalid_argument("Newmark: dt must be > 0");
  if (!(p.beta > 0) || !(p.gamma > 0)) throw std::invalid_argument("Newmark: beta and gamma must be > 0");
  const double dt = p.dt_s, b = p.beta, g = p.gamma;
  c0_ = 1.0 / (b * dt * dt);
  c1_ = g / (b * dt);
  c2_ = 1.0 / (b * dt);
  c3_ = 1.0 / (2.0 * b) - 1.0;
  c4_ = g / b - 1.0;
  c5_ = dt / 2.0 * (g / b - 2.0);
  c6_ = dt * (1.0 - g);
  c7_ = g * dt;
  Eigen::SparseMatrix<double> K_eff = K + c0_ * M + c1_ * C;
  effective_ = LdltFactor(K_eff, FillOrdering::amd, "Newmark: effective matrix K + M/(β dt²) + γC/(β dt)");
  inertia_damping_ = PermutedPairRows(M, C, effective_.permutation());
  const auto n = K.rows();
  u_ = v_ = a_ = rhs_ = w_ = w2_ = Eigen::VectorXd::Zero(n);
}

void NewmarkIntegrator::initialise(const Eigen::VectorXd& u0, const Eigen::VectorXd& v0, const Eigen::VectorXd& f0) {
  u_ = u0;
  v_ = v0;
  t_ = 0.0;
  const Eigen::VectorXd r = f0 - C_ * v0 - K_ * u0;
  if (r.squaredNorm() == 0.0) {
    a_.setZero();  // at rest in equilibrium: no need to factor M
  } else {
    LdltFactor mass(M_, FillOrdering::amd, "Newmark: mass matrix");
    mass.solve(r, a_);
  }
  w_ = c0_ * u_ + c2_ * v_ + c3_ * a_;
  w2_ = c1_ * u_ + c4_ * v_ + c5_ * a_;
}

void NewmarkIntegrator::step(const Eigen::VectorXd& f_next) {
  // Forward substitution with M w₁ + C w₂ taken row by row, then the backward one with the update of
  // u, u̇, ü and of the next step's w₁, w₂ DOF by DOF: no pass of its own over the state.
  effective_.forward_newmark(inertia_damping_, f_next, w_, w2_, rhs_);
  max_abs_displacement_ = effective_.backward_newmark(rhs_, {c0_, c1_, c2_, c3_, c4_, c5_, c6_, c7_},
                                                      {u_.data(), v_.data(), a_.data(), w_.data(), w2_.data()});
  t_ += p_.dt_s;
}

}  // namespace viaduct
