#pragma once
// Newmark-β time integration of M ü + C u̇ + K u = f(t) with constant matrices (seed §2.6).
// β = 1/4, γ = 1/2 is the average-acceleration (trapezoidal) rule: unconditionally stable, second-order,
// energy-conserving for undamped linear systems. β = 1/6, γ = 1/2 is linear acceleration. The effective
// matrix K + M/(β dt²) + γ C/(β dt) is factorised once (CHOLMOD); each step is one forward/back solve.

#include <Eigen/Sparse>

#include "engine/sparse_ldlt.hpp"

namespace viaduct {

struct NewmarkParameters {
  double dt_s = 1e-3;
  double beta = 0.25;
  double gamma = 0.5;
  double alpha_m = 0.0;  // Wood–Bossak–Zienkiewicz α (engine/newmark_recurrence.hpp); 0: plain Newmark
};

class NewmarkIntegrator {
 public:
  // Throws std::invalid_argument for a non-positive dt or β, and std::runtime_error if the effective
  // matrix is not positive definite.
  NewmarkIntegrator(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                    const Eigen::SparseMatrix<double>& K, NewmarkParameters p);
  NewmarkIntegrator(const NewmarkIntegrator&) = delete;
  NewmarkIntegrator& operator=(const NewmarkIntegrator&) = delete;

  // Sets u₀, u̇₀ and solves M ü₀ = f₀ − C u̇₀ − K u₀ for a consistent initial acceleration.
  void initialise(const Eigen::VectorXd& u0, const Eigen::VectorXd& v0, const Eigen::VectorXd& f0);
  // Advances one step to t + dt with the load f(t + dt).
  void step(const Eigen::VectorXd& f_next);

  double time() const { return t_; }
  const Eigen::VectorXd& displacement() const { return u_; }
  // The state is kept as (u, w₁, w₂) (engine/newmark_recurrence.hpp): velocity and acceleration are
  // recovered from it, by DOF through state(), or as whole vectors (a pass each: not for every step).
  NewmarkStateView state() const { return {u_.data(), w_.data(), w2_.data(), &recurrence_}; }
  Eigen::VectorXd velocity() const;
  Eigen::VectorXd acceleration() const;
  const NewmarkParameters& parameters() const { return p_; }
  // max |u| over the DOFs after the last step, found during it; NaN if any entry is NaN.
  double max_abs_displacement() const { return max_abs_displacement_; }

 private:
  const Eigen::SparseMatrix<double>& M_;
  const Eigen::SparseMatrix<double>& C_;
  const Eigen::SparseMatrix<double>& K_;
  NewmarkParameters p_;
  NewmarkRecurrence recurrence_;
  // K_eff = L D Lᵀ once (AMD: fewest entries, fastest solve); a step solves in place, allocating nothing.
  LdltFactor effective_;
  PermutedPairRows inertia_damping_;  // M w₁ + C w₂ of the right-hand side, taken inside the solve
  Eigen::VectorXd u_, w_, w2_, rhs_;
  double t_ = 0.0;
  double max_abs_displacement_ = 0.0;
};

}  // namespace viaduct
