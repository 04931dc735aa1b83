// The GRU step on a packed recurrent weight (gru_internal.h): where the
// packed kernels apply and the step over the threads.
#include <ATen/Parallel.h>
#include <ATen/record_function.h>
#include <torch/types.h>

#include "gru_internal.h"
#include "zoo/precision.h"

namespace zoo::nn::internal {

namespace {
// The least work of a step (flops) that its hidden units are shared out
// for: below it the second thread costs more than it saves.
constexpr int64_t kUnitSplitFlops = int64_t{1} << 19;
}  // namespace

bool packed_recurrent_fits(const torch::Tensor& w_hh) {
  if (!w_hh.device().is_cpu() || w_hh.scalar_type() != torch::kFloat || w_hh.dim() != 2)
    return false;
  const int64_t H = w_hh.size(1);
  return H > 0 && H % 16 == 0 && w_hh.size(0) == 3 * H &&
         kernel::packed_products_supported(zoo::recurrent_products_bf16());
}

std::optional<kernel::PackedMatrix> packed_recurrent_weight(const torch::Tensor& w_hh) {
  if (!packed_recurrent_fits(w_hh)) return std::nullopt;
  const auto w = w_hh.detach().contiguous();
  return kernel::pack_gru_weight(w.data_ptr<float>(), w.size(1), zoo::recurrent_products_bf16());
}

bool packed_step_fits(const torch::Tensor& gi, const torch::Tensor& h, const torch::Tensor& b_ih,
                      const torch::Tensor& b_hh) {
  auto rows_ok = [](const torch::Tensor& t) { return cpu_rows(t) && !records_grad(t); };
  const auto type = gi.scalar_type();
  return rows_ok(gi) && rows_ok(h) && (type == torch::kFloat || type == torch::kBFloat16) &&
         h.scalar_type() == torch::kFloat && gi.size(0) == h.size(0) &&
         gi.size(1) == 3 * h.size(1) && kernel_bias(b_ih) && kernel_bias(b_hh);
}

void packed_step(const torch::Tensor& gi, const torch::Tensor& h, const kernel::PackedMatrix& w,
                 const torch::Tensor& b_ih, const torch::Tensor& b_hh, float* out,
                 int64_t out_stride, float* saved, bool zero_state) {
  // Named in op profiles (zoo bench --profile-ops) as an op of its own.
  // Its inputs h [R, H] and gi give the profile its shapes and FLOPs.
  RECORD_FUNCTION("zoo::gru_packed_step", std::vector<c10::IValue>({h, gi}));
  const int64_t R = h.size(0), H = h.size(1);
  kernel::GruRows g;
  g.rows = R, g.hidden = H;
  g.gi = gi.data_ptr(), g.gi_stride = gi.stride(0);
  g.bf16 = gi.scalar_type() == torch::kBFloat16;
  if (b_ih.defined()) g.b_ih = b_ih.data_ptr<float>();
  if (b_hh.defined()) g.b_hh = b_hh.data_ptr<float>();
  if (!zero_state) g.h = h.data_ptr<float>(), g.h_stride = h.stride(0);
  g.out = out, g.out_stride = out_stride;
  if (saved) g.saved = saved, g.saved_stride = 4 * H;
  // A row costs 6 H^2 flops of product, and the gate pass. Fewer rows than
  // two threads' blocks (batch 1: GIRAFFE's 27 decoder rows) are shared by
  // hidden units instead, where the step is worth a second thread.
  const int64_t rows_per_task = kernel::rows_per_task(6 * H * H), groups = H / 16;
  if (R < 2 * rows_per_task && groups >= 2 && at::get_num_threads() > 1 &&
      R * 6 * H * H >= kUnitSplitFlops) {
    at::parallel_for(0, groups, 1, [&](int64_t begin, int64_t end) {
      kernel::gru_rows_packed(g, w, 0, R, begin, end);
    });
    return;
  }
  at::parallel_for(0, R, rows_per_task,
                   [&](int64_t begin, int64_t end) { kernel::gru_rows_packed(g, w, begin, end); });
}

}  // namespace zoo::nn::internal
