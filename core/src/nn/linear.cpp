#include "zoo/nn/linear.h"

#include <ATen/Parallel.h>
#include <ATen/autocast_mode.h>
#include <ATen/record_function.h>
#include <c10/core/impl/LocalDispatchKeySet.h>
#include <torch/torch.h>

#include "packed_gemm.h"

namespace zoo::nn {

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

bool packable(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  auto float_cpu = [](const torch::Tensor& t) {
    return t.device().is_cpu() && t.scalar_type() == torch::kFloat;
  };
  if (x.dim() < 1 || w.dim() != 2 || !float_cpu(x) || !float_cpu(w) ||
      (b.defined() && !float_cpu(b)))
    return false;
  if (at::autocast::is_cpu_enabled() || !kernel::packed_products_supported(false)) return false;
  const int64_t K = w.size(1), N = w.size(0), M = K > 0 ? x.numel() / K : 0;
  return x.size(-1) == K && M >= 256 && M * N * K >= (int64_t{1} << 22);
}

// a [M, K] (contiguous) x the packed B [K, N] (+ bias [N]) -> [M, N], rows
// over the threads; `shown` is B as a tensor (a view), for op profiles.
torch::Tensor packed_product(const torch::Tensor& a, const kernel::PackedMatrix& b,
                             const torch::Tensor& bias, const torch::Tensor& shown) {
  RECORD_FUNCTION("zoo::packed_mm", std::vector<c10::IValue>({a, shown}));
  const int64_t M = a.size(0), N = b.n;
  auto out = bias.defined() ? bias.expand({M, N}).contiguous() : torch::empty({M, N}, a.options());
  at::parallel_for(0, M, kernel::rows_per_task(2 * b.k * N), [&](int64_t begin, int64_t end) {
    kernel::packed_gemm(a.data_ptr<float>(), b.k, b, out.data_ptr<float>(), N, bias.defined(),
                        begin, end);
  });
  return out;
}

kernel::PackedMatrix packed_transpose(const torch::Tensor& w) {  // W [N, K] as B = W^T [K, N]
  return kernel::pack_matrix(w.data_ptr<float>(), w.size(1), w.size(0), 1, w.size(1), false);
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
    if (ctx->needs_input_grad(1)) dw = torch::mm(gy.t(), x);  // [N, K]
    if (ctx->saved_data["bias"].toBool() && ctx->needs_input_grad(2)) db = gy.sum(0);
    return {dx, dw, db};
  }
};

}  // namespace

torch::Tensor linear(const torch::nn::LinearImpl& layer, const torch::Tensor& x) {
  const auto& w = layer.weight;
  const auto& b = layer.bias;
  if (!packable(x, w, b)) return torch::linear(x, w, b);
  auto sizes = x.sizes().vec();
  sizes.back() = w.size(0);
  const auto x2d = x.reshape({-1, w.size(1)}).contiguous();  // [M, K]
  const bool grad = torch::GradMode::is_enabled() &&
                    (x.requires_grad() || w.requires_grad() || (b.defined() && b.requires_grad()));
  torch::Tensor y;
  if (grad) {
    y = PackedLinear::apply(x2d, w, b.defined() ? b : torch::empty({0}, w.options()));
  } else {
    const auto wc = w.contiguous();
    y = packed_product(x2d, packed_transpose(wc), b, wc.t());
  }
  return y.view(sizes);  // [..., out]
}

}  // namespace zoo::nn
