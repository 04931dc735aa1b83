// TrainStep: one optimisation step, shared by the trainer and `zoo bench`;
// and the loss terms' bookkeeping.
#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>

#include "zoo/error.h"
#include "zoo/loss_weight.h"
#include "zoo/trainer.h"

namespace zoo {

void LossSums::add(const std::map<std::string, double>& terms) {
  for (const auto& [k, v] : terms)
    sum[k] += v;
  ++batches;
}

std::map<std::string, double> LossSums::mean() const {
  std::map<std::string, double> out;
  for (const auto& [k, v] : sum)
    out[k] = v / static_cast<double>(std::max<int64_t>(1, batches));
  return out;
}

std::map<std::string, double> loss_numbers(const LossTerms& terms, int64_t epoch, int64_t batch) {
  std::map<std::string, double> out;
  for (const auto& [k, v] : terms) {
    const double x = v.item<double>();
    if (!std::isfinite(x)) {
      throw Error(
          fmt::format("epoch {} batch {}: loss term '{}' is {} (try a lower lr or grad_clip)",
                      epoch + 1, batch, k, x));
    }
    out[k] = x;
  }
  return out;
}

double take_loss_weight(std::map<std::string, double>& terms) {
  auto it = terms.find(kLossWeightTerm);
  if (it == terms.end()) return -1.0;
  const double w = it->second;
  terms.erase(it);
  if (!(w >= 0))
    throw Error(fmt::format("loss term '{}' is {} (expected >= 0)", kLossWeightTerm, w));
  return w;
}

TrainStep::TrainStep(Model& model, const TrainOptions& options)
    : model_(model),
      factory_(options.optimizer_or_default()),
      precision_(options.precision),
      grad_clip_(options.grad_clip) {
  auto module = model.module();
  if (!model.trainable() || !module || module->parameters().empty())
    throw Error(fmt::format("model '{}' has no parameters to train", model.name()));
  // Every parameter, as the optimizer's state in a checkpoint counts them.
  optimizer_ = factory_->build(module->parameters(), options.lr);
  for (const auto& p : module->parameters())
    if (p.requires_grad()) parameters_.push_back(p);
}

TrainStep::~TrainStep() = default;

std::map<std::string, double> TrainStep::forward_backward(const Batch& batch, int64_t epoch,
                                                          int64_t batch_index) {
  optimizer_->zero_grad();
  LossTerms terms;
  {
    PrecisionScope precision(precision_);
    terms = model_.loss(batch);
  }
  auto total = terms.find("total");
  if (total == terms.end())
    throw Error(fmt::format("model '{}': loss has no 'total' term", model_.name()));
  total->second.backward();
  return loss_numbers(terms, epoch, batch_index);
}

void TrainStep::apply() {
  if (grad_clip_ > 0) torch::nn::utils::clip_grad_norm_(model_.module()->parameters(), grad_clip_);
  optimizer_->step();
}

void TrainStep::set_lr(double lr) {
  for (auto& group : optimizer_->param_groups())
    group.options().set_lr(lr);
}

}  // namespace zoo
