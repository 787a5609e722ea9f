#include "engine/sparse_ldlt.hpp"

#include "engine/substitution_kernels.hpp"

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
  const bool ok =
      L != nullptr && cholmod_factorize(&S, L, &c) && c.status == CHOLMOD_OK && !L->is_super && !L->is_ll && L->minor == L->n;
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

void LdltFactor::forward_newmark(const PermutedPairRows& rows, const Eigen::VectorXd& f, Eigen::Ref<const Eigen::VectorXd> w1,
                                 Eigen::Ref<const Eigen::VectorXd> w2, Eigen::VectorXd& z) const {
  z.resize(n_);
  forward_newmark_block(1, rows, f.data(), w1.data(), w2.data(), z.data());
}

kernels::FactorArrays LdltFactor::arrays(const PermutedPairRows* rows) const {
  kernels::FactorArrays a{};
  a.n = n_;
  a.perm = perm_.data();
  a.Lp = Lp_.data();
  a.Li = Li_.data();
  a.Lx = Lx_.data();
  a.dinv = dinv_.data();
  a.Rp = Rp_.data();
  a.Rj = Rj_.data();
  a.Rx = Rx_.data();
  if (rows) {
    a.mp = rows->mp_.data();
    a.mcol = rows->mcol_.data();
    a.mval = rows->mval_.data();
    a.cp = rows->cp_.data();
    a.ccol = rows->ccol_.data();
    a.cval = rows->cval_.data();
  }
  return a;
}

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
  backward_block(1, z.data(), x.data());
}

double LdltFactor::backward_newmark(Eigen::VectorXd& z, const NewmarkRecurrence& r, double* u, double* w1, double* w2) const {
  double worst = 0.0;
  backward_newmark_block(1, z.data(), r, u, w1, w2, &worst);
  return worst;
}

// ---- k right-hand sides (issue 20): engine/substitution_kernels.hpp, the AVX2 set where the CPU has it.

static void check_block(int k) {
  if (k < 1 || k > LdltFactor::max_block)
    throw std::invalid_argument("LdltFactor: block of " + std::to_string(k) + " columns, expected 1 to " +
                                std::to_string(LdltFactor::max_block));
}

void LdltFactor::forward_newmark_block(int k, const PermutedPairRows& rows, const double* F, const double* W1, const double* W2,
                                       double* Z) const {
  check_block(k);
  kernels::kernels().forward_newmark(k, arrays(&rows), F, W1, W2, Z);
}

void LdltFactor::backward_newmark_block(int k, double* Z, const NewmarkRecurrence& r, double* U, double* W1, double* W2,
                                        double* worst) const {
  check_block(k);
  kernels::kernels().backward_newmark(k, arrays(nullptr), Z, r, U, W1, W2, worst);
}

void LdltFactor::backward_block(int k, double* Z, double* X) const {
  check_block(k);
  kernels::kernels().backward(k, arrays(nullptr), Z, X);
}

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
