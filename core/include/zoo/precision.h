#pragma once
// Reduced precision for inference: the matrix products in bf16, everything
// else in fp32 (LibTorch's CPU autocast), or only the products of zoo's
// recurrent kernels (bf16-recurrent: the GRUs' steps, zoo/nn/gru.h; every
// other product and all state in fp32). On CPUs with AVX-512 BF16 the
// products run about 3.8x faster (build/bench/zoo_gemm_bench); docs/results
// /README.md gives each model's speed and accuracy in each. Torch-free.
#include <string>

#include <zoo/config.h>
#include <zoo/prediction.h>

namespace zoo {

enum class Precision { kFloat32, kBFloat16, kRecurrentBFloat16 };

// "fp32", "bf16", "bf16-recurrent" (fp32 where the CPU has no bf16
// products: the recurrent kernels need them), or "auto" (bf16 where the CPU
// has it, cpu_has_bf16(), else fp32); anything else throws zoo::Error
// naming `where` (a key or a flag) and the choices.
Precision precision_from_name(const std::string& name, const std::string& where);
// `key` of a config table (absent: fp32); a bad value fails with the file
// and key (Config::fail).
Precision precision_from_config(const Config& table, const std::string& key);
std::string precision_name(Precision precision);

// Whether this CPU multiplies bf16 in hardware (AVX-512 BF16); without it
// bf16 is emulated and slower than fp32.
bool cpu_has_bf16();

// While alive, the matrix products (mm, addmm, bmm, linear, matmul, ...) of
// this thread run in `precision` on the CPU (bf16-recurrent: only the
// recurrent kernels' products, recurrent_products_bf16()); fp32 changes
// nothing. Nests.
class PrecisionScope {
 public:
  explicit PrecisionScope(Precision precision);
  ~PrecisionScope();
  PrecisionScope(const PrecisionScope&) = delete;
  PrecisionScope& operator=(const PrecisionScope&) = delete;

 private:
  bool active_ = false;     // autocast set (bf16)
  bool recurrent_ = false;  // bf16-recurrent
  bool was_enabled_ = false;
  int previous_type_ = 0;  // at::ScalarType of the enclosing scope
};

// Whether this thread's recurrent kernels multiply in bf16: inside a
// PrecisionScope of bf16 or bf16-recurrent.
bool recurrent_products_bf16();

// Every floating-point tensor of `p` (extras included) as fp32: what the
// metrics read, whatever precision the model ran in.
Prediction to_float(const Prediction& p);

}  // namespace zoo
