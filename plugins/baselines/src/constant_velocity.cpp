#include "constant_velocity.h"

#include <torch/torch.h>

namespace zoo::baselines {

ConstantVelocityModel::ConstantVelocityModel(const Config& config)
    : frames_(config.get_int_at_least("frames", 1, 1)) {}

ConstantVelocityModel::~ConstantVelocityModel() = default;

// Each agent's velocity is the mean (vx, vy) over the observed frames among
// its last `frames` history frames, and its future starts from its last
// observed position; an agent whose last frame is missing is extrapolated
// across the gap too. Agents never observed predict zeros (masked out).
Prediction ConstantVelocityModel::predict(const Batch& batch, const PredictOptions&) {
  torch::NoGradGuard no_grad;
  const auto& h = batch.history;  // [B, N, T, 4]
  const int64_t T = h.size(2), F = batch.future_frames();
  auto opts_long = torch::TensorOptions().dtype(torch::kLong).device(h.device());
  auto t_index = torch::arange(T, opts_long);  // [T]
  const LastObserved lo = last_observed(batch);
  const auto& last = lo.index;  // [B, N]

  auto recent = batch.history_mask & (t_index > (last - frames_).unsqueeze(-1));  // [B, N, T]
  auto count = recent.sum(-1).clamp_min(1).to(h.scalar_type());                   // [B, N]
  auto velocity =
      (h.slice(-1, 2, 4) * recent.unsqueeze(-1)).sum(2) / count.unsqueeze(-1);  // [B, N, 2]

  // Frames from the last observation to each future frame: (T-1-last) + f + 1.
  auto steps = (T - 1 - last).unsqueeze(-1) + torch::arange(1, F + 1, opts_long);  // [B, N, F]
  auto elapsed = (steps.to(h.scalar_type()) * batch.dt).unsqueeze(-1);             // [B, N, F, 1]
  auto point = lo.position.unsqueeze(2) + velocity.unsqueeze(2) * elapsed;         // [B, N, F, 2]
  auto seen = lo.seen.unsqueeze(-1).unsqueeze(-1).to(h.scalar_type());

  Prediction out;
  out.point = point * seen;
  return out;
}

}  // namespace zoo::baselines
