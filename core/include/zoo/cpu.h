#pragma once
// Which instruction sets and which kernels this process uses: the CPU's
// own features, capped from the environment so that one machine can
// measure the paths other CPUs take (docs/kernels.md).
//
//   ZOO_CPU_FEATURES = native (default) | avx2
//     avx2: no AVX-512 anywhere: zoo's packed products off (LibTorch's
//     products instead), the gate loops' AVX2 variants, and LibTorch's and
//     oneDNN's own dispatch capped at AVX2 (apply_environment()).
//   ZOO_KERNELS = zoo (default) | torch
//     torch: none of zoo's hand-written kernels; every op LibTorch's (the
//     reference zoo's kernels are measured against).
namespace zoo::cpu {

enum class Isa { kBaseline, kAvx2, kAvx512 };

struct Features {
  Isa isa = Isa::kBaseline;  // the widest vectors zoo's loops may use
  bool avx512_bf16 = false;  // AVX512_BF16's dot products usable
  bool zoo_kernels = true;   // false: ZOO_KERNELS=torch
};

// Read from the CPU and the environment at the first call. Throws
// zoo::Error naming the variable and its value when one is not understood.
const Features& features();

// Reads the environment again (for tests; not thread-safe).
void reload();

// Checks both variables and, for ZOO_CPU_FEATURES=avx2, caps LibTorch's
// (ATEN_CPU_CAPABILITY) and oneDNN's (ONEDNN_MAX_CPU_ISA) dispatch where
// those are unset: call at the start of main, before any tensor op.
void apply_environment();

}  // namespace zoo::cpu
