// zoo/nn/small_bmm.h: the products' loop and its autograd node.
#include "zoo/nn/small_bmm.h"

#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <torch/torch.h>

#include "isa_variants.h"

namespace zoo::nn {

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

// One product's operands: A(r, j) = a[r * a_row + j * a_col]; B's rows p
// contiguous values b_row apart; C [m, p] contiguous.
struct Product {
  const float* a;
  int64_t a_row, a_col;
  const float* b;
  int64_t b_row;
  float* c;
  int64_t m, k, p;
};

// C's row r = sum_j A(r, j) B's row j: the inner loop runs along p (one
// variant of it per instruction set, isa_variants.h).
__attribute__((always_inline)) inline void rows_of_product(const Product& q) {
  for (int64_t r = 0; r < q.m; ++r) {
    float* __restrict c = q.c + r * q.p;
    for (int64_t i = 0; i < q.p; ++i)
      c[i] = 0.0f;
    for (int64_t j = 0; j < q.k; ++j) {
      const float s = q.a[r * q.a_row + j * q.a_col];
      const float* __restrict b = q.b + j * q.b_row;
      for (int64_t i = 0; i < q.p; ++i)
        c[i] += s * b[i];
    }
  }
}
ZOO_ISA_VARIANTS(product_rows, (const Product& q), rows_of_product(q))

// a [N, m, k] (any strides) x b [N, k, p] -> [N, m, p], no autograd.
torch::Tensor products(const torch::Tensor& a, const torch::Tensor& b_in) {
  RECORD_FUNCTION("zoo::small_bmm", std::vector<c10::IValue>({a, b_in}));
  const int64_t N = a.size(0), m = a.size(1), k = a.size(2), p = b_in.size(2);
  const auto b = b_in.stride(2) == 1 && b_in.stride(1) >= p ? b_in : b_in.contiguous();
  auto c = torch::empty({N, m, p}, a.options());
  const float* a_data = a.data_ptr<float>();
  const float* b_data = b.data_ptr<float>();
  float* c_data = c.data_ptr<float>();
  const int64_t grain = std::max<int64_t>(1, (int64_t{1} << 16) / std::max<int64_t>(1, m * k * p));
  at::parallel_for(0, N, grain, [&](int64_t begin, int64_t end) {
    for (int64_t n = begin; n < end; ++n)
      ZOO_ISA_CALL(product_rows,
                   ({a_data + n * a.stride(0), a.stride(1), a.stride(2), b_data + n * b.stride(0),
                     b.stride(1), c_data + n * m * p, m, k, p}));
  });
  return c;
}

struct SmallBmm : torch::autograd::Function<SmallBmm> {
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& a,
                               const torch::Tensor& b) {
    ctx->save_for_backward({a, b});
    return products(a, b);
  }
  // d C [N, m, p] -> d A = dC B^T [N, m, k], d B = A^T dC [N, k, p]
  static tensor_list backward(AutogradContext* ctx, tensor_list grads) {
    const auto v = ctx->get_saved_variables();
    const auto& dc = grads[0];
    torch::Tensor da, db;
    if (ctx->needs_input_grad(0)) da = products(dc, v[1].transpose(1, 2));
    if (ctx->needs_input_grad(1)) db = products(v[0].transpose(1, 2), dc);
    return {da, db};
  }
};

bool takes(const torch::Tensor& a, const torch::Tensor& b) {
  auto float_cpu = [](const torch::Tensor& t) {
    return t.device().is_cpu() && t.scalar_type() == torch::kFloat && t.dim() == 3;
  };
  return zoo::cpu::features().zoo_kernels && float_cpu(a) && float_cpu(b) &&
         a.size(0) == b.size(0) && a.size(2) == b.size(1);
}

}  // namespace

torch::Tensor small_bmm(const torch::Tensor& a, const torch::Tensor& b) {
  if (!takes(a, b)) return torch::bmm(a, b);
  const bool grad = torch::GradMode::is_enabled() && (a.requires_grad() || b.requires_grad());
  return grad ? SmallBmm::apply(a, b) : products(a, b);
}

}  // namespace zoo::nn
