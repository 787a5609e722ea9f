// The substitution kernels compiled with AVX2 (and without FMA: the same bits as the build's own,
// engine/substitution_kernels.hpp). Built only on x86-64; chosen at run time when the CPU has AVX2.
#include "engine/substitution_kernels.hpp"

namespace viaduct::kernels {
namespace {
#include "engine/substitution_kernels.inc"
}  // namespace

// Named for substitution_kernels.cpp, which alone decides whether the CPU may run it.
const KernelSet& avx2_kernel_set() {
  static const KernelSet set{"avx2", &forward_newmark_any, &backward_newmark_any, &backward_any, &forward_any};
  return set;
}

}  // namespace viaduct::kernels
