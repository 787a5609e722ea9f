#include "engine/sparse_ldlt.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>

namespace viaduct {

LdltFactor::LdltFactor(const Eigen::SparseMatrix<double>& A_in, FillOrdering ordering, const char* what) {
  Eigen::SparseMatrix<double> A = A_in;
  A.makeCompressed();
  n_ = static_cast<int>(A.rows());
  cholmod_common c;
  cholmod_start(&c);
  c.nmethods = 1;
  c.method[0].ordering = ordering == FillOrdering::metis ? CHOLMOD_METIS : CHOLMOD_AMD;
  c.postorder = 1;
  c.supernodal = CHOLMOD_SIMPLICIAL;
  c.final_ll = 0;
  c.print = 0;
  c.error_handler = nullptr;
  cholmod_sparse S{};
  S.nrow = S.ncol = static_cast<std::size_t>(n_);
  S.nzmax = static_cast<std::size_t>(A.nonZeros());
  S.p = A.outerIndexPtr();
  S.i = A.innerIndexPtr();
  S.x = A.valuePtr();
  S.stype = -1;  // symmetric, lower triangle read
  S.itype = CHOLMOD_INT;
  S.xtype = CHOLMOD_REAL;
  S.dtype = CHOLMOD_DOUBLE;
  S.sorted = 1;
  S.packed = 1;
  cholmod_factor* L = nullptr;
  {
    // METIS keeps its random-number state in globals (GKlib) and reseeds it at every call: analyses run
    // one at a time, so that concurrent campaign threads get the same ordering — and so bit-identical
    // results — as a single thread.
    static std::mutex metis_state;
    std::unique_lock<std::mutex> lock(metis_state, std::defer_lock);
    if (ordering == FillOrdering::metis) lock.lock();
    L = cholmod_analyze(&S, &c);
    if (L == nullptr && ordering == FillOrdering::metis) {  // a CHOLMOD built without METIS: its own ND
      c.method[0].ordering = CHOLMOD_NESDIS;
      L = cholmod_analyze(&S, &c);
    }
  }
  const bool ok = L != nullptr && cholmod_factorize(&S, L, &c) && c.status == CHOLMOD_OK && !L->is_super &&
                  !L->is_ll && L->minor == L->n;
  if (!ok) {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
    throw std::runtime_error(std::string(what) + " is not positive definite");
  }
  const int* Lp = static_cast<const int*>(L->p);
  const int* Li = static_cast<const int*>(L->i);
  const int* Lnz = static_cast<const int*>(L->nz);
  const double* Lx = static_cast<const double*>(L->x);
  const int* P = static_cast<const int*>(L->Perm);
  perm_.assign(P, P + n_);
  iperm_.resize(n_);
  for (int k = 0; k < n_; ++k) iperm_[perm_[k]] = k;
  Lp_.assign(n_ + 1, 0);
  dinv_.resize(n_);
  for (int j = 0; j < n_; ++j) {
    // LDLᵀ exists for indefinite matrices too: positive definite ⇔ every D_j > 0 (Sylvester).
    if (!(Lx[Lp[j]] > 0.0) || !std::isfinite(Lx[Lp[j]])) {
      cholmod_free_factor(&L, &c);
      cholmod_finish(&c);
      throw std::runtime_error(std::string(what) + " is not positive definite");
    }
    dinv_[j] = 1.0 / Lx[Lp[j]];  // the diagonal entry first: D_j
    std::vector<std::pair<int, double>> col;
    for (int q = Lp[j] + 1; q < Lp[j] + Lnz[j]; ++q) col.emplace_back(Li[q], Lx[q]);
    std::sort(col.begin(), col.end());
    for (const auto& [row, value] : col) {
      Li_.push_back(row);
      Lx_.push_back(value);
    }
    Lp_[j + 1] = static_cast<int>(Li_.size());
  }
  cholmod_free_factor(&L, &c);
  cholmod_finish(&c);
  parent_.assign(n_, -1);
  depth_.assign(n_, 0);
  for (int j = 0; j < n_; ++j)
    if (Lp_[j] < Lp_[j + 1]) parent_[j] = Li_[Lp_[j]];  // the first sub-diagonal row is j's parent
  for (int j = n_ - 1; j >= 0; --j) {
    depth_[j] = parent_[j] < 0 ? 0 : depth_[parent_[j]] + 1;
    max_depth_ = std::max(max_depth_, depth_[j]);
  }
  // By rows too, for the row-oriented forward substitution of solve_newmark.
  Rp_.assign(n_ + 1, 0);
  for (int j = 0; j < n_; ++j)
    for (int q = Lp_[j]; q < Lp_[j + 1]; ++q) ++Rp_[Li_[q] + 1];
  for (int i = 0; i < n_; ++i) Rp_[i + 1] += Rp_[i];
  Rj_.resize(Li_.size());
  Rx_.resize(Li_.size());
  std::vector<int> next(Rp_.begin(), Rp_.end() - 1);
  for (int j = 0; j < n_; ++j)
    for (int q = Lp_[j]; q < Lp_[j + 1]; ++q) {
      const int at = next[Li_[q]]++;
      Rj_[at] = j;
      Rx_[at] = Lx_[q];
    }
  work_ = Eigen::VectorXd::Zero(n_);
  path_work_.assign(n_, 0.0);
}

void LdltFactor::solve_newmark(const PermutedPairRows& rows, const Eigen::VectorXd& f, const Eigen::VectorXd& w1,
                               const Eigen::VectorXd& w2, Eigen::VectorXd& x) {
  forward_newmark(rows, f, w1, w2, work_);
  backward(work_, x);
}

void LdltFactor::forward_newmark(const PermutedPairRows& rows, const Eigen::VectorXd& f,
                                 Eigen::Ref<const Eigen::VectorXd> w1, Eigen::Ref<const Eigen::VectorXd> w2,
                                 Eigen::VectorXd& z) const {
  // One column of the block kernel below (its arithmetic is the one-column substitution's).
  z.resize(n_);
  forward_newmark_k<1>(rows, f.data(), w1.data(), w2.data(), z.data());
}

PermutedPairRows::PermutedPairRows(const Eigen::SparseMatrix<double>& M, const Eigen::SparseMatrix<double>& C,
                                   const std::vector<int>& perm) {
  const int n = static_cast<int>(M.rows());
  // Row i of a symmetric matrix is its column i; explicit zeros are dropped.
  auto rows_of = [&](const Eigen::SparseMatrix<double>& A, std::vector<int>& p, std::vector<int>& col,
                     std::vector<double>& val) {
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

void LdltFactor::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  forward(b, work_);
  backward(work_, x);
}

void LdltFactor::forward(const Eigen::VectorXd& b, Eigen::VectorXd& z) const {
  z.resize(n_);
  double* y = z.data();
  for (int k = 0; k < n_; ++k) y[k] = b[perm_[k]];
  for (int j = 0; j < n_; ++j) {
    const double yj = y[j];
    for (int q = Lp_[j]; q < Lp_[j + 1]; ++q) y[Li_[q]] -= Lx_[q] * yj;
  }
}

void LdltFactor::backward(Eigen::VectorXd& z, Eigen::VectorXd& x) const {
  x.resize(n_);
  backward_k<1>(z.data(), x.data());
}

double LdltFactor::backward_newmark(Eigen::VectorXd& z, const NewmarkRecurrence& r, double* u, double* w1, double* w2) const {
  double worst = 0.0;
  backward_newmark_k<1>(z.data(), r, u, w1, w2, &worst);
  return worst;
}

// ---- k right-hand sides (issue 20), every vector n × k interleaved (x[i k + c]); k = 1 is the one-column
// case. Column c of each kernel is the one-column arithmetic, statement for statement: the inner loops
// over c are what the columns share (contiguous, so SIMD lanes where -march has them).

template <int K>
void LdltFactor::forward_newmark_k(const PermutedPairRows& rows, const double* __restrict F, const double* __restrict W1,
                                   const double* __restrict W2, double* __restrict Z) const {
  const int* perm = perm_.data();
  const int* mp = rows.mp_.data();
  const int* mcol = rows.mcol_.data();
  const double* mv = rows.mval_.data();
  const int* cp = rows.cp_.data();
  const int* ccol = rows.ccol_.data();
  const double* cv = rows.cval_.data();
  for (int k = 0; k < n_; ++k) {
    // b_k = f + (M w₁ + C w₂) of original row perm[k]: independent of the substitution chain below.
    double r0[K], r1[K], s[K];
    const double* fk = F + static_cast<std::size_t>(perm[k]) * K;
    for (int c = 0; c < K; ++c) r0[c] = fk[c], r1[c] = 0.0;
    for (int q = mp[k]; q < mp[k + 1]; ++q) {
      const double m = mv[q];
      const double* a = W1 + static_cast<std::size_t>(mcol[q]) * K;
      for (int c = 0; c < K; ++c) r0[c] += m * a[c];
    }
    for (int q = cp[k]; q < cp[k + 1]; ++q) {
      const double d = cv[q];
      const double* b = W2 + static_cast<std::size_t>(ccol[q]) * K;
      for (int c = 0; c < K; ++c) r1[c] += d * b[c];
    }
    for (int c = 0; c < K; ++c) s[c] = r0[c] + r1[c];
    // Row k of L z = b: the last entry (the most recent z) is taken last, so that only one multiply-
    // subtract waits for the previous row; the rest of the row runs ahead.
    const int last = Rp_[k + 1] - 1;
    for (int q = Rp_[k]; q < last; ++q) {
      const double l = Rx_[q];
      const double* y = Z + static_cast<std::size_t>(Rj_[q]) * K;
      for (int c = 0; c < K; ++c) s[c] -= l * y[c];
    }
    if (last >= Rp_[k]) {
      const double l = Rx_[last];
      const double* y = Z + static_cast<std::size_t>(Rj_[last]) * K;
      for (int c = 0; c < K; ++c) s[c] -= l * y[c];
    }
    double* out = Z + static_cast<std::size_t>(k) * K;
    for (int c = 0; c < K; ++c) out[c] = s[c];
  }
}

// Row j of the backward substitution for K columns: s = Z_j D_j⁻¹ − Σ L_ij Z_i, the parent last.
#define VIADUCT_BACKWARD_ROW(K)                                                   \
  const int first = Lp_[j];                                                       \
  const double dj = dinv_[j];                                                     \
  double s[K];                                                                    \
  double* zj = Z + static_cast<std::size_t>(j) * K;                               \
  for (int c = 0; c < K; ++c) s[c] = zj[c] * dj;                                  \
  for (int q = first + 1; q < Lp_[j + 1]; ++q) {                                  \
    const double l = Lx_[q];                                                      \
    const double* y = Z + static_cast<std::size_t>(Li_[q]) * K;                   \
    for (int c = 0; c < K; ++c) s[c] -= l * y[c];                                 \
  }                                                                               \
  if (first < Lp_[j + 1]) {                                                       \
    const double l = Lx_[first];                                                  \
    const double* y = Z + static_cast<std::size_t>(Li_[first]) * K;               \
    for (int c = 0; c < K; ++c) s[c] -= l * y[c];                                 \
  }                                                                               \
  for (int c = 0; c < K; ++c) zj[c] = s[c];

template <int K>
void LdltFactor::backward_newmark_k(double* __restrict Z, const NewmarkRecurrence& r, double* __restrict U,
                                    double* __restrict W1, double* __restrict W2, double* worst) const {
  const int* perm = perm_.data();
  double wc[K];
  for (int c = 0; c < K; ++c) wc[c] = 0.0;
  for (int j = n_ - 1; j >= 0; --j) {
    VIADUCT_BACKWARD_ROW(K)
    // The update of DOF perm[j] does not feed the chain: it runs while the next row waits for s.
    const int p = perm[j] * K;
    for (int c = 0; c < K; ++c) {
      newmark_update(r, U, W1, W2, p + c, s[c]);
      const double m = std::abs(s[c]);
      wc[c] = (m > wc[c] || m != m) ? m : wc[c];  // a NaN, once seen, stays
    }
  }
  for (int c = 0; c < K; ++c) worst[c] = wc[c];
}

template <int K>
void LdltFactor::backward_k(double* __restrict Z, double* __restrict X) const {
  const int* perm = perm_.data();
  for (int j = n_ - 1; j >= 0; --j) {
    VIADUCT_BACKWARD_ROW(K)
    double* x = X + static_cast<std::size_t>(perm[j]) * K;
    for (int c = 0; c < K; ++c) x[c] = s[c];
  }
}
#undef VIADUCT_BACKWARD_ROW

// k as a template argument: the column loops unroll (and vectorise) with a known trip count.
#define VIADUCT_BLOCK_DISPATCH(call)                                                      \
  switch (k) {                                                                             \
    case 1: call(1); break;   case 2: call(2); break;   case 3: call(3); break;             \
    case 4: call(4); break;   case 5: call(5); break;   case 6: call(6); break;             \
    case 7: call(7); break;   case 8: call(8); break;   case 9: call(9); break;             \
    case 10: call(10); break; case 11: call(11); break; case 12: call(12); break;           \
    case 13: call(13); break; case 14: call(14); break; case 15: call(15); break;           \
    case 16: call(16); break;                                                              \
    default: throw std::invalid_argument("LdltFactor: block of " + std::to_string(k) + " columns, expected 1 to 16"); \
  }

void LdltFactor::forward_newmark_block(int k, const PermutedPairRows& rows, const double* F, const double* W1,
                                       const double* W2, double* Z) const {
#define CALL(K) forward_newmark_k<K>(rows, F, W1, W2, Z)
  VIADUCT_BLOCK_DISPATCH(CALL)
#undef CALL
}

void LdltFactor::backward_newmark_block(int k, double* Z, const NewmarkRecurrence& r, double* U, double* W1, double* W2,
                                        double* worst) const {
#define CALL(K) backward_newmark_k<K>(Z, r, U, W1, W2, worst)
  VIADUCT_BLOCK_DISPATCH(CALL)
#undef CALL
}

void LdltFactor::backward_block(int k, double* Z, double* X) const {
#define CALL(K) backward_k<K>(Z, X)
  VIADUCT_BLOCK_DISPATCH(CALL)
#undef CALL
}
#undef VIADUCT_BLOCK_DISPATCH

int LdltFactor::inverse_path(int p, int* node, double* y, double* y_over_d) {
  const int j0 = iperm_[p];
  double* w = path_work_.data();
  w[j0] = 1.0;
  for (int j = j0; j >= 0; j = parent_[j]) {
    const double yj = w[j];
    w[j] = 0.0;  // every entry touched lies further up the path: the work vector is zero again at the root
    const int d = depth_[j];
    node[d] = j;
    y[d] = yj;
    y_over_d[d] = yj * dinv_[j];
    for (int q = Lp_[j]; q < Lp_[j + 1]; ++q) w[Li_[q]] -= Lx_[q] * yj;
  }
  return depth_[j0];
}

}  // namespace viaduct
