// The kernels' bodies (engine/substitution_kernels.hpp), included once per instruction set inside an
// anonymous namespace, followed by VIADUCT_KERNEL_EXPORTS, which names the three dispatch functions.
// Not a header: no include guard, on purpose.

template <int K>
void forward_newmark_k(const FactorArrays& a, const double* __restrict F, const double* __restrict W1,
                       const double* __restrict W2, double* __restrict Z) {
  for (int k = 0; k < a.n; ++k) {
    // b_k = f + (M w₁ + C w₂) of original row perm[k]: independent of the substitution chain below.
    double r0[K], r1[K], s[K];
    const double* fk = F + static_cast<std::size_t>(a.perm[k]) * K;
    for (int c = 0; c < K; ++c) r0[c] = fk[c], r1[c] = 0.0;
    for (int q = a.mp[k]; q < a.mp[k + 1]; ++q) {
      const double m = a.mval[q];
      const double* w = W1 + static_cast<std::size_t>(a.mcol[q]) * K;
      for (int c = 0; c < K; ++c) r0[c] += m * w[c];
    }
    for (int q = a.cp[k]; q < a.cp[k + 1]; ++q) {
      const double d = a.cval[q];
      const double* w = W2 + static_cast<std::size_t>(a.ccol[q]) * K;
      for (int c = 0; c < K; ++c) r1[c] += d * w[c];
    }
    for (int c = 0; c < K; ++c) s[c] = r0[c] + r1[c];
    // Row k of L z = b: the last entry (the most recent z) is taken last, so that only one multiply-
    // subtract waits for the previous row; the rest of the row runs ahead.
    const int last = a.Rp[k + 1] - 1;
    for (int q = a.Rp[k]; q < last; ++q) {
      const double l = a.Rx[q];
      const double* y = Z + static_cast<std::size_t>(a.Rj[q]) * K;
      for (int c = 0; c < K; ++c) s[c] -= l * y[c];
    }
    if (last >= a.Rp[k]) {
      const double l = a.Rx[last];
      const double* y = Z + static_cast<std::size_t>(a.Rj[last]) * K;
      for (int c = 0; c < K; ++c) s[c] -= l * y[c];
    }
    double* out = Z + static_cast<std::size_t>(k) * K;
    for (int c = 0; c < K; ++c) out[c] = s[c];
  }
}

// z = L⁻¹ P b by rows (LdltFactor::forward_block): the arithmetic of the right-looking one-column forward
// (each row's entries in ascending column order).
template <int K>
void forward_k(const FactorArrays& a, const double* __restrict B, double* __restrict Z) {
  for (int k = 0; k < a.n; ++k) {
    double s[K];
    const double* bk = B + static_cast<std::size_t>(a.perm[k]) * K;
    for (int c = 0; c < K; ++c) s[c] = bk[c];
    for (int q = a.Rp[k]; q < a.Rp[k + 1]; ++q) {
      const double l = a.Rx[q];
      const double* y = Z + static_cast<std::size_t>(a.Rj[q]) * K;
      for (int c = 0; c < K; ++c) s[c] -= l * y[c];
    }
    double* out = Z + static_cast<std::size_t>(k) * K;
    for (int c = 0; c < K; ++c) out[c] = s[c];
  }
}

// Row j of the backward substitution: s = Z_j D_j⁻¹ − Σ L_ij Z_i, the parent (first entry) last. Always
// inlined: out of line (GCC's choice for k < 16) s went through memory and a call per row — a block of 8
// columns then cost more per column than one of 4 (bench_interaction kernels_sets).
template <int K>
[[gnu::always_inline]] inline void backward_row(const FactorArrays& a, double* __restrict Z, int j, double* s) {
  const int first = a.Lp[j];
  const double dj = a.dinv[j];
  double* zj = Z + static_cast<std::size_t>(j) * K;
  for (int c = 0; c < K; ++c) s[c] = zj[c] * dj;
  for (int q = first + 1; q < a.Lp[j + 1]; ++q) {
    const double l = a.Lx[q];
    const double* y = Z + static_cast<std::size_t>(a.Li[q]) * K;
    for (int c = 0; c < K; ++c) s[c] -= l * y[c];
  }
  if (first < a.Lp[j + 1]) {
    const double l = a.Lx[first];
    const double* y = Z + static_cast<std::size_t>(a.Li[first]) * K;
    for (int c = 0; c < K; ++c) s[c] -= l * y[c];
  }
  for (int c = 0; c < K; ++c) zj[c] = s[c];
}

// AlphaF: the step solved for the α_f-point displacement s (engine/newmark_recurrence.hpp), u' = ku0 s + ku1 u;
// without it u' = s, the arithmetic of plain Newmark and Bossak.
template <int K, bool AlphaF>
void backward_newmark_k(const FactorArrays& a, double* __restrict Z, const NewmarkRecurrence& r, double* __restrict U,
                        double* __restrict W1, double* __restrict W2, double* worst) {
  const double k0 = r.k[0], k1 = r.k[1], k2 = r.k[2], k3 = r.k[3], k4 = r.k[4], k5 = r.k[5], k6 = r.k[6], k7 = r.k[7];
  const double ku0 = r.ku[0], ku1 = r.ku[1];
  // max |u'| per column, and whether a NaN was seen (then the column's worst is NaN): a max and a flag,
  // no branch in the column loop.
  double wc[K], nan_seen[K];
  for (int c = 0; c < K; ++c) wc[c] = 0.0, nan_seen[c] = 0.0;
  for (int j = a.n - 1; j >= 0; --j) {
    double s[K];
    backward_row<K>(a, Z, j, s);
    // The update of DOF perm[j] (NewmarkSystem::update, engine/newmark.hpp) does not feed the chain: it runs while the
    // next row waits for s.
    const std::size_t p = static_cast<std::size_t>(a.perm[j]) * K;
    // Kept a loop: completely unrolled (GCC's choice for small k) it stayed scalar; as a loop it is
    // vectorised — 3.1 → 2.1 ns per DOF-step per column at k = 8 (bench_interaction kernels_sets, AVX2).
#pragma GCC unroll 1
    for (int c = 0; c < K; ++c) {
      const double u_old = U[p + c], w1 = W1[p + c], w2 = W2[p + c];
      const double u_new = AlphaF ? ku0 * s[c] + ku1 * u_old : s[c];
      U[p + c] = u_new;
      W1[p + c] = k0 * s[c] + k1 * u_old + k2 * w1 + k3 * w2;
      W2[p + c] = k4 * s[c] + k5 * u_old + k6 * w1 + k7 * w2;
      const double m = __builtin_fabs(u_new);  // a builtin: no out-of-line std::abs shared between the files
      wc[c] = m > wc[c] ? m : wc[c];
      nan_seen[c] = m != m ? 1.0 : nan_seen[c];
    }
  }
  for (int c = 0; c < K; ++c) worst[c] = nan_seen[c] != 0.0 ? __builtin_nan("") : wc[c];
}

template <int K>
void backward_k(const FactorArrays& a, double* __restrict Z, double* __restrict X) {
  for (int j = a.n - 1; j >= 0; --j) {
    double s[K];
    backward_row<K>(a, Z, j, s);
    double* x = X + static_cast<std::size_t>(a.perm[j]) * K;
    for (int c = 0; c < K; ++c) x[c] = s[c];
  }
}

// k as a template argument: the column loops unroll (and vectorise) with a known trip count. Callers
// have checked 1 ≤ k ≤ 16 (LdltFactor::max_block).
#define VIADUCT_BLOCK_DISPATCH(call) \
  switch (k) {                       \
    case 1: call(1); break;          \
    case 2: call(2); break;          \
    case 3: call(3); break;          \
    case 4: call(4); break;          \
    case 5: call(5); break;          \
    case 6: call(6); break;          \
    case 7: call(7); break;          \
    case 8: call(8); break;          \
    case 9: call(9); break;          \
    case 10: call(10); break;        \
    case 11: call(11); break;        \
    case 12: call(12); break;        \
    case 13: call(13); break;        \
    case 14: call(14); break;        \
    case 15: call(15); break;        \
    default: call(16); break;        \
  }

void forward_newmark_any(int k, const FactorArrays& a, const double* F, const double* W1, const double* W2, double* Z) {
#define CALL(K) forward_newmark_k<K>(a, F, W1, W2, Z)
  VIADUCT_BLOCK_DISPATCH(CALL)
#undef CALL
}
void backward_newmark_any(int k, const FactorArrays& a, double* Z, const NewmarkRecurrence& r, double* U, double* W1, double* W2,
                          double* worst) {
  if (r.alpha_f == 0.0) {
#define CALL(K) backward_newmark_k<K, false>(a, Z, r, U, W1, W2, worst)
    VIADUCT_BLOCK_DISPATCH(CALL)
#undef CALL
  } else {
#define CALL(K) backward_newmark_k<K, true>(a, Z, r, U, W1, W2, worst)
    VIADUCT_BLOCK_DISPATCH(CALL)
#undef CALL
  }
}
void forward_any(int k, const FactorArrays& a, const double* B, double* Z) {
#define CALL(K) forward_k<K>(a, B, Z)
  VIADUCT_BLOCK_DISPATCH(CALL)
#undef CALL
}
void backward_any(int k, const FactorArrays& a, double* Z, double* X) {
#define CALL(K) backward_k<K>(a, Z, X)
  VIADUCT_BLOCK_DISPATCH(CALL)
#undef CALL
}
#undef VIADUCT_BLOCK_DISPATCH
