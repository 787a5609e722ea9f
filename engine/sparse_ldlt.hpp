#pragma once
// A symmetric positive definite matrix factorised once, A(P,P) = L D Lᵀ (CHOLMOD simplicial LDLᵀ, fill-
// reducing permutation P), kept as plain arrays so that a time step can solve with it in place — no
// allocation — and so that single entries of A⁻¹ can be had from the elimination tree without a full
// solve: L⁻¹ e_j is non-zero only on the path from j to the tree's root, hence
//   (A⁻¹)_pq = Σ_k y_p[k] y_q[k] / D_k  over the common part of the two paths,  y_p = L⁻¹ P e_p.
// With a nested-dissection ordering (METIS) those paths are a few dozen nodes long on a track–bridge
// model (about 25 for 1 400 DOFs and for 5 900), where a full solve touches every entry of L.

#include <Eigen/Sparse>
#include <vector>

#include "engine/newmark_recurrence.hpp"
#include "engine/substitution_kernels.hpp"

namespace viaduct {

enum class FillOrdering {
  amd,    // fewest entries in L: the fastest full solve
  metis,  // nested dissection: shallow elimination tree, short paths for entries of A⁻¹
};

class LdltFactor {
 public:
  LdltFactor() = default;
  // Throws std::runtime_error (with `what`) if A is not positive definite. Reads A's lower triangle.
  LdltFactor(const Eigen::SparseMatrix<double>& A, FillOrdering ordering, const char* what = "matrix");

  int size() const { return n_; }
  long entries_of_L() const { return static_cast<long>(Li_.size()); }
  // x = A⁻¹ b (x resized to size() if needed, else nothing is allocated; x may be b).
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);
  // x = A⁻¹ (f + M w₁ + C w₂) for the Newmark right-hand side, with the rows of M and C taken inside
  // the forward substitution (by rows of L): the products run in the shadow of the substitution's
  // dependency chain instead of in a pass of their own. `rows` must come from this factor's ordering.
  void solve_newmark(const class PermutedPairRows& rows, const Eigen::VectorXd& f, const Eigen::VectorXd& w1,
                     const Eigen::VectorXd& w2, Eigen::VectorXd& x);
  // Its forward half alone: z = L⁻¹ P (f + M w₁ + C w₂), for backward().
  void forward_newmark(const class PermutedPairRows& rows, const Eigen::VectorXd& f, Eigen::Ref<const Eigen::VectorXd> w1,
                       Eigen::Ref<const Eigen::VectorXd> w2, Eigen::VectorXd& z) const;
  const std::vector<int>& permutation() const { return perm_; }
  // The two halves of solve, for updates between them: z = L⁻¹ P b (permuted, before D⁻¹), then
  // x = Pᵀ L⁻ᵀ D⁻¹ z (z is overwritten). Entries of A⁻¹ b are path sums of z: path_sum(…, z).
  void forward(const Eigen::VectorXd& b, Eigen::VectorXd& z) const;
  void backward(Eigen::VectorXd& z, Eigen::VectorXd& x) const;
  // backward() with the Newmark update of each DOF done as soon as its new displacement u' is known, in
  // the shadow of the substitution's dependency chain instead of in a pass of its own: the state is
  // (u, w₁, w₂) of engine/newmark_recurrence.hpp, in the original numbering; z is overwritten.
  // Returns max |u'|, NaN if any u' is NaN.
  double backward_newmark(Eigen::VectorXd& z, const NewmarkRecurrence& r, double* u, double* w1, double* w2) const;
  // The same three for k right-hand sides at once (issue 20: cases that share the step matrix), 1 ≤ k ≤
  // max_block, every vector n × k interleaved (x[i k + c]: F, the state U, W1, W2 and X in the original
  // numbering, Z permuted). Each column takes exactly the operations, in the same order, of the
  // one-column functions above (which are these at k = 1), so it comes out bit for bit as if solved
  // alone; the columns fill each other's waits in the substitution's dependency chain and SIMD lanes.
  static constexpr int max_block = 16;
  void forward_newmark_block(int k, const PermutedPairRows& rows, const double* F, const double* W1, const double* W2,
                             double* Z) const;
  void backward_newmark_block(int k, double* Z, const NewmarkRecurrence& r, double* U, double* W1, double* W2,
                              double* worst) const;
  void backward_block(int k, double* Z, double* X) const;
  // The update of one DOF p to its new displacement s, as backward_newmark does it.
  static void newmark_update(const NewmarkRecurrence& r, double* u, double* w1, double* w2, int p, double s) {
    const double u_old = u[p], a = w1[p], b = w2[p];
    u[p] = s;
    w1[p] = r.k[0] * s + r.k[1] * u_old + r.k[2] * a + r.k[3] * b;
    w2[p] = r.k[4] * s + r.k[5] * u_old + r.k[6] * a + r.k[7] * b;
  }
  // Σ_d y_over_d[d] z[node[d]] = (A⁻¹ b)_p for the path of p and z = forward(b).
  static double path_sum(const int* node, const double* y_over_d, int depth, const Eigen::VectorXd& z) {
    double s = 0.0;
    for (int d = 0; d <= depth; ++d) s += y_over_d[d] * z[node[d]];
    return s;
  }

  // The elimination-tree path of DOF p (original numbering) and y = L⁻¹ P e_p on it, indexed by depth
  // (0 = root): node[d], y[d] and y_over_d[d] = y[d]/D for d ≤ depth. Arrays need max_depth() + 1 entries.
  // Returns the depth of p's node.
  int inverse_path(int p, int* node, double* y, double* y_over_d);
  int max_depth() const { return max_depth_; }

  // The factor as the kernels read it (engine/substitution_kernels.hpp); rows may be null (backward only).
  kernels::FactorArrays arrays(const PermutedPairRows* rows) const;

  // Σ over the common part of two paths from inverse_path: (A⁻¹)_pq.
  static double inverse_entry(const int* node_p, const double* y_over_d_p, int depth_p, const int* node_q, const double* y_q,
                              int depth_q) {
    double s = 0.0;
    const int d_max = depth_p < depth_q ? depth_p : depth_q;
    for (int d = 0; d <= d_max && node_p[d] == node_q[d]; ++d) s += y_over_d_p[d] * y_q[d];
    return s;
  }

 private:
  int n_ = 0;
  std::vector<int> perm_;          // permuted k ↔ original perm_[k]
  std::vector<int> iperm_;         // original p ↔ permuted iperm_[p]
  std::vector<int> Lp_, Li_;       // strictly lower part of L by columns, rows ascending
  std::vector<double> Lx_, dinv_;  // L's values, 1/D
  std::vector<int> Rp_, Rj_;       // the same strictly lower part by rows (columns ascending)
  std::vector<double> Rx_;
  std::vector<int> parent_, depth_;  // elimination tree
  int max_depth_ = 0;
  Eigen::VectorXd work_;           // permuted right-hand side (solve)
  std::vector<double> path_work_;  // zero between calls (inverse_path)
};

// The rows of two matrices M, C (same size) on their union pattern, in a factor's order: row k holds
// original row perm[k], columns in the original numbering, values interleaved (m, c).
class PermutedPairRows {
 public:
  PermutedPairRows() = default;
  PermutedPairRows(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C, const std::vector<int>& perm);

 private:
  friend class LdltFactor;
  // Each matrix keeps its own pattern: on a track C is the pads' and ballast's dashpots alone, a few
  // entries on one rail row in three, where M has the rail's full consistent-mass band.
  std::vector<int> mp_, mcol_, cp_, ccol_;
  std::vector<double> mval_, cval_;
};

}  // namespace viaduct
