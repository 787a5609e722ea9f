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
  const std::vector<int>& permutation() const { return perm_; }
  // The two halves of solve, for updates between them: z = L⁻¹ P b (permuted, before D⁻¹), then
  // x = Pᵀ L⁻ᵀ D⁻¹ z (z is overwritten). Entries of A⁻¹ b are path sums of z: path_sum(…, z).
  void forward(const Eigen::VectorXd& b, Eigen::VectorXd& z) const;
  void backward(Eigen::VectorXd& z, Eigen::VectorXd& x) const;
  // backward() for k right-hand sides at once (issue 20), 1 ≤ k ≤ max_block, n × k interleaved (x[i k + c]:
  // Z permuted, X in the original numbering); each column bit for bit as if solved alone. The Newmark
  // step's fused halves over the same factor are NewmarkSystem's (engine/newmark.hpp).
  static constexpr int max_block = 16;
  void forward_block(int k, const double* B, double* Z) const;  // forward(): B original, Z permuted
  void backward_block(int k, double* Z, double* X) const;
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

  // The factor as the kernels read it (engine/substitution_kernels.hpp), without M and C (PermutedPairRows
  // adds them: engine/newmark.hpp).
  kernels::FactorArrays arrays() const;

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

}  // namespace viaduct
