#include "zoo/cpu.h"

#include <cstdlib>
#include <string>

#include "zoo/error.h"

namespace zoo::cpu {
namespace {

std::string env(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v && *v ? v : fallback;
}

Features detect() {
  Features f;
#if defined(__x86_64__) && defined(__GNUC__)
  // All of x86-64-v4 (AVX-512 F/BW/DQ/VL/CD and what v3 has): the level
  // the AVX-512 variants are compiled for (isa_variants.h).
  const bool avx512 = __builtin_cpu_supports("x86-64-v4");
  f.isa = avx512 ? Isa::kAvx512 : __builtin_cpu_supports("avx2") ? Isa::kAvx2 : Isa::kBaseline;
  f.avx512_bf16 = avx512 && __builtin_cpu_supports("avx512bf16");
#endif
  const std::string cap = env("ZOO_CPU_FEATURES", "native");
  if (cap == "avx2") {
    if (f.isa == Isa::kAvx512) f.isa = Isa::kAvx2;
    f.avx512_bf16 = false;
  } else if (cap != "native") {
    throw Error("ZOO_CPU_FEATURES: expected \"native\" or \"avx2\", got \"" + cap + "\"");
  }
  const std::string kernels = env("ZOO_KERNELS", "zoo");
  if (kernels != "zoo" && kernels != "torch")
    throw Error("ZOO_KERNELS: expected \"zoo\" or \"torch\", got \"" + kernels + "\"");
  f.zoo_kernels = kernels == "zoo";
  return f;
}

Features& current() {
  static Features f = detect();
  return f;
}

}  // namespace

const Features& features() {
  return current();
}

void reload() {
  current() = detect();
}

void apply_environment() {
  reload();
  if (env("ZOO_CPU_FEATURES", "native") != "avx2") return;
  // overwrite = 0: a cap the user set themselves wins.
  setenv("ATEN_CPU_CAPABILITY", "avx2", 0);
  setenv("ONEDNN_MAX_CPU_ISA", "AVX2", 0);
  setenv("DNNL_MAX_CPU_ISA", "AVX2", 0);  // oneDNN before 2.5 reads this name
}

}  // namespace zoo::cpu
