// The model: the one file to edit when you write your own. This one is the
// smallest trainable zoo model: each agent's constant-velocity roll-out
// plus a correction an MLP reads from the agent's last `frames` history
// frames. Shapes: B windows, N agent slots, T history, F future frames.
#include "model.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <optional>

#include <zoo/batch.h>
#include <zoo/error.h>
#include <zoo/nn/eval_scope.h>
#include <zoo/nn/rollout.h>
#include <zoo/registry.h>

namespace zoo_model {

zoo::Schema LinearMotionModel::schema() {
  // Each key once: its type, default, allowed range and help. `zoo config
  // schema NAME` prints this; the getters of zoo::Options read from it.
  return zoo::Schema()
      .integer("frames", 5, 1, 1000, "history frames the MLP reads")
      .integer("hidden", 32, 1, 4096, "width of the hidden layer")
      .positive("position_scale", 10.0, "m per network unit");
}

LinearMotionModel::LinearMotionModel(const zoo::Config& config, const zoo::WindowSpec& window)
    : window_(window) {
  const zoo::Options o(config, schema());
  frames_ = o.integer("frames");
  future_frames_ = window.future;  // F comes from the dataset, not from a key
  if (frames_ > window.history) {
    config.fail("frames", fmt::format("expected at most the dataset's {} history frames, got {}",
                                      window.history, frames_));
  }
  scale_ = o.number("position_scale");
  net_ = Net(frames_ * 5, o.integer("hidden"), future_frames_ * 2);
}

std::string LinearMotionModel::name() const {
  return ZOO_MODEL_NAME;
}

zoo::Prediction LinearMotionModel::predict(const zoo::Batch& batch,
                                           const zoo::PredictOptions& options) {
  // Inference runs in eval mode without autograd, unless a model holding
  // this one as a stage asks to keep the graph (options.keep_grad).
  zoo::nn::EvalScope eval(*net_);
  std::optional<torch::NoGradGuard> no_grad;
  if (!options.keep_grad) no_grad.emplace();
  zoo::Prediction p;
  p.point = forward(batch) * batch.agent_mask.view({batch.batch_size(), -1, 1, 1});
  return p;
}

zoo::LossTerms LinearMotionModel::loss(const zoo::Batch& batch) {
  auto error = (forward(batch) - batch.future).pow(2).sum(-1);  // [B, N, F]
  auto mask = batch.future_mask & batch.agent_mask.unsqueeze(-1);
  auto weight = mask.to(error.scalar_type());
  auto mse = (error * weight).sum() / weight.sum().clamp_min(1);
  return {{"total", mse}, {"mse", mse}};
}

at::Tensor LinearMotionModel::forward(const zoo::Batch& batch) {
  const int64_t B = batch.batch_size(), N = batch.history.size(1), T = batch.history_frames();
  window_.check(batch, name());  // one line when the batch has another T or F
  if (T < frames_) {
    throw zoo::Error(
        fmt::format("{}: reads {} history frames, the batch has {}", name(), frames_, T));
  }
  // Only observed frames count (zoo check feeds garbage to the others):
  // positions relative to each agent's last observed one, unobserved
  // frames zeroed, and the observed flag as a fifth feature.
  const zoo::LastObserved last = zoo::last_observed(batch);  // position [B, N, 2]
  auto recent = batch.history.slice(2, T - frames_, T);      // [B, N, frames, 4]
  auto observed = batch.history_mask.slice(2, T - frames_, T).unsqueeze(-1).to(recent.dtype());
  auto relative = (recent.slice(-1, 0, 2) - last.position.unsqueeze(2)) / scale_;
  auto features =
      torch::cat({relative * observed, recent.slice(-1, 2, 4) / scale_ * observed, observed},
                 -1);  // [B, N, frames, 5]
  auto hidden = torch::relu(net_->encode(features.reshape({B, N, frames_ * 5})));  // [B, N, H]
  auto correction = net_->decode(hidden).view({B, N, future_frames_, 2}) * scale_;
  return zoo::nn::constant_velocity_rollout(batch) + correction;  // [B, N, F, 2]
}

// The model under the name CMakeLists.txt sets: its schema and constructor
// (zoo::add_component) added to the plugin when zoo loads it.
ZOO_REGISTER(models, LinearMotionModel, ZOO_MODEL_NAME,
             "an out-of-tree model plugin (examples/plugin-template)");

}  // namespace zoo_model
