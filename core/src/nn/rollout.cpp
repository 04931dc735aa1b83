#include "zoo/nn/rollout.h"

#include <ATen/ATen.h>

namespace zoo::nn {

at::Tensor constant_velocity_rollout(const Batch& batch, int64_t frames) {
  const at::Tensor& h = batch.history;  // [B, N, T, 4]
  const int64_t T = h.size(2), F = batch.future_frames();
  const auto opts_long = at::TensorOptions().dtype(at::kLong).device(h.device());
  const LastObserved lo = last_observed(batch);
  const at::Tensor& last = lo.index;  // [B, N]
  const at::Tensor t_index = at::arange(T, opts_long);
  const at::Tensor recent =
      batch.history_mask & (t_index > (last - frames).unsqueeze(-1));        // [B, N, T]
  const at::Tensor count = recent.sum(-1).clamp_min(1).to(h.scalar_type());  // [B, N]
  const at::Tensor velocity =
      (h.slice(-1, 2, 4) * recent.unsqueeze(-1)).sum(2) / count.unsqueeze(-1);  // [B, N, 2]
  // Frames from the last observation to each future frame: (T-1-last) + f + 1.
  const at::Tensor steps =
      (T - 1 - last).unsqueeze(-1) + at::arange(1, F + 1, opts_long);               // [B, N, F]
  const at::Tensor elapsed = (steps.to(h.scalar_type()) * batch.dt).unsqueeze(-1);  // [B, N, F, 1]
  const at::Tensor point = lo.position.unsqueeze(2) + velocity.unsqueeze(2) * elapsed;
  return point * lo.seen.unsqueeze(-1).unsqueeze(-1).to(h.scalar_type());  // [B, N, F, 2]
}

Schema future_anchor_schema() {
  return Schema().choice("future_anchor", {"constant-velocity", "last-position"},
                         "constant-velocity",
                         "where decoded displacements start: the constant-velocity roll-out "
                         "(the network learns the departure from CV) or the last observed "
                         "position");
}

FutureAnchor future_anchor_from_config(const Config& config) {
  return Options(config, future_anchor_schema()).choice("future_anchor") == "constant-velocity"
             ? FutureAnchor::kConstantVelocity
             : FutureAnchor::kLastPosition;
}

at::Tensor future_anchor(const Batch& batch, FutureAnchor anchor) {
  if (anchor == FutureAnchor::kConstantVelocity) return constant_velocity_rollout(batch);
  const int64_t F = batch.future_frames();
  const at::Tensor position = last_observed(batch).position;  // [B, N, 2]
  return position.unsqueeze(2).expand({position.size(0), position.size(1), F, 2});
}

}  // namespace zoo::nn
