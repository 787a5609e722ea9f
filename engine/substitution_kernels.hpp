#pragma once
// The substitution kernels of NewmarkSystem and LdltFactor for k interleaved right-hand sides (issue 20), as templates on
// k with internal linkage: included by substitution_kernels.cpp (the build's -march), by
// substitution_kernels_avx2.cpp and by substitution_kernels_avx512.cpp (the same source with AVX2, with
// AVX-512 on x86-64), each of which exports its own dispatch functions, so that no translation unit's
// instructions can leak into another's. Vectors are n × k interleaved (x[i k + c]); column c takes
// exactly the arithmetic of k = 1, in the same order, whatever the instruction set: none of the files
// enables FMA or contraction (IEEE adds and multiplies round the same in every lane width), so all give
// the same bits.

#include <cmath>
#include <cstddef>
#include <new>
#include <vector>

#include "engine/newmark_recurrence.hpp"

namespace viaduct::kernels {

// Storage for the kernels' interleaved n × k vectors, aligned to a cache line (64 bytes): a row of 8
// columns is then one line instead of two. Measured (bench_interaction kernels_sets, seed model, k = 8):
// 1.78 ns per DOF-step per column with AVX-512 aligned, 2.49 with the rows 16 bytes off a line.
template <class T>
struct CacheLineAllocator {
  using value_type = T;
  static constexpr std::align_val_t alignment{64};
  CacheLineAllocator() = default;
  template <class U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), alignment)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, alignment); }
  template <class U>
  bool operator==(const CacheLineAllocator<U>&) const {
    return true;
  }
};
using BlockVector = std::vector<double, CacheLineAllocator<double>>;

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

using ForwardNewmarkFn = void (*)(int k, const FactorArrays&, const double* F, const double* W1, const double* W2, double* Z);
using BackwardNewmarkFn = void (*)(int k, const FactorArrays&, double* Z, const NewmarkRecurrence&, double* U, double* W1,
                                   double* W2, double* worst);
using BackwardFn = void (*)(int k, const FactorArrays&, double* Z, double* X);
using ForwardFn = void (*)(int k, const FactorArrays&, const double* B, double* Z);

// What NewmarkSystem's forward and backward_update and LdltFactor's forward_block and backward_block run
// (1 ≤ k ≤ 16).
struct KernelSet {
  const char* name;
  ForwardNewmarkFn forward_newmark;
  BackwardNewmarkFn backward_newmark;
  BackwardFn backward;
  ForwardFn forward;
};
const KernelSet& build_kernels();             // compiled with the build's -march
const KernelSet* avx2_kernels();              // compiled with AVX2, no FMA; null if not built or this CPU lacks AVX2
const KernelSet* avx512_kernels();            // AVX-512F, 512-bit vectors, no FMA; null if not built or this CPU lacks it
std::vector<const KernelSet*> kernel_sets();  // the build's, then every other set this CPU can run
const KernelSet& kernels();                   // the widest of them (the last)

}  // namespace viaduct::kernels
