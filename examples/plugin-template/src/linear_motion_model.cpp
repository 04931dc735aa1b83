#include "linear_motion_model.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <zoo/error.h>

namespace zoo_template {

// Two linear layers: [.., frames * 4] -> hidden -> [.., F * 2].
struct LinearMotionNet : torch::nn::Module {
  LinearMotionNet(int64_t in, int64_t hidden, int64_t out)
      : encode(register_module("encode", torch::nn::Linear(in, hidden))),
        decode(register_module("decode", torch::nn::Linear(hidden, out))) {}
  torch::nn::Linear encode, decode;
};

LinearMotionModel::LinearMotionModel(const zoo::Config& config)
    : frames_(config.get_int("frames", 5)), future_frames_(config.get_int("future_frames", 50)) {
  const int64_t hidden = config.get_int("hidden", 32);
  if (frames_ < 1) config.fail("frames", fmt::format("expected an integer >= 1, got {}", frames_));
  if (hidden < 1) config.fail("hidden", fmt::format("expected an integer >= 1, got {}", hidden));
  if (future_frames_ < 1) {
    config.fail("future_frames", fmt::format("expected an integer >= 1, got {}", future_frames_));
  }
  net_ = std::make_shared<LinearMotionNet>(frames_ * 4, hidden, future_frames_ * 2);
}

LinearMotionModel::~LinearMotionModel() = default;

std::shared_ptr<torch::nn::Module> LinearMotionModel::module() {
  return net_;
}

at::Tensor LinearMotionModel::forward(const zoo::Batch& batch) {
  const int64_t B = batch.batch_size(), N = batch.history.size(1), T = batch.history_frames();
  if (T < frames_) {
    throw zoo::Error(
        fmt::format("template-linear: needs {} history frames, the batch has {}", frames_, T));
  }
  if (batch.future_frames() != future_frames_) {
    throw zoo::Error(fmt::format("template-linear: built for {} future frames, the batch has {}",
                                 future_frames_, batch.future_frames()));
  }
  // Only observed frames count (zoo check feeds garbage to the others):
  // positions relative to each agent's last observed one, unobserved zeroed.
  const zoo::LastObserved last = zoo::last_observed(batch);  // position [B, N, 2]
  auto recent = batch.history.slice(2, T - frames_, T);      // [B, N, frames, 4]
  auto observed = batch.history_mask.slice(2, T - frames_, T).unsqueeze(-1).to(recent.dtype());
  auto relative =
      torch::cat({recent.slice(-1, 0, 2) - last.position.unsqueeze(2), recent.slice(-1, 2, 4)},
                 -1) *
      observed;  // [B, N, frames, 4]
  auto hidden = torch::relu(net_->encode(relative.reshape({B, N, frames_ * 4})));  // [B, N, H]
  auto offsets = net_->decode(hidden).view({B, N, future_frames_, 2});             // [B, N, F, 2]
  return last.position.unsqueeze(2) + offsets;
}

zoo::Prediction LinearMotionModel::predict(const zoo::Batch& batch, const zoo::PredictOptions&) {
  torch::NoGradGuard no_grad;
  zoo::Prediction p;
  p.point = forward(batch) * batch.agent_mask.view({batch.batch_size(), -1, 1, 1});
  return p;
}

zoo::LossTerms LinearMotionModel::loss(const zoo::Batch& batch) {
  auto error = (forward(batch) - batch.future).pow(2).sum(-1);  // [B, N, F]
  auto mask = batch.future_mask.to(error.scalar_type());
  auto mse = (error * mask).sum() / mask.sum().clamp_min(1);
  return {{"total", mse}, {"mse", mse}};
}

}  // namespace zoo_template
