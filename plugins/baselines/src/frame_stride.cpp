#include "frame_stride.h"

#include <cmath>
#include <vector>

#include <ATen/ATen.h>

namespace zoo::baselines {

at::Tensor FrameStride::history_frames(int64_t T, const at::Device& device) const {
  const int64_t first = (T - 1) % stride;
  return at::arange(first, T, stride, at::TensorOptions().dtype(at::kLong).device(device));
}

at::Tensor FrameStride::future_frames(int64_t F, const at::Device& device) const {
  return at::arange(stride - 1, F, stride, at::TensorOptions().dtype(at::kLong).device(device));
}

at::Tensor FrameStride::upsample(const at::Tensor& coarse, int64_t F) const {
  if (stride == 1) return coarse.slice(1, 0, F);
  const int64_t S = coarse.size(1);
  // Frame f is (f + 1) / s coarse steps after the anchor (step 0).
  std::vector<float> weights(static_cast<std::size_t>(F * (S + 1)), 0.0f);  // [F, S + 1]
  for (int64_t f = 0; f < F; ++f) {
    const double at_step = static_cast<double>(f + 1) / static_cast<double>(stride);
    const int64_t low = static_cast<int64_t>(std::floor(at_step));
    const float w = static_cast<float>(at_step - static_cast<double>(low));
    weights[static_cast<std::size_t>(f * (S + 1) + low)] = 1.0f - w;
    if (w > 0.0f) weights[static_cast<std::size_t>(f * (S + 1) + low + 1)] = w;
  }
  // clone: autograd keeps w for the backward pass, after `weights` is gone.
  auto w = at::from_blob(weights.data(), {F, S + 1}, at::kFloat).clone().to(coarse.options());
  auto anchored = at::cat({at::zeros_like(coarse.slice(1, 0, 1)), coarse}, 1);  // [R, S + 1, C]
  return at::einsum("fj,rjc->rfc", {w, anchored});                              // [R, F, C]
}

}  // namespace zoo::baselines
