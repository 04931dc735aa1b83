#include "last_observed.h"

#include <torch/torch.h>

namespace zoo::baselines {

LastObserved last_observed(const Batch& batch) {
  const auto& h = batch.history;  // [B, N, T, 4]
  const int64_t B = h.size(0), N = h.size(1), T = h.size(2);
  auto opts_long = torch::TensorOptions().dtype(torch::kLong).device(h.device());
  auto t_index = torch::arange(T, opts_long);  // [T]
  LastObserved out;
  out.index =
      torch::where(batch.history_mask, t_index, torch::full({}, -1, opts_long)).amax(-1);  // [B, N]
  out.seen = out.index >= 0;                                                               // [B, N]
  auto gather_index = out.index.clamp_min(0).view({B, N, 1, 1}).expand({B, N, 1, 2});
  out.position = h.slice(-1, 0, 2).gather(2, gather_index).squeeze(2) *
                 out.seen.unsqueeze(-1).to(h.scalar_type());  // [B, N, 2]
  return out;
}

}  // namespace zoo::baselines
