#include "zoo/nn/linear.h"

#include <algorithm>
#include <vector>

#include <ATen/Parallel.h>
#include <ATen/autocast_mode.h>
#include <ATen/record_function.h>
#include <c10/core/impl/LocalDispatchKeySet.h>
#include <torch/torch.h>

#include "onednn_matmul.h"
#include "records_grad.h"
#include "zoo/cpu.h"

namespace zoo::nn {

namespace {

using internal::records_any_grad;
using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

// Whether oneDNN's product (onednn_matmul.h) takes x W^T + b: float CPU
// tensors, no autocast, zoo's kernels on (ZOO_KERNELS), and a product large
// enough to pay for the call (the sizes zoo's packed kernels took before:
// with autograd from 256 rows and 4 M multiply-adds, the weight gradient
// summed over the rows; without, from 16 rows and 64 K, or fewer rows of a
// weight of 4 K values). Otherwise LibTorch's.
bool takes_onednn(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b,
                  bool with_grad) {
  auto float_cpu = [](const torch::Tensor& t) {
    return t.device().is_cpu() && t.scalar_type() == torch::kFloat;
  };
  if (x.dim() < 1 || w.dim() != 2 || !float_cpu(x) || !float_cpu(w) ||
      (b.defined() && (!float_cpu(b) || b.dim() != 1 || b.size(0) != w.size(0))))
    return false;  // (a bias that broadcasts, [1], is torch's to add)
  if (at::autocast::is_cpu_enabled() || !zoo::cpu::features().zoo_kernels) return false;
  const int64_t K = w.size(1), N = w.size(0), M = K > 0 ? x.numel() / K : 0;
  if (x.size(-1) != K || M == 0) return false;
  if (with_grad) return M >= 256 && M * N * K >= (int64_t{1} << 22);
  if (M >= 16) return M * N * K >= (int64_t{1} << 16);
  return N * K >= (int64_t{1} << 12);
}

// a [M, K] (contiguous) x B [K, N] (+ bias [N]) (relu) into c [M, N] rows
// on oneDNN, B = W^T for a weight w [N, K] (transposed) or w itself
// [K, N]; shown as one op with a's and B's shapes in op profiles (zoo
// bench --profile-ops).
void onednn_into(const torch::Tensor& a, const torch::Tensor& w, bool transposed,
                 const torch::Tensor& bias, bool relu, float* c) {
  const auto wc = w.contiguous();
  const auto b = transposed ? wc.t() : wc;  // [K, N]
  RECORD_FUNCTION("zoo::onednn_mm", std::vector<c10::IValue>({a, b}));
  const auto bias_values = bias.defined() ? bias.contiguous() : torch::Tensor();
  onednn::Product p;
  p.m = a.size(0), p.k = a.size(1), p.n = b.size(1);
  p.a = a.data_ptr<float>();
  p.b = wc.data_ptr<float>();
  p.b_layout = transposed ? onednn::Layout::kColumns : onednn::Layout::kRows;
  if (bias_values.defined()) p.bias = bias_values.data_ptr<float>();
  p.relu = relu;
  p.c = c;
  onednn::matmul(p);
}
torch::Tensor onednn_product(const torch::Tensor& a, const torch::Tensor& w, bool transposed,
                             const torch::Tensor& bias, bool relu = false) {
  auto out = torch::empty({a.size(0), transposed ? w.size(0) : w.size(1)}, a.options());
  onednn_into(a, w, transposed, bias, relu, out.data_ptr<float>());
  return out;
}

// sum over rows r of a[r]^T b[r] for a [M, N], b [M, K] (contiguous) ->
// [N, K] = a^T b: a weight gradient, a read transposed in place.
torch::Tensor outer_product_sum(const torch::Tensor& a, const torch::Tensor& b) {
  RECORD_FUNCTION("zoo::onednn_mm", std::vector<c10::IValue>({a.t(), b}));
  auto out = torch::empty({a.size(1), b.size(1)}, a.options());
  onednn::Product p;
  p.m = a.size(1), p.k = a.size(0), p.n = b.size(1);
  p.a = a.data_ptr<float>(), p.a_layout = onednn::Layout::kColumns;
  p.b = b.data_ptr<float>();
  p.c = out.data_ptr<float>();
  onednn::matmul(p);
  return out;
}

struct OneDnnLinear : torch::autograd::Function<OneDnnLinear> {
  // x [M, K] contiguous, w [N, K], b [N] or [0] for none (autograd's
  // functions take no undefined inputs) -> [M, N]
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& w,
                               const torch::Tensor& b) {
    const auto wc = w.contiguous();
    ctx->save_for_backward({x, wc});
    ctx->saved_data["bias"] = b.numel() > 0;
    return onednn_product(x, wc, true, b.numel() > 0 ? b : torch::Tensor());
  }
  // Once differentiable: the gradients are computed without a graph of
  // their own (no second derivatives through this layer).
  static tensor_list backward(AutogradContext* ctx, tensor_list grads) {
    c10::impl::ExcludeDispatchKeyGuard float_products(c10::DispatchKey::AutocastCPU);
    const auto v = ctx->get_saved_variables();
    const auto &x = v[0], &w = v[1];
    const auto gy = grads[0].to(torch::kFloat).contiguous();  // [M, N]
    torch::Tensor dx, dw, db;
    if (ctx->needs_input_grad(0)) dx = onednn_product(gy, w, false, {});  // [M, K] = gy W
    if (ctx->needs_input_grad(1)) dw = outer_product_sum(gy, x);          // [N, K] = gy^T x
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
  if (!takes_onednn(x, w, b, with_grad)) return torch::linear(x, w, b);
  auto sizes = x.sizes().vec();
  sizes.back() = w.size(0);
  const auto x2d = x.reshape({-1, w.size(1)}).contiguous();  // [M, K]
  const auto y = with_grad
                     ? OneDnnLinear::apply(x2d, w, b.defined() ? b : torch::empty({0}, w.options()))
                     : onednn_product(x2d, w, true, b);
  return y.view(sizes);  // [..., out]
}

torch::Tensor linear_relu_linear(const torch::nn::LinearImpl& first,
                                 const torch::nn::LinearImpl& second, const torch::Tensor& x) {
  // The rows in storage order: a [A, B, K] view of a dense [B, A, K] is
  // computed as that [B, A, K] (each row on its own: the same values, on
  // every path below) and returned as the same kind of view.
  if (x.dim() == 3 && !x.is_contiguous() && x.transpose(0, 1).is_contiguous())
    return linear_relu_linear(first, second, x.transpose(0, 1)).transpose(0, 1);
  const auto &w1 = first.weight, &b1 = first.bias, &w2 = second.weight, &b2 = second.bias;
  if (records_any_grad({x, w1, b1, w2, b2}) || !takes_onednn(x, w1, b1, true) || w2.dim() != 2 ||
      w2.size(1) != w1.size(0) || w2.scalar_type() != torch::kFloat || !w2.device().is_cpu() ||
      (b2.defined() && (b2.scalar_type() != torch::kFloat || !b2.device().is_cpu() ||
                        b2.dim() != 1 || b2.size(0) != w2.size(0))))
    return linear(second, linear(first, x).relu_());
  const int64_t K = w1.size(1), N1 = w1.size(0), N2 = w2.size(0);
  const auto x2d = x.reshape({-1, K}).contiguous();  // [M, K]
  const int64_t M = x2d.size(0);
  // Blocks of rows whose hidden values (about 1 MB) stay in cache between
  // the two products: RHINO's MLPs at b 64 took 23.3 ms in blocks of 512
  // rows, 20.9 in blocks of 2048 and 34.0 in one block (zoo bench
  // --profile-ops, zoo::onednn_mm).
  const int64_t block = std::max<int64_t>(256, (int64_t{1} << 18) / N1);
  auto out = torch::empty({M, N2}, x2d.options());
  for (int64_t r0 = 0; r0 < M; r0 += block) {
    const int64_t rows = std::min(block, M - r0);
    const auto hidden = onednn_product(x2d.narrow(0, r0, rows), w1, true, b1, true);  // [rows, N1]
    onednn_into(hidden, w2, true, b2, false, out.data_ptr<float>() + r0 * N2);
  }
  auto sizes = x.sizes().vec();
  sizes.back() = N2;
  return out.view(sizes);  // [..., N2]
}

}  // namespace zoo::nn
