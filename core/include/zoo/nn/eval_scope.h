#pragma once
// EvalScope: puts a module in eval mode for a scope and restores its mode
// after (a model's predict() inside a training loop).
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

}  // namespace zoo::nn
