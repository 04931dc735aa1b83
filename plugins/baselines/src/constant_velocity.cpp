#include "constant_velocity.h"

#include <torch/torch.h>

#include <zoo/nn/rollout.h>
#include <zoo/registry.h>

namespace zoo::baselines {

Schema ConstantVelocityModel::schema() {
  return Schema().integer("frames", 1, 1, 1000, "history frames the velocity is averaged over");
}

ConstantVelocityModel::ConstantVelocityModel(const Config& config)
    : frames_(Options(config, schema()).integer("frames")) {}

ConstantVelocityModel::~ConstantVelocityModel() = default;

// Each agent's velocity is the mean (vx, vy) over the observed frames among
// its last `frames` history frames, and its future starts from its last
// observed position; an agent whose last frame is missing is extrapolated
// across the gap too. Agents never observed predict zeros (masked out).
Prediction ConstantVelocityModel::predict(const Batch& batch, const PredictOptions&) {
  torch::NoGradGuard no_grad;
  Prediction out;
  out.point = zoo::nn::constant_velocity_rollout(batch, frames_);  // [B, N, F, 2]
  return out;
}

ZOO_REGISTER(models, ConstantVelocityModel, "cv",
             "constant velocity: each agent's recent mean velocity, extrapolated");

}  // namespace zoo::baselines
