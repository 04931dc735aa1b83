#pragma once
// EvalScope: puts a module in eval mode for a scope and restores its mode
// after (a model's predict() inside a training loop).
#include <memory>

#include <c10/core/InferenceMode.h>
#include <torch/csrc/autograd/grad_mode.h>
#include <torch/nn/module.h>

namespace zoo::nn {

class EvalScope {
 public:
  explicit EvalScope(torch::nn::Module& m) : m_(m), was_(m.is_training()) { m_.eval(); }
  ~EvalScope() { m_.train(was_); }
  EvalScope(const EvalScope&) = delete;
  EvalScope& operator=(const EvalScope&) = delete;

 private:
  torch::nn::Module& m_;
  bool was_;
};

// What a predict() without PredictOptions::keep_grad runs under: eval mode
// and no gradients; called without autograd already (evaluation), inference
// mode (no autograd bookkeeping per op); called with it (a model reading its
// stage's prediction in training), only no_grad, so that the results stay
// ordinary tensors. keep_grad: nothing changes.
class PredictScope {
 public:
  PredictScope(torch::nn::Module& m, bool keep_grad)
      : m_(keep_grad ? nullptr : &m), was_(m.is_training()) {
    if (!m_) return;
    if (torch::GradMode::is_enabled())
      no_grad_ = std::make_unique<torch::NoGradGuard>();
    else
      inference_ = std::make_unique<c10::InferenceMode>();
    m_->eval();
  }
  ~PredictScope() {
    if (m_) m_->train(was_);
  }
  PredictScope(const PredictScope&) = delete;
  PredictScope& operator=(const PredictScope&) = delete;

 private:
  torch::nn::Module* m_;
  bool was_;
  // (unique_ptr, not optional: GCC 12 warns of optional guards here)
  std::unique_ptr<torch::NoGradGuard> no_grad_;
  std::unique_ptr<c10::InferenceMode> inference_;
};

}  // namespace zoo::nn
