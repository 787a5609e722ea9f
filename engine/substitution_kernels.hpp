#pragma once
// The substitution kernels of NewmarkSystem and LdltFactor for k interleaved right-hand sides (issue 20), as templates on
// k with internal linkage: included by substitution_kernels.cpp (the build's -march) and by
// substitution_kernels_avx2.cpp (the same source with AVX2 on x86-64), each of which exports its own
// dispatch functions, so that neither translation unit's instructions can leak into the other's.
// Vectors are n × k interleaved (x[i k + c]); column c takes exactly the arithmetic of k = 1, in the
// same order, whatever the instruction set: neither file enables FMA, so both give the same bits.

#include <cmath>
#include <cstddef>

#include "engine/newmark_recurrence.hpp"

namespace viaduct::kernels {

// A factor A(P,P) = L D Lᵀ as plain arrays (engine/sparse_ldlt.hpp), with M and C by permuted rows.
struct FactorArrays {
  int n;
  const int* perm;     // permuted k ↔ original perm[k]
  const int *Lp, *Li;  // strictly lower L by columns
  const double *Lx, *dinv;
  const int *Rp, *Rj;  // the same by rows
  const double* Rx;
  const int *mp, *mcol, *cp, *ccol;  // M, C rows in the factor's order (original columns)
  const double *mval, *cval;
};

using ForwardFn = void (*)(int k, const FactorArrays&, const double* F, const double* W1, const double* W2, double* Z);
using BackwardNewmarkFn = void (*)(int k, const FactorArrays&, double* Z, const NewmarkRecurrence&, double* U, double* W1,
                                   double* W2, double* worst);
using BackwardFn = void (*)(int k, const FactorArrays&, double* Z, double* X);

// What NewmarkSystem's forward and backward_update and LdltFactor's backward_block run (1 ≤ k ≤ 16).
struct KernelSet {
  const char* name;
  ForwardFn forward_newmark;
  BackwardNewmarkFn backward_newmark;
  BackwardFn backward;
};
const KernelSet& build_kernels();  // compiled with the build's -march
const KernelSet* avx2_kernels();   // compiled with AVX2, no FMA; null if not built or this CPU lacks AVX2
const KernelSet& kernels();        // the AVX2 set where there is one, else the build's

}  // namespace viaduct::kernels
