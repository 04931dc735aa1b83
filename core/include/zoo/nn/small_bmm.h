#pragma once
// zoo::nn::small_bmm: many small matrix products at once (a graph's V x V
// incidence by its V x d node states, for every window and scale). This
// header includes torch.
#include <torch/types.h>

namespace zoo::nn {

// C[n] = A[n] B[n] for a [N, m, k] and b [N, k, p], any strides (views,
// transposes, expands) -> [N, m, p] contiguous. For float CPU tensors, one
// pass over n on zoo's own loop (each product's rows as sums of B's rows,
// vectorised along p); torch::bmm calls the BLAS once per product and
// reaches 7-30 GFLOP/s at RHINO's [256, 27, 27] x [256, 27, 128]
// (docs/results/README.md). In fp32 under bf16 autocast too: at these
// sizes the casts cost more than the product (GIRAFFE at batch 1: 21 us a
// [1, 9, 9] x [1, 9, 128] product in bf16). Differentiable in a and b (the
// gradients are products of the same kind). Otherwise (not float, not
// CPU) torch::bmm.
torch::Tensor small_bmm(const torch::Tensor& a, const torch::Tensor& b);

}  // namespace zoo::nn
