#include "social_grid.h"

#include <ATen/ATen.h>

#include <zoo/slots.h>

namespace zoo::baselines {

at::Tensor social_grid_cells(const Batch& batch, const SocialGridOptions& o) {
  const LastObserved lo = last_observed(batch);
  const int64_t B = lo.position.size(0), N = lo.position.size(1);
  auto opts_long = at::TensorOptions().dtype(at::kLong).device(lo.position.device());
  // The lane column of each slot, in slot order (slots.h).
  auto lane = at::tensor({1, 1, 1, 0, 0, 0, 2, 2, 2}, opts_long).unsqueeze(0);  // [1, N]
  auto offset = lo.position - lo.position.select(1, 0).unsqueeze(1);            // [B, N, 2]
  auto dx = offset.select(-1, 0);                                               // [B, N]
  auto row = at::floor(dx / o.cell + static_cast<double>(o.length) / 2.0).to(at::kLong);
  auto is_target = at::arange(N, opts_long).unsqueeze(0) == 0;  // [1, N]
  auto valid = batch.agent_mask & lo.seen & lo.seen.select(1, 0).unsqueeze(1) & ~is_target &
               (row >= 0) & (row < o.length);                                        // [B, N]
  auto cell = at::where(valid, lane * o.length + row, at::full({}, -1, opts_long));  // [B, N]

  // Nearest wins: slot i loses to a valid slot j in the same cell that is
  // nearer (or as near with a lower slot index).
  auto distance = offset.norm(2, -1);  // [B, N]
  auto same = (cell.unsqueeze(2) == cell.unsqueeze(1)) & valid.unsqueeze(2) & valid.unsqueeze(1);
  auto index = at::arange(N, opts_long);
  auto nearer = (distance.unsqueeze(1) < distance.unsqueeze(2)) |
                ((distance.unsqueeze(1) == distance.unsqueeze(2)) &
                 (index.view({1, 1, N}) < index.view({1, N, 1})));  // [B, i, j]: j beats i
  auto loses = (same & nearer).any(-1);                             // [B, N]
  (void)B;
  return at::where(loses, at::full({}, -1, opts_long), cell);
}

}  // namespace zoo::baselines
