#pragma once
// A tiny linear model and an in-memory batch source for the trainer's
// tests (trainer_test.cpp, distributed_test.cpp).
#include <torch/torch.h>

#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <zoo/trainer.h>

namespace zoo::test {

// point = last position + w * last velocity * t (+ b): one learnable scale.
struct TinyNet : torch::nn::Module {
  torch::Tensor w, b;
  TinyNet() {
    w = register_parameter("w", torch::zeros({1}));
    b = register_parameter("b", torch::zeros({2}));
  }
};

class TinyModel : public zoo::Model {
 public:
  TinyModel() : net_(std::make_shared<TinyNet>()) {}
  std::string name() const override { return "tiny"; }
  bool trainable() const override { return true; }
  std::shared_ptr<torch::nn::Module> module() override { return net_; }
  torch::Tensor forward(const zoo::Batch& batch) {
    auto last = batch.history.select(2, -1);  // [B, N, 4]
    auto steps = torch::arange(1, batch.future_frames() + 1, torch::kFloat) * batch.dt;  // [F]
    return last.slice(-1, 0, 2).unsqueeze(2) +
           net_->w * last.slice(-1, 2, 4).unsqueeze(2) * steps.view({1, 1, -1, 1}) + net_->b;
  }
  zoo::Prediction predict(const zoo::Batch& batch, const zoo::PredictOptions&) override {
    zoo::Prediction p;
    p.point = forward(batch).detach();
    return p;
  }
  zoo::LossTerms loss(const zoo::Batch& batch) override {
    // The precision the trainer runs products in ([train] precision).
    product_type_ = torch::mm(torch::ones({1, 2}), torch::ones({2, 1})).scalar_type();
    auto err = (forward(batch) - batch.future).pow(2).sum(-1).select(1, 0).mean();
    if (poison_) err = err * std::numeric_limits<float>::quiet_NaN();
    return {{"total", err}, {"mse", err}, {"w", net_->w.detach().sum()}};
  }
  bool poison_ = false;
  torch::ScalarType product_type_ = torch::kDouble;

 private:
  std::shared_ptr<TinyNet> net_;
};

// Batches of targets moving at 20 m/s; the future keeps that speed, so the
// ideal w is 1 and b is 0. The order of batches is shuffled per epoch.
class Source : public zoo::BatchSource {
 public:
  explicit Source(int64_t batches, uint64_t seed) : batches_(batches), seed_(seed) {
    torch::manual_seed(static_cast<int64_t>(seed));
    for (int64_t i = 0; i < batches; ++i) {
      zoo::Batch b = zoo::Batch::empty(4, 3, 5);
      auto v = 15 + 10 * torch::rand({4, 1});
      for (int t = 0; t < 3; ++t) {
        b.history.select(2, t).select(1, 0).slice(-1, 0, 1).copy_(v * 0.1 * (t - 2));
        b.history.select(2, t).select(1, 0).slice(-1, 2, 3).copy_(v);
      }
      for (int f = 0; f < 5; ++f)
        b.future.select(2, f).select(1, 0).slice(-1, 0, 1).copy_(v * 0.1 * (f + 1));
      b.agent_mask.fill_(true);
      store_.push_back(b);
    }
  }
  int64_t num_batches() const override { return batches_; }
  int64_t num_windows() const override { return batches_ * 4; }
  int64_t batch_windows(int64_t) const override { return 4; }
  zoo::Batch batch(int64_t index, int64_t epoch) override {
    if (epoch == interrupt_epoch_ && index == interrupt_batch_) zoo::InterruptGuard::request();
    std::vector<int64_t> order(static_cast<std::size_t>(batches_));
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 rng(seed_ + static_cast<uint64_t>(epoch));
    std::shuffle(order.begin(), order.end(), rng);
    return store_[static_cast<std::size_t>(order[static_cast<std::size_t>(index)])];
  }
  int64_t interrupt_epoch_ = -1, interrupt_batch_ = -1;

 private:
  int64_t batches_;
  uint64_t seed_;
  std::vector<zoo::Batch> store_;
};

}  // namespace zoo::test
