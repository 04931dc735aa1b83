#pragma once
// zoo::nn::linear: a torch Linear layer's y = x W^T + b, with the large
// fp32 products on oneDNN. This header includes torch.
#include <torch/nn/modules/linear.h>

namespace zoo::nn {

// layer(x) for x [..., in] -> [..., out]. Where the product is fp32 (no
// autocast) and large enough (with autograd at least 256 rows and 4 M
// multiply-adds; without, 16 rows and 64 K, or a weight of 4 K values), it
// runs on oneDNN's matmul, the weight read in place (core/src/nn/
// onednn_matmul.h): Debian's OpenBLAS runs its AVX2 kernels on AMD's
// AVX-512 CPUs and LibTorch packs for each call, while oneDNN picks the
// CPU's own (docs/kernels.md). Differentiable in x, W and b (both
// gradients' products on oneDNN). Otherwise, or with ZOO_KERNELS=torch,
// torch::linear. The two agree to fp32 rounding (the sums are ordered
// differently).
torch::Tensor linear(const torch::nn::LinearImpl& layer, const torch::Tensor& x);
// The same for a weight w [out, in] and bias b [out] (or undefined) of
// one's own (a weight computed from parameters: its gradient flows back).
torch::Tensor linear(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b);

// second(relu(first(x))). Without autograd, where `first` takes oneDNN (as
// above), both layers run a block of rows at a time (the relu inside the
// first product) so that the hidden values stay in cache (GIRAFFE's
// decoder output: 86,400 rows x 128 a batch of 64, 44 MB written and read
// back otherwise). Otherwise (a
// gradient recorded, autocast, small products) linear(second,
// linear(first, x).relu_()). A [A, B, in] view of a dense [B, A, in]
// (ProjectedGru's time-major states) is read in place, on either path, and
// [A, B, out] returned as the same kind of view.
torch::Tensor linear_relu_linear(const torch::nn::LinearImpl& first,
                                 const torch::nn::LinearImpl& second, const torch::Tensor& x);

}  // namespace zoo::nn
