#pragma once
// Newmark-family time integration of M ü + C u̇ + K u = f(t) with constant matrices (seed §2.6): the one
// integrator of every passage.
//   * NewmarkRecurrence (engine/newmark_recurrence.hpp): the scheme — β, γ and the Bossak α_m as the
//     constants of the three-vector recurrence on the state (u, w₁, w₂); SolverSettings::scheme() builds
//     it from the input, the one parameter struct.
//   * NewmarkSystem: the second-order system with its step matrix K + m0 M + c1 C factorised once, and
//     the step as its solve — k columns at once, the products M w₁ + C w₂ taken inside the forward
//     substitution and the state's update inside the backward one (engine/substitution_kernels.hpp). The
//     moving-force blocks (engine/passage.cpp) step it; the interaction solver (engine/coupled_passage.cpp)
//     corrects between its two halves (the wheels' Woodbury term) and advances the vehicles through the
//     same recurrence (NewmarkRecurrence::advance, their state kept as (u, u̇, ü)).
//   * NewmarkIntegrator: one column of it with an owned state, for a structure on its own.
// β = 1/4, γ = 1/2 is the average-acceleration (trapezoidal) rule: unconditionally stable, second-order,
// energy-conserving for undamped linear systems. β = 1/6, γ = 1/2 is linear acceleration. Bossak, HHT-α
// and generalised-α are the same recurrence with their α_m, α_f (engine/newmark_recurrence.hpp; the loads
// then at the α_f point). A new scheme of the family is its constants in NewmarkRecurrence and a test.

#include <Eigen/Sparse>
#include <vector>

#include "engine/newmark_recurrence.hpp"
#include "engine/sparse_ldlt.hpp"
#include "engine/substitution_kernels.hpp"

namespace viaduct {

// The rows of two matrices M, C (same size) on their union pattern, in a factor's order: row k holds
// original row perm[k], columns in the original numbering, values interleaved (m, c).
class PermutedPairRows {
 public:
  PermutedPairRows() = default;
  PermutedPairRows(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C, const std::vector<int>& perm);
  // The factor's arrays with these rows: what the kernels' forward substitution reads.
  kernels::FactorArrays with(kernels::FactorArrays factor) const;

 private:
  // Each matrix keeps its own pattern: on a track C is the pads' and ballast's dashpots alone, a few
  // entries on one rail row in three, where M has the rail's full consistent-mass band.
  std::vector<int> mp_, mcol_, cp_, ccol_;
  std::vector<double> mval_, cval_;
};

class NewmarkSystem {
 public:
  NewmarkSystem() = default;
  // The step matrix K + m0 M + c1 C (m0 = c1 = 0: K, a static solve) factorised with `ordering`: AMD
  // gives the fewest entries (the fastest full solve), METIS the short elimination-tree paths the
  // interaction solver reads entries of its inverse from. Throws std::runtime_error (with `what`) if it is
  // not positive definite.
  NewmarkSystem(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C, const Eigen::SparseMatrix<double>& K,
                double m0, double c1, FillOrdering ordering, const char* what)
      : NewmarkSystem(K + m0 * M + c1 * C, M, C, ordering, what) {}
  // The same with the step matrix A = K + m0 M + c1 C already assembled (the interaction solver keeps it).
  NewmarkSystem(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                FillOrdering ordering, const char* what);
  NewmarkSystem(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C, const Eigen::SparseMatrix<double>& K,
                const NewmarkRecurrence& scheme, FillOrdering ordering = FillOrdering::amd,
                const char* what = "Newmark: effective matrix K + M/(β dt²) + γC/(β dt)")
      : NewmarkSystem(M, C, K, scheme.m0, scheme.c1, ordering, what) {}

  int size() const { return factor_.size(); }
  static constexpr int max_block = LdltFactor::max_block;
  // The factor, for entries of the step matrix's inverse (LdltFactor::inverse_path) and plain solves.
  LdltFactor& factor() { return factor_; }
  const LdltFactor& factor() const { return factor_; }
  kernels::FactorArrays arrays() const { return rows_.with(factor_.arrays()); }

  // One step of k ≤ max_block columns, every vector n × k interleaved (x[i k + c]; F, U, W1, W2 in the
  // original numbering, Z the permuted work vector): its two halves, for a correction between them,
  //   forward:  Z = L⁻¹ P (F + M W1 + C W2)
  //   backward_update: U' = the solution, and the next W1, W2 of the recurrence, DOF by DOF as each u'
  //   is known; worst[c] = max |u'| of column c, NaN if any is NaN,
  // and both at once. Each column takes exactly the arithmetic of k = 1, in the same order: bit for bit
  // the column solved alone.
  void forward(int k, const double* F, const double* W1, const double* W2, double* Z) const;
  void backward_update(int k, double* Z, const NewmarkRecurrence& r, double* U, double* W1, double* W2, double* worst) const;
  void step(int k, const NewmarkRecurrence& r, const double* F, double* U, double* W1, double* W2, double* Z,
            double* worst) const {
    forward(k, F, W1, W2, Z);
    backward_update(k, Z, r, U, W1, W2, worst);
  }
  // The backward half without the update: X = A⁻¹ b from Z = forward(b) (a static solve, W1 = W2 = 0).
  void backward(int k, double* Z, double* X) const { factor_.backward_block(k, Z, X); }

  // The recurrence's update of one DOF p to its new displacement s, as backward_update does it: also
  // what steps the reference solver's structure (engine/coupled_passage.cpp).
  static void update(const NewmarkRecurrence& r, double* u, double* w1, double* w2, int p, double s) {
    const double u_old = u[p], a = w1[p], b = w2[p];
    u[p] = r.displacement(s, u_old);
    w1[p] = r.k[0] * s + r.k[1] * u_old + r.k[2] * a + r.k[3] * b;
    w2[p] = r.k[4] * s + r.k[5] * u_old + r.k[6] * a + r.k[7] * b;
  }

 private:
  LdltFactor factor_;
  PermutedPairRows rows_;  // M w₁ + C w₂ of the right-hand side, taken inside the forward substitution
};

class NewmarkIntegrator {
 public:
  // The scheme is checked where it is built (NewmarkRecurrence's constructor, SolverSettings::scheme());
  // throws std::runtime_error if the effective matrix is not positive definite.
  NewmarkIntegrator(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                    const Eigen::SparseMatrix<double>& K, const NewmarkRecurrence& scheme);
  NewmarkIntegrator(const NewmarkIntegrator&) = delete;
  NewmarkIntegrator& operator=(const NewmarkIntegrator&) = delete;

  // Sets u₀, u̇₀ and solves M ü₀ = f₀ − C u̇₀ − K u₀ for a consistent initial acceleration.
  void initialise(const Eigen::VectorXd& u0, const Eigen::VectorXd& v0, const Eigen::VectorXd& f0);
  // Advances one step to t + dt with the load f(t + dt) (and, for α_f > 0, the last step's f(t)).
  void step(const Eigen::VectorXd& f_next);

  double time() const { return t_; }
  const Eigen::VectorXd& displacement() const { return u_; }
  // The state is kept as (u, w₁, w₂) (engine/newmark_recurrence.hpp): velocity and acceleration are
  // recovered from it, by DOF through state(), or as whole vectors (a pass each: not for every step).
  NewmarkStateView state() const { return {u_.data(), w_.data(), w2_.data(), &scheme_}; }
  Eigen::VectorXd velocity() const;
  Eigen::VectorXd acceleration() const;
  const NewmarkRecurrence& scheme() const { return scheme_; }
  // max |u| over the DOFs after the last step, found during it; NaN if any entry is NaN.
  double max_abs_displacement() const { return max_abs_displacement_; }

 private:
  const Eigen::SparseMatrix<double>& M_;
  const Eigen::SparseMatrix<double>& C_;
  const Eigen::SparseMatrix<double>& K_;
  NewmarkRecurrence scheme_;
  NewmarkSystem system_;  // K_eff = L D Lᵀ once (AMD); a step solves in place, allocating nothing
  Eigen::VectorXd u_, w_, w2_, rhs_;
  Eigen::VectorXd f_prev_, f_alpha_;  // the last load and the α_f-point load (α_f > 0 only)
  double t_ = 0.0;
  double max_abs_displacement_ = 0.0;
};

}  // namespace viaduct
