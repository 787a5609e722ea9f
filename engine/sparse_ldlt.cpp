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
  // By rows too, for the row-oriented forward substitution of the Newmark step (engine/newmark.hpp).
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

kernels::FactorArrays LdltFactor::arrays() const {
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
  return a;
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

// ---- k right-hand sides (issue 20): engine/substitution_kernels.hpp, the AVX2 set where the CPU has it.

static void check_ldlt_block(int k) {
  if (k < 1 || k > LdltFactor::max_block)
    throw std::invalid_argument("LdltFactor: block of " + std::to_string(k) + " columns, expected 1 to " +
                                std::to_string(LdltFactor::max_block));
}

void LdltFactor::forward_block(int k, const double* B, double* Z) const {
  check_ldlt_block(k);
  kernels::kernels().forward(k, arrays(), B, Z);
}

void LdltFactor::backward_block(int k, double* Z, double* X) const {
  check_ldlt_block(k);
  kernels::kernels().backward(k, arrays(), Z, X);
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
