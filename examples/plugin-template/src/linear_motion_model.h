#pragma once
// LinearMotionModel ("template-linear"): the smallest trainable zoo model.
// Only SDK headers (<zoo/...>) are included here, so this header stays
// cheap; torch lives in the .cpp.
#include <memory>

#include <zoo/config.h>
#include <zoo/model.h>

namespace zoo_template {

struct LinearMotionNet;  // the torch module, defined in the .cpp

class LinearMotionModel : public zoo::Model {
 public:
  explicit LinearMotionModel(const zoo::Config& config);
  ~LinearMotionModel() override;

  std::string name() const override { return "template-linear"; }
  zoo::Prediction predict(const zoo::Batch& batch, const zoo::PredictOptions& options) override;
  zoo::LossTerms loss(const zoo::Batch& batch) override;
  bool trainable() const override { return true; }
  std::shared_ptr<torch::nn::Module> module() override;

 private:
  at::Tensor forward(const zoo::Batch& batch);  // [B, N, F, 2]
  int64_t frames_, future_frames_;
  std::shared_ptr<LinearMotionNet> net_;
};

}  // namespace zoo_template
