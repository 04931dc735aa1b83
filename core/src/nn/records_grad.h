#pragma once
// Internal to libzoo_core's layers (gru*.cpp, packed_step.cpp, linear.cpp):
// whether autograd records a gradient, where a layer picks between its
// training node and the kernels that keep no graph.
#include <initializer_list>

#include <torch/types.h>

namespace zoo::nn::internal {

// Whether an autograd graph records t's gradient (false for undefined t).
inline bool records_grad(const torch::Tensor& t) {
  return t.defined() && torch::GradMode::is_enabled() && t.requires_grad();
}
// The same for any of these.
inline bool records_any_grad(std::initializer_list<torch::Tensor> tensors) {
  for (const auto& t : tensors)
    if (records_grad(t)) return true;
  return false;
}

}  // namespace zoo::nn::internal
