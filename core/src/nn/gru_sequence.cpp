// gru_sequence (gru_internal.h): the GRU recurrence as one autograd node.
#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <c10/core/impl/LocalDispatchKeySet.h>
#include <torch/torch.h>

#include "gru_cell_kernel.h"
#include "gru_internal.h"
#include "zoo/cpu.h"

namespace zoo::nn::internal {

namespace {

using torch::autograd::AutogradContext;
using torch::autograd::tensor_list;

int64_t grain(int64_t H) {
  return std::max<int64_t>(1, at::internal::GRAIN_SIZE / (4 * H));
}

// sum_t g_t^T h_{t-1} -> [K, H], for g [T, R, K] (rows may be strided) and
// h_{-1} = h0 [R, H], h_t = hs[t] [T, R, H]: the steps from 1 on in one
// product (time-major, so they read the states 0..T-2 in place).
torch::Tensor over_steps(const torch::Tensor& g, const torch::Tensor& h0, const torch::Tensor& hs) {
  const int64_t T = g.size(0), R = g.size(1);
  auto d = torch::mm(g[0].t(), h0);
  if (T > 1)
    d.addmm_(g.narrow(0, 1, T - 1).reshape({(T - 1) * R, g.size(2)}).t(),
             hs.narrow(0, 0, T - 1).reshape({(T - 1) * R, hs.size(2)}));
  return d;
}

struct GruSequence : torch::autograd::Function<GruSequence> {
  // gi [T, R, 3H], h0 [R, H], w_hh [3H, H], b_hh [3H] -> hs [T, R, H] and
  // its last step [R, H] (a copy, so that a caller who reads only it has
  // no [T, R, H] gradient of zeros made for it).
  static tensor_list forward(AutogradContext* ctx, const torch::Tensor& gi, const torch::Tensor& h0,
                             const torch::Tensor& w_hh, const torch::Tensor& b_hh) {
    RECORD_FUNCTION("zoo::gru_sequence", std::vector<c10::IValue>{});
    const int64_t T = gi.size(0), R = gi.size(1), H = h0.size(1);
    auto opts = h0.options().dtype(torch::kFloat);
    auto hs = torch::empty({T, R, H}, opts);
    auto saved = torch::empty({T, R, 4 * H}, opts);  // r, z, n, gh_n + b_hh_n
    const auto w = w_hh.t();
    const auto bias = b_hh.contiguous();
    SerialWhenSmall serial(R * 3 * H);
    torch::Tensor h = h0.contiguous();
    const auto packed = packed_recurrent_weight(w_hh);
    for (int64_t t = 0; t < T; ++t) {
      if (packed && packed_step_fits(gi.select(0, t), h, {}, bias)) {
        packed_step(gi.select(0, t), h, *packed, {}, bias, hs[t].data_ptr<float>(), H,
                    saved[t].data_ptr<float>());
        h = hs[t];
        continue;
      }
      auto gh = torch::mm(h, w);  // [R, 3H], bf16 under autocast
      auto git = gi.select(0, t);
      if (git.scalar_type() != gh.scalar_type())
        git = git.to(torch::kFloat), gh = gh.to(torch::kFloat);
      kernel::GruRows g;
      g.rows = R, g.hidden = H;
      g.gi = git.data_ptr(), g.gi_stride = git.stride(0);
      g.gh = gh.data_ptr(), g.gh_stride = gh.stride(0);
      g.bf16 = gh.scalar_type() == torch::kBFloat16;
      g.b_hh = bias.data_ptr<float>();
      g.h = h.data_ptr<float>(), g.h_stride = h.stride(0);
      g.out = hs[t].data_ptr<float>(), g.out_stride = H;
      g.saved = saved[t].data_ptr<float>(), g.saved_stride = 4 * H;
      at::parallel_for(0, R, grain(H), [&](int64_t b, int64_t e) { kernel::gru_rows(g, b, e); });
      h = hs[t];  // [R, H]
    }
    ctx->save_for_backward({h0, w_hh, hs, saved});
    ctx->set_materialize_grads(false);  // an output not used has no gradient
    return {hs, hs[T - 1].clone()};
  }

  // d hs [T, R, H], d last [R, H] (either undefined) -> d gi, d h0, d w_hh, d b_hh
  static tensor_list backward(AutogradContext* ctx, tensor_list grads) {
    RECORD_FUNCTION("zoo::gru_sequence_backward", std::vector<c10::IValue>{});
    c10::impl::ExcludeDispatchKeyGuard float_products(c10::DispatchKey::AutocastCPU);
    const auto v = ctx->get_saved_variables();
    const auto &h0 = v[0], &w_hh = v[1], &hs = v[2], &saved = v[3];
    const int64_t T = hs.size(0), R = hs.size(1), H = hs.size(2);
    auto opts = hs.options();
    auto as_float = [](const torch::Tensor& g) {
      return g.defined() ? g.to(torch::kFloat).contiguous() : g;
    };
    const torch::Tensor g_hs = as_float(grads[0]);
    auto dgi = torch::empty({T, R, 3 * H}, opts), dgh_n = torch::empty({T, R, H}, opts);
    auto dgh = torch::empty({R, 3 * H}, opts);  // a step's
    // d h_{t-1} = dh_direct + dgh W_hh, written into one of two buffers in
    // turn (the step reads the other: the later step's carry).
    torch::Tensor next_carry[2] = {torch::empty({R, H}, opts), torch::empty({R, H}, opts)};
    const auto w = w_hh.to(torch::kFloat).contiguous();
    // W_hh [3H, H] as B of C = A B (fp32: the backward is float).
    const auto packed =
        kernel::packed_products_supported(false)
            ? std::optional(kernel::pack_matrix(w.data_ptr<float>(), 3 * H, H, H, 1, false))
            : std::nullopt;
    const auto h0f = h0.contiguous();
    torch::Tensor carry = as_float(grads[1]);  // d h_t from the later steps (and d last), [R, H]
    SerialWhenSmall serial(R * 3 * H);
    for (int64_t t = T - 1; t >= 0; --t) {
      auto& dh_direct = next_carry[t % 2];
      const torch::Tensor h_prev = t > 0 ? hs[t - 1] : h0f;  // [R, H]
      kernel::GruRowsGrad g;
      g.rows = R, g.hidden = H;
      if (g_hs.defined()) g.g_out = g_hs[t].data_ptr<float>(), g.g_out_stride = H;
      if (carry.defined()) g.g_carry = carry.data_ptr<float>();
      g.saved = saved[t].data_ptr<float>(), g.saved_stride = 4 * H;
      g.h = h_prev.data_ptr<float>(), g.h_stride = H;
      g.dgi = dgi[t].data_ptr<float>(), g.dgi_stride = 3 * H;
      g.dgh = dgh.data_ptr<float>(), g.dgh_n = dgh_n[t].data_ptr<float>();
      g.dh_direct = dh_direct.data_ptr<float>();
      at::parallel_for(0, R, grain(H),
                       [&](int64_t b, int64_t e) { kernel::gru_rows_backward(g, b, e); });
      if (packed) {  // dh_direct += dgh W_hh in place
        RECORD_FUNCTION("zoo::packed_mm", std::vector<c10::IValue>({dgh, w}));  // for profiles
        at::parallel_for(0, R, kernel::rows_per_task(6 * H * H), [&](int64_t b, int64_t e) {
          kernel::packed_gemm(dgh.data_ptr<float>(), 3 * H, *packed, dh_direct.data_ptr<float>(), H,
                              true, b, e);
        });
        carry = dh_direct;  // d h_{t-1} [R, H]
      } else {
        carry = torch::addmm(dh_direct, dgh, w);  // d h_{t-1} [R, H]
      }
    }
    // The weight gradient over all steps at once, sum_t dgh_t^T h_{t-1}: the
    // r and z rows from dgi (the same values), the n rows from dgh_n.
    auto dgi_rz = dgi.narrow(2, 0, 2 * H);                                             // [T, R, 2H]
    auto d_w = torch::cat({over_steps(dgi_rz, h0f, hs), over_steps(dgh_n, h0f, hs)});  // [3H, H]
    const std::vector<int64_t> steps_rows{0, 1};
    auto d_b = torch::cat({dgi_rz.sum(steps_rows), dgh_n.sum(steps_rows)});  // [3H]
    return {dgi, carry, d_w, d_b};
  }
};

}  // namespace

bool sequence_fits(const torch::Tensor& gi, const torch::Tensor& h0, const torch::Tensor& w_hh,
                   const torch::Tensor& b_hh) {
  const auto type = gi.scalar_type();
  const int64_t H = h0.dim() == 2 ? h0.size(1) : -1;
  return zoo::cpu::features().zoo_kernels && gi.device().is_cpu() && h0.device().is_cpu() &&
         w_hh.device().is_cpu() && b_hh.device().is_cpu() && gi.dim() == 3 && gi.size(0) > 0 &&
         gi.size(2) == 3 * H && gi.stride(2) == 1 &&
         (type == torch::kFloat || type == torch::kBFloat16) && h0.scalar_type() == torch::kFloat &&
         h0.size(0) == gi.size(1) && w_hh.scalar_type() == torch::kFloat &&
         b_hh.scalar_type() == torch::kFloat && w_hh.dim() == 2 && w_hh.size(0) == 3 * H &&
         w_hh.size(1) == H && b_hh.numel() == 3 * H;
}

SequenceOutput gru_sequence(const torch::Tensor& gi, const torch::Tensor& h0,
                            const torch::Tensor& w_hh, const torch::Tensor& b_hh) {
  auto out = GruSequence::apply(gi, h0, w_hh, b_hh);
  return {out[0], out[1]};
}

}  // namespace zoo::nn::internal
