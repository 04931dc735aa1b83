// gru_projected_last (gru_internal.h): a GRU's last hidden state for
// training with the input projection inside the node, step by step, and
// every weight gradient summed step by step while the step's values are in
// cache. What it saves against projecting all steps first (gru_sequence):
// the [T, R, 3H] input products and their gradient, written and read back
// from memory (RHINO's second stage: 11520 rows x 30 steps x 192 gates, 265
// MB each, read by two products of inner width 3 in the backward).
#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <c10/core/impl/LocalDispatchKeySet.h>
#include <torch/torch.h>

#include "gru_cell_kernel.h"
#include "gru_internal.h"

namespace zoo::nn::internal {

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

// Rows of the packed products and gate passes taken at a time per thread.
int64_t row_grain(int64_t work_per_row) {
  return std::max<int64_t>(48, (int64_t{1} << 20) / std::max<int64_t>(1, work_per_row));
}

// C [R, ...] (ldc) = A [R, k] (lda) B, or += when accumulate, rows over the threads.
void product(const float* a, int64_t lda, int64_t rows, const kernel::PackedMatrix& b, float* c,
             int64_t ldc, bool accumulate) {
  at::parallel_for(0, rows, row_grain(2 * b.k * b.n), [&](int64_t begin, int64_t end) {
    kernel::packed_gemm(a, lda, b, c, ldc, accumulate, begin, end);
  });
}

struct GruProjected : torch::autograd::Function<GruProjected> {
  // x [R, T, I], w_ih [3H, I], w_hh [3H, H], b_ih, b_hh [3H] -> the last state [R, H]
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x_in,
                               const torch::Tensor& w_ih, const torch::Tensor& w_hh,
                               const torch::Tensor& b_ih, const torch::Tensor& b_hh) {
    RECORD_FUNCTION("zoo::gru_projected", std::vector<c10::IValue>{});
    const auto x = x_in.contiguous();
    const int64_t R = x.size(0), T = x.size(1), I = x.size(2), H = w_hh.size(1);
    const auto packed_hh = packed_recurrent_weight(w_hh);  // bf16 under bf16 autocast
    const auto wi = w_ih.contiguous();
    const auto packed_ih =  // B = W_ih^T [I, 3H], in the recurrence's precision
        kernel::pack_matrix(wi.data_ptr<float>(), I, 3 * H, 1, I, packed_hh->bf16);
    auto opts = x.options();
    auto hs = torch::empty({T, R, H}, opts);
    auto saved = torch::empty({T, R, 4 * H}, opts);  // r, z, n, gh_n + b_hh_n
    auto gi = torch::empty({R, 3 * H}, opts);        // one step's x_t W_ih^T
    const auto bi = b_ih.contiguous(), bh = b_hh.contiguous();
    torch::Tensor h = torch::zeros({R, H}, opts);
    SerialWhenSmall serial(R * 3 * H);
    for (int64_t t = 0; t < T; ++t) {
      product(x.data_ptr<float>() + t * I, T * I, R, packed_ih, gi.data_ptr<float>(), 3 * H, false);
      packed_step(gi, h, *packed_hh, bi, bh, hs[t].data_ptr<float>(), H,
                  saved[t].data_ptr<float>());
      h = hs[t];  // [R, H]
    }
    ctx->save_for_backward({x, w_ih, w_hh, hs, saved});
    return hs[T - 1].clone();
  }

  // d last [R, H] -> d x, d w_ih, d w_hh, d b_ih, d b_hh
  static tensor_list backward(AutogradContext* ctx, tensor_list grads) {
    RECORD_FUNCTION("zoo::gru_projected_backward", std::vector<c10::IValue>{});
    c10::impl::ExcludeDispatchKeyGuard float_products(c10::DispatchKey::AutocastCPU);
    const auto v = ctx->get_saved_variables();
    const auto &x = v[0], &hs = v[3], &saved = v[4];
    const auto w_ih = v[1].contiguous(), w_hh = v[2].contiguous();
    const int64_t T = hs.size(0), R = hs.size(1), H = hs.size(2), I = x.size(2);
    auto opts = hs.options();
    const bool want_x = ctx->needs_input_grad(0);
    auto dx = want_x ? torch::empty({R, T, I}, opts) : torch::Tensor();
    auto dw_ih = torch::zeros({3 * H, I}, opts), dw_hh = torch::zeros({3 * H, H}, opts);
    auto db_ih = torch::zeros({3 * H}, opts), db_hh = torch::zeros({3 * H}, opts);
    auto dgi = torch::empty({R, 3 * H}, opts), dgh = torch::empty({R, 3 * H}, opts);
    auto dgh_n = torch::empty({R, H}, opts);  // the kernel's copy of dgh's n part, not needed here
    torch::Tensor next_carry[2] = {torch::empty({R, H}, opts), torch::empty({R, H}, opts)};
    const auto h0 = torch::zeros({R, H}, opts);
    // d h_{t-1} += dgh W_hh (B = W_hh [3H, H] as stored); d x_t = dgi W_ih (B = W_ih [3H, I]).
    const auto packed_hh = kernel::pack_matrix(w_hh.data_ptr<float>(), 3 * H, H, H, 1, false);
    const auto packed_ih = kernel::pack_matrix(w_ih.data_ptr<float>(), 3 * H, I, I, 1, false);
    torch::Tensor carry =
        grads[0].defined() ? grads[0].to(torch::kFloat).contiguous() : torch::zeros({R, H}, opts);
    SerialWhenSmall serial(R * 3 * H);
    // The weight gradients, each thread summing its rows' outer products
    // into its own copy; added up after the last step.
    const int threads = at::get_num_threads();
    std::vector<torch::Tensor> part_hh, part_ih;
    for (int i = 0; i < threads; ++i) {
      part_hh.push_back(torch::zeros({3 * H, H}, opts));
      part_ih.push_back(torch::zeros({3 * H, I}, opts));
    }
    for (int64_t t = T - 1; t >= 0; --t) {
      const torch::Tensor& h_prev = t > 0 ? hs[t - 1] : h0;  // [R, H]
      auto& dh_direct = next_carry[t % 2];
      kernel::GruRowsGrad g;
      g.rows = R, g.hidden = H;
      g.g_carry = carry.data_ptr<float>();
      g.saved = saved[t].data_ptr<float>(), g.saved_stride = 4 * H;
      g.h = h_prev.data_ptr<float>(), g.h_stride = H;
      g.dgi = dgi.data_ptr<float>(), g.dgi_stride = 3 * H;
      g.dgh = dgh.data_ptr<float>(), g.dgh_n = dgh_n.data_ptr<float>();
      g.dh_direct = dh_direct.data_ptr<float>();
      at::parallel_for(0, R, row_grain(12 * H),
                       [&](int64_t b, int64_t e) { kernel::gru_rows_backward(g, b, e); });
      product(dgh.data_ptr<float>(), 3 * H, R, packed_hh, dh_direct.data_ptr<float>(), H, true);
      carry = dh_direct;  // d h_{t-1} [R, H]
      if (want_x)
        product(dgi.data_ptr<float>(), 3 * H, R, packed_ih, dx.data_ptr<float>() + t * I, T * I,
                false);
      // sum_t dgh_t^T h_{t-1} and sum_t dgi_t^T x_t
      at::parallel_for(0, R, row_grain(8 * H * (H + I)), [&](int64_t b, int64_t e) {
        const int tid = at::get_thread_num();
        kernel::sum_outer_products(dgh.data_ptr<float>() + b * 3 * H, 3 * H,
                                   h_prev.data_ptr<float>() + b * H, H, e - b, 3 * H, H,
                                   part_hh[tid].data_ptr<float>(), H);
        kernel::sum_outer_products(dgi.data_ptr<float>() + b * 3 * H, 3 * H,
                                   x.data_ptr<float>() + b * T * I + t * I, T * I, e - b, 3 * H, I,
                                   part_ih[tid].data_ptr<float>(), I);
      });
      db_hh += dgh.sum(0), db_ih += dgi.sum(0);
    }
    for (int i = 0; i < threads; ++i)
      dw_hh += part_hh[i], dw_ih += part_ih[i];
    return {dx, dw_ih, dw_hh, db_ih, db_hh};
  }
};

}  // namespace

bool projected_fits(const torch::Tensor& x, const std::vector<torch::Tensor>& w) {
  auto float_cpu = [](const torch::Tensor& t) {
    return t.defined() && t.device().is_cpu() && t.scalar_type() == torch::kFloat;
  };
  if (x.dim() != 3 || x.size(0) == 0 || x.size(1) == 0 || w.size() != 4 || !float_cpu(x))
    return false;
  for (const auto& t : w)
    if (!float_cpu(t)) return false;
  const int64_t H = w[1].dim() == 2 ? w[1].size(1) : 0, I = x.size(2);
  return w[0].dim() == 2 && w[0].size(0) == 3 * H && w[0].size(1) == I && w[2].numel() == 3 * H &&
         w[3].numel() == 3 * H && packed_recurrent_fits(w[1]);
}

torch::Tensor gru_projected_last(const torch::Tensor& x, const std::vector<torch::Tensor>& w) {
  return GruProjected::apply(x, w[0], w[1], w[2], w[3]);
}

}  // namespace zoo::nn::internal
