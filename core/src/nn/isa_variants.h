#pragma once
// One variant of a loop per instruction set, picked at run time by
// zoo::cpu::features() (so that ZOO_CPU_FEATURES=avx2 runs the AVX2 one on
// an AVX-512 CPU; GCC's target_clones would pick by the CPU alone).
//
//   ZOO_ISA_VARIANTS(rows_f32, (const GruRows& g, int64_t b, int64_t e), rows<float>(g, b, e))
//   ... ZOO_ISA_CALL(rows_f32, (g, begin, end));
//
// The body must be an always_inline function (or template) so that it is
// compiled inside each variant for that variant's instruction set; the
// AVX2 variant is "avx2" alone (no FMA), as the clones it replaces were,
// so that its sums round as before.
#include "zoo/cpu.h"

#define ZOO_ISA_VARIANTS(name, params, body)                        \
  __attribute__((target("arch=x86-64-v4"))) void name##_v4 params { \
    body;                                                           \
  }                                                                 \
  __attribute__((target("avx2"))) void name##_avx2 params {         \
    body;                                                           \
  }                                                                 \
  void name##_baseline params {                                     \
    body;                                                           \
  }

#define ZOO_ISA_CALL(name, args)          \
  do {                                    \
    switch (::zoo::cpu::features().isa) { \
      case ::zoo::cpu::Isa::kAvx512:      \
        name##_v4 args;                   \
        break;                            \
      case ::zoo::cpu::Isa::kAvx2:        \
        name##_avx2 args;                 \
        break;                            \
      case ::zoo::cpu::Isa::kBaseline:    \
        name##_baseline args;             \
        break;                            \
    }                                     \
  } while (false)
