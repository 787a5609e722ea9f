// The build's substitution kernels, and the choice between them, the AVX2 and the AVX-512 ones
// (engine/substitution_kernels.hpp).
#include "engine/substitution_kernels.hpp"

#include <vector>

namespace viaduct::kernels {
namespace {
#include "engine/substitution_kernels.inc"
}  // namespace

#if defined(VIADUCT_AVX2_KERNELS)    // x86-64 only (engine/CMakeLists.txt)
const KernelSet& avx2_kernel_set();  // substitution_kernels_avx2.cpp
// What this CPU can run, asked once.
struct CpuFeatures {
  bool avx2, avx512f;
};
const CpuFeatures& cpu() {
  static const CpuFeatures f = [] {
    __builtin_cpu_init();
    return CpuFeatures{__builtin_cpu_supports("avx2") != 0, __builtin_cpu_supports("avx512f") != 0};
  }();
  return f;
}
#endif
#if defined(VIADUCT_AVX512_KERNELS)
const KernelSet& avx512_kernel_set();  // substitution_kernels_avx512.cpp
#endif

const KernelSet& build_kernels() {
  static const KernelSet set{"build", &forward_newmark_any, &backward_newmark_any, &backward_any, &forward_any};
  return set;
}

const KernelSet* avx2_kernels() {
#if defined(VIADUCT_AVX2_KERNELS)
  if (cpu().avx2) return &avx2_kernel_set();
#endif
  return nullptr;
}

const KernelSet* avx512_kernels() {
#if defined(VIADUCT_AVX512_KERNELS)
  if (cpu().avx512f) return &avx512_kernel_set();
#endif
  return nullptr;
}

std::vector<const KernelSet*> kernel_sets() {
  std::vector<const KernelSet*> sets{&build_kernels()};
  for (const KernelSet* s : {avx2_kernels(), avx512_kernels()})
    if (s) sets.push_back(s);
  return sets;
}

const KernelSet& kernels() {
  static const KernelSet& chosen = *kernel_sets().back();
  return chosen;
}

}  // namespace viaduct::kernels
