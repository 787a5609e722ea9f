// The substitution kernels compiled with AVX-512 (and without FMA: the same bits as the build's own,
// engine/substitution_kernels.hpp). Built only on x86-64 with a compiler that has -mavx512f; chosen at run time when the CPU has AVX-512F.
#include "engine/substitution_kernels.hpp"

namespace viaduct::kernels {
namespace {
#include "engine/substitution_kernels.inc"
}  // namespace

// Named for substitution_kernels.cpp, which alone decides whether the CPU may run it.
const KernelSet& avx512_kernel_set() {
  static const KernelSet set{"avx512", &forward_newmark_any, &backward_newmark_any, &backward_any, &forward_any};
  return set;
}

}  // namespace viaduct::kernels
