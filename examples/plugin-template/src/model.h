#pragma once
// The model's declaration (model.cpp defines it, and registers it at its
// end with ZOO_REGISTER): its keys are schema(), and it is built from its
// [model] table and the dataset's window shape. ZOO_MODEL_NAME comes from
// CMakeLists.txt.
#include <torch/torch.h>

#include <memory>
#include <string>

#include <zoo/config.h>
#include <zoo/model.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

namespace zoo_model {

// [.., frames * 5] -> hidden -> [.., F * 2]
struct NetImpl : torch::nn::Module {
  NetImpl(int64_t in, int64_t hidden, int64_t out)
      : encode(register_module("encode", torch::nn::Linear(in, hidden))),
        decode(register_module("decode", torch::nn::Linear(hidden, out))) {}
  torch::nn::Linear encode, decode;
};
TORCH_MODULE(Net);

class LinearMotionModel : public zoo::Model {
 public:
  // The model's keys: the registry rejects any other key of its [model] table.
  static zoo::Schema schema();
  // `window`: the dataset's window shape (T, F, frame rate), which sizes the model.
  LinearMotionModel(const zoo::Config& config, const zoo::WindowSpec& window);

  std::string name() const override;
  bool trainable() const override { return true; }
  std::shared_ptr<torch::nn::Module> module() override { return net_.ptr(); }
  zoo::Prediction predict(const zoo::Batch& batch, const zoo::PredictOptions& options) override;
  zoo::LossTerms loss(const zoo::Batch& batch) override;

 private:
  at::Tensor forward(const zoo::Batch& batch);  // [B, N, F, 2]

  zoo::WindowSpec window_;
  int64_t frames_ = 0, future_frames_ = 0;
  double scale_ = 1.0;
  Net net_{nullptr};
};

}  // namespace zoo_model
