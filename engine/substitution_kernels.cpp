// The build's substitution kernels, and the choice between them and the AVX2 ones
// (engine/substitution_kernels.hpp).
#include "engine/substitution_kernels.hpp"

namespace viaduct::kernels {
namespace {
#include "engine/substitution_kernels.inc"
}  // namespace

#if defined(VIADUCT_AVX2_KERNELS)
const KernelSet& avx2_kernel_set();  // substitution_kernels_avx2.cpp
#endif

const KernelSet& build_kernels() {
  static const KernelSet set{"build", &forward_newmark_any, &backward_newmark_any, &backward_any};
  return set;
}

const KernelSet* avx2_kernels() {
#if defined(VIADUCT_AVX2_KERNELS)
  static const bool cpu_has_avx2 = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  if (cpu_has_avx2) return &avx2_kernel_set();
#endif
  return nullptr;
}

const KernelSet& kernels() {
  static const KernelSet& chosen = avx2_kernels() ? *avx2_kernels() : build_kernels();
  return chosen;
}

}  // namespace viaduct::kernels
