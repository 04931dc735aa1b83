#include "zoo/nn/linear.h"

#include <algorithm>
#include <vector>

#include <ATen/Parallel.h>
#include <ATen/autocast_mode.h>
#include <ATen/record_function.h>
#include <c10/core/impl/LocalDispatchKeySet.h>
#include <torch/torch.h>

#include "packed_gemm.h"
#include "records_grad.h"

namespace zoo::nn {

namespace {

using internal::records_any_grad;
using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

// Which of zoo's kernels takes x W^T + b (float CPU tensors, no autocast,
// AVX-512): none (LibTorch's product), the packed tiles (the weight packed
// at the call), or dot products of the rows (few rows: packing the weight
// would cost more than the product; gemm_bench's packed_fp32_each_call).
// With autograd the packed tiles from 256 rows (PackedLinear's backward
// sums its weight gradient over the rows); without, from 16.
enum class Kernel { kTorch, kPacked, kDotProducts };
Kernel kernel_for(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b,
                  bool with_grad) {
  auto float_cpu = [](const torch::Tensor& t) {
    return t.device().is_cpu() && t.scalar_type() == torch::kFloat;
  };
  if (x.dim() < 1 || w.dim() != 2 || !float_cpu(x) || !float_cpu(w) ||
      (b.defined() && !float_cpu(b)))
    return Kernel::kTorch;
  if (at::autocast::is_cpu_enabled() || !kernel::packed_products_supported(false))
    return Kernel::kTorch;
  const int64_t K = w.size(1), N = w.size(0), M = K > 0 ? x.numel() / K : 0;
  if (x.size(-1) != K || M == 0) return Kernel::kTorch;
  if (with_grad)
    return M >= 256 && M * N * K >= (int64_t{1} << 22) ? Kernel::kPacked : Kernel::kTorch;
  if (M >= 16) return M * N * K >= (int64_t{1} << 16) ? Kernel::kPacked : Kernel::kTorch;
  return N * K >= (int64_t{1} << 12) ? Kernel::kDotProducts : Kernel::kTorch;
}
// The packed tiles at autograd's sizes (linear_relu_linear fuses from there).
bool packable(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  return kernel_for(x, w, b, true) == Kernel::kPacked;
}

// x [M, K] (contiguous) W^T (+ b) for a few rows: W's rows shared out over
// the threads in blocks of columns, each column a dot product per row.
torch::Tensor dot_product_rows(const torch::Tensor& x, const torch::Tensor& w,
                               const torch::Tensor& b) {
  const auto wc = w.contiguous();
  RECORD_FUNCTION("zoo::dot_products", std::vector<c10::IValue>({x, wc.t()}));
  const int64_t M = x.size(0), K = x.size(1), N = wc.size(0);
  auto out = torch::empty({M, N}, x.options());
  const auto bias = b.defined() ? b.contiguous() : torch::Tensor();
  const float* b_data = bias.defined() ? bias.data_ptr<float>() : nullptr;
  const int64_t columns_per_task = std::max<int64_t>(8, (int64_t{1} << 17) / (2 * M * K));
  at::parallel_for(0, N, columns_per_task, [&](int64_t begin, int64_t end) {
    kernel::dot_products(x.data_ptr<float>(), K, wc.data_ptr<float>() + begin * K, K,
                         b_data ? b_data + begin : nullptr, K, end - begin,
                         out.data_ptr<float>() + begin, N, 0, M);
  });
  return out;
}

// a [M, K] (contiguous) x the packed B [K, N] (+ bias [N]) -> [M, N], rows
// over the threads; `shown` is B as a tensor (a view), for op profiles.
torch::Tensor packed_product(const torch::Tensor& a, const kernel::PackedMatrix& b,
                             const torch::Tensor& bias, const torch::Tensor& shown) {
  RECORD_FUNCTION("zoo::packed_mm", std::vector<c10::IValue>({a, shown}));
  const int64_t M = a.size(0), N = b.n;
  auto out = torch::empty({M, N}, a.options());
  const auto bias_values = bias.defined() ? bias.contiguous() : torch::Tensor();
  const float* b_data = bias_values.defined() ? bias_values.data_ptr<float>() : nullptr;
  at::parallel_for(0, M, kernel::rows_per_task(2 * b.k * N), [&](int64_t begin, int64_t end) {
    // The bias added inside the tiles, not by a copy of its own.
    kernel::packed_gemm_bias(a.data_ptr<float>(), b.k, b, b_data, out.data_ptr<float>(), N, begin,
                             end);
  });
  return out;
}

kernel::PackedMatrix packed_transpose(const torch::Tensor& w) {  // W [N, K] as B = W^T [K, N]
  return kernel::pack_matrix(w.data_ptr<float>(), w.size(1), w.size(0), 1, w.size(1), false);
}

// sum over rows r of a[r]^T b[r] for a [M, N], b [M, K] (contiguous) ->
// [N, K]: a weight gradient, each thread summing its rows into a copy of
// its own (ATen's OpenMP loop gives each thread one range), added up after.
torch::Tensor outer_product_sum(const torch::Tensor& a, const torch::Tensor& b) {
  RECORD_FUNCTION("zoo::outer_sum", std::vector<c10::IValue>({a, b}));
  const int64_t M = a.size(0), N = a.size(1), K = b.size(1);
  const int threads = at::get_num_threads();
  auto sums = torch::zeros({threads, N, K}, a.options());
  at::parallel_for(0, M, kernel::rows_per_task(2 * N * K), [&](int64_t begin, int64_t end) {
    const int tid = at::get_thread_num();
    TORCH_CHECK(tid < threads, "zoo: a weight gradient ran on more threads than it counted");
    kernel::sum_outer_products(a.data_ptr<float>() + begin * N, N, b.data_ptr<float>() + begin * K,
                               K, end - begin, N, K, sums[tid].data_ptr<float>(), K);
  });
  return threads == 1 ? sums[0] : sums.sum(0);
}

struct PackedLinear : torch::autograd::Function<PackedLinear> {
  // x [M, K] contiguous, w [N, K], b [N] or [0] for none (autograd's
  // functions take no undefined inputs) -> [M, N]
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& w,
                               const torch::Tensor& b) {
    const auto wc = w.contiguous();
    ctx->save_for_backward({x, wc});
    ctx->saved_data["bias"] = b.numel() > 0;
    return packed_product(x, packed_transpose(wc), b.numel() > 0 ? b : torch::Tensor(), wc.t());
  }
  // Once differentiable: the gradients are computed without a graph of
  // their own (no second derivatives through this layer).
  static tensor_list backward(AutogradContext* ctx, tensor_list grads) {
    c10::impl::ExcludeDispatchKeyGuard float_products(c10::DispatchKey::AutocastCPU);
    const auto v = ctx->get_saved_variables();
    const auto &x = v[0], &w = v[1];
    const auto gy = grads[0].to(torch::kFloat).contiguous();  // [M, N]
    torch::Tensor dx, dw, db;
    if (ctx->needs_input_grad(0))  // dx = gy W: B = W [N, K] as stored
      dx = packed_product(
          gy, kernel::pack_matrix(w.data_ptr<float>(), w.size(0), w.size(1), w.size(1), 1, false),
          {}, w);
    if (ctx->needs_input_grad(1)) dw = outer_product_sum(gy, x);  // [N, K] = gy^T x
    if (ctx->saved_data["bias"].toBool() && ctx->needs_input_grad(2)) db = gy.sum(0);
    return {dx, dw, db};
  }
};

}  // namespace

torch::Tensor linear(const torch::nn::LinearImpl& layer, const torch::Tensor& x) {
  return linear(x, layer.weight, layer.bias);
}

torch::Tensor linear(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  const bool with_grad = records_any_grad({x, w, b});
  const Kernel kernel = kernel_for(x, w, b, with_grad);
  if (kernel == Kernel::kTorch) return torch::linear(x, w, b);
  auto sizes = x.sizes().vec();
  sizes.back() = w.size(0);
  const auto x2d = x.reshape({-1, w.size(1)}).contiguous();  // [M, K]
  torch::Tensor y;
  if (with_grad) {
    y = PackedLinear::apply(x2d, w, b.defined() ? b : torch::empty({0}, w.options()));
  } else if (kernel == Kernel::kDotProducts) {
    y = dot_product_rows(x2d, w, b);
  } else {
    const auto wc = w.contiguous();
    y = packed_product(x2d, packed_transpose(wc), b, wc.t());
  }
  return y.view(sizes);  // [..., out]
}

namespace {
// Rows [b, e) of relu(x W1^T + b1) W2^T + b2, a block of rows at a time: the
// hidden block stays in cache between the layers.
struct TwoLayers {
  const float* x = nullptr;  // [M, K]
  int64_t K = 0, N1 = 0, N2 = 0;
  kernel::PackedMatrix w1, w2;     // B = W1^T [K, N1], W2^T [N1, N2] (w2: when N2 > 16)
  const float* w2_rows = nullptr;  // W2 [N2, N1] (N2 <= 16: one dot product a value)
  const float *b1 = nullptr, *b2 = nullptr;
  float* out = nullptr;  // [M, N2]
};
void two_layer_rows(const TwoLayers& l, int64_t b, int64_t e) {
  constexpr int64_t kBlock = 48;
  std::vector<float> hidden(static_cast<std::size_t>(kBlock * l.N1));
  for (int64_t r0 = b; r0 < e; r0 += kBlock) {
    const int64_t rows = std::min(kBlock, e - r0);
    const float* x = l.x + r0 * l.K;
    float* out = l.out + r0 * l.N2;
    kernel::packed_gemm_bias(x, l.K, l.w1, l.b1, hidden.data(), l.N1, 0, rows);
    for (int64_t i = 0; i < rows * l.N1; ++i)
      hidden[i] = std::max(hidden[i], 0.0f);
    if (!l.w2_rows) {
      kernel::packed_gemm_bias(hidden.data(), l.N1, l.w2, l.b2, out, l.N2, 0, rows);
      continue;
    }
    kernel::dot_products(hidden.data(), l.N1, l.w2_rows, l.N1, l.b2, l.N1, l.N2, out, l.N2, 0,
                         rows);
  }
}
}  // namespace

torch::Tensor linear_relu_linear(const torch::nn::LinearImpl& first,
                                 const torch::nn::LinearImpl& second, const torch::Tensor& x) {
  // The rows in storage order: a [A, B, K] view of a dense [B, A, K] is
  // computed as that [B, A, K] (each row on its own: the same values, on
  // every path below) and returned as the same kind of view.
  if (x.dim() == 3 && !x.is_contiguous() && x.transpose(0, 1).is_contiguous())
    return linear_relu_linear(first, second, x.transpose(0, 1)).transpose(0, 1);
  const auto &w1 = first.weight, &b1 = first.bias, &w2 = second.weight, &b2 = second.bias;
  if (records_any_grad({x, w1, b1, w2, b2}) || !packable(x, w1, b1) || w2.dim() != 2 ||
      w2.size(1) != w1.size(0) || w2.scalar_type() != torch::kFloat || !w2.device().is_cpu() ||
      (b2.defined() && b2.scalar_type() != torch::kFloat))
    return linear(second, linear(first, x).relu_());
  RECORD_FUNCTION("zoo::packed_mlp", std::vector<c10::IValue>({x, w1, w2}));
  const int64_t K = w1.size(1), N1 = w1.size(0), N2 = w2.size(0);
  const auto x2d = x.reshape({-1, K}).contiguous();  // [M, K]
  const int64_t M = x2d.size(0);
  const auto w1c = w1.contiguous(), w2c = w2.contiguous();
  const auto b1c = b1.defined() ? b1.contiguous() : torch::Tensor();
  const auto b2c = b2.defined() ? b2.contiguous() : torch::Tensor();
  TwoLayers l;
  l.x = x2d.data_ptr<float>(), l.K = K, l.N1 = N1, l.N2 = N2;
  l.w1 = packed_transpose(w1c);
  if (N2 <= 16)
    l.w2_rows = w2c.data_ptr<float>();
  else
    l.w2 = packed_transpose(w2c);
  if (b1c.defined()) l.b1 = b1c.data_ptr<float>();
  if (b2c.defined()) l.b2 = b2c.data_ptr<float>();
  auto out = torch::empty({M, N2}, x2d.options());
  l.out = out.data_ptr<float>();
  at::parallel_for(0, M, kernel::rows_per_task(2 * N1 * (K + N2)),
                   [&](int64_t b, int64_t e) { two_layer_rows(l, b, e); });
  auto sizes = x.sizes().vec();
  sizes.back() = N2;
  return out.view(sizes);  // [..., N2]
}

}  // namespace zoo::nn
