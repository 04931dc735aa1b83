#pragma once
// Float matrix products by oneDNN's matmul primitive (internal to
// libzoo_core: zoo::nn::linear's products and their gradients). Torch-free:
// rows of floats, row-major. One primitive per shape, made at its first
// call and cached; run on the OpenMP threads LibTorch's thread count sets.
//
// Why oneDNN here and not zoo's packed kernels (packed_gemm.h): at the
// shapes zoo::nn::linear sees, with the weight read in place at every call,
// oneDNN's product is as fast or faster at every shape of zoo_dnnl_bench
// (docs/kernels.md), and it serves every instruction set oneDNN knows
// (AVX2 included), not AVX-512 only.
#include <cstdint>

namespace zoo::nn::onednn {

// Layout of an operand of M(i, j): kRows, M(i, j) = p[i * cols + j]; kColumns,
// the transposed storage, M(i, j) = p[j * rows + i] (a weight [N, K] read
// as W^T [K, N]).
enum class Layout { kRows, kColumns };

struct Product {
  int64_t m = 0, k = 0, n = 0;
  const float* a = nullptr;  // A [m, k]
  Layout a_layout = Layout::kRows;
  const float* b = nullptr;  // B [k, n]
  Layout b_layout = Layout::kRows;
  const float* bias = nullptr;  // [n] added to every row, or null
  bool relu = false;            // C = max(0, A B + bias)
  bool accumulate = false;      // C += A B (with no bias and no relu)
  float* c = nullptr;           // C [m, n], rows
};

// C = A B (+ bias) (relu) (+ C). Throws zoo::Error if oneDNN refuses the product.
void matmul(const Product& p);

}  // namespace zoo::nn::onednn
