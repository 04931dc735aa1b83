#pragma once
// Internal to libzoo_core's recurrent layers (gru.cpp, lstm.cpp).
#include <ATen/autocast_mode.h>
#include <torch/types.h>

namespace zoo::nn::internal {

// The weight of a product made at every step, transposed for it. Under the
// CPU's bf16 autocast (zoo::PrecisionScope) mm and addmm cast their
// operands at each call and cache the casts of leaf parameters only, which
// a transposed view is not: cast once for the whole sequence instead (the
// same bf16 values; one copy instead of one a step).
inline torch::Tensor step_weight(const torch::Tensor& w) {
  if (at::autocast::is_cpu_enabled()) return w.to(at::autocast::get_autocast_cpu_dtype()).t();
  return w.t();
}

}  // namespace zoo::nn::internal
