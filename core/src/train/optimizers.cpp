// The built-in optimizers: torch's Adam, AdamW and SGD, each declared once
// (its Schema) and read through it.
#include <fmt/format.h>
#include <torch/optim.h>

#include "zoo/optimizer.h"
#include "zoo/registry.h"

namespace zoo {

Optimizer::~Optimizer() = default;

namespace {

Schema betas_schema(double weight_decay, const std::string& decay_help) {
  return Schema()
      .positive("beta1", 0.9, "decay of the first-moment average (below 1)")
      .positive("beta2", 0.999, "decay of the second-moment average (below 1)")
      .positive("eps", 1e-8, "added to the root of the second moment")
      .non_negative("weight_decay", weight_decay, decay_help);
}

struct Betas {
  double beta1, beta2, eps, weight_decay;
};

Betas betas_from(const Options& o) {
  for (const char* key : {"beta1", "beta2"}) {
    const double b = o.number(key);
    if (!(b < 1)) o.config().fail(key, fmt::format("expected a number in (0, 1), got {}", b));
  }
  return {o.number("beta1"), o.number("beta2"), o.number("eps"), o.number("weight_decay")};
}

// Adam (TorchOptimizer torch::optim::Adam: weight_decay is L2 added to
// the gradient) or AdamW (torch::optim::AdamW: the decay acts on the
// weights, apart from the gradient; Loshchilov and Hutter).
template <class TorchOptimizer, class TorchOptions>
class AdamFamily : public Optimizer {
 public:
  explicit AdamFamily(Betas b) : b_(b) {}
  std::unique_ptr<torch::optim::Optimizer> build(const std::vector<at::Tensor>& parameters,
                                                 double lr) const override {
    return std::make_unique<TorchOptimizer>(
        parameters,
        TorchOptions(lr).betas({b_.beta1, b_.beta2}).eps(b_.eps).weight_decay(b_.weight_decay));
  }

 private:
  Betas b_;
};
using Adam = AdamFamily<torch::optim::Adam, torch::optim::AdamOptions>;
using AdamW = AdamFamily<torch::optim::AdamW, torch::optim::AdamWOptions>;

Schema sgd_schema() {
  return Schema()
      .non_negative("momentum", 0.0, "heavy-ball momentum (0: plain SGD)")
      .flag("nesterov", false, "Nesterov momentum (needs momentum > 0)")
      .non_negative("weight_decay", 0.0, "L2 added to the gradient");
}

class Sgd : public Optimizer {
 public:
  explicit Sgd(const Options& o)
      : momentum_(o.number("momentum")),
        weight_decay_(o.number("weight_decay")),
        nesterov_(o.flag("nesterov")) {
    if (nesterov_ && !(momentum_ > 0))
      o.config().fail("nesterov", "Nesterov momentum needs momentum > 0");
  }
  std::unique_ptr<torch::optim::Optimizer> build(const std::vector<at::Tensor>& parameters,
                                                 double lr) const override {
    return std::make_unique<torch::optim::SGD>(
        parameters,
        torch::optim::SGDOptions(lr).momentum(momentum_).nesterov(nesterov_).weight_decay(
            weight_decay_));
  }

 private:
  double momentum_, weight_decay_;
  bool nesterov_;
};

}  // namespace

void register_optimizers(Registries& r);

std::shared_ptr<const Optimizer> adam_optimizer(double weight_decay) {
  return std::make_shared<Adam>(Betas{0.9, 0.999, 1e-8, weight_decay});
}

void register_schedules(Registries& r);  // schedules.cpp

void register_builtin_training(Registries& r) {
  register_optimizers(r);
  register_schedules(r);
}

void register_optimizers(Registries& r) {
  const Schema adam = betas_schema(0.0, "L2 added to the gradient");
  r.optimizers.add(
      "adam",
      [adam](const Config& c, const BuildContext&) {
        return std::make_unique<Adam>(betas_from(Options(c, adam)));
      },
      "Adam (Kingma and Ba), torch's", adam);
  const Schema adamw = betas_schema(0.01, "decoupled weight decay (applied to the weights)");
  r.optimizers.add(
      "adamw",
      [adamw](const Config& c, const BuildContext&) {
        return std::make_unique<AdamW>(betas_from(Options(c, adamw)));
      },
      "AdamW (Loshchilov and Hutter), torch's", adamw);
  r.optimizers.add(
      "sgd",
      [](const Config& c, const BuildContext&) {
        return std::make_unique<Sgd>(Options(c, sgd_schema()));
      },
      "stochastic gradient descent with optional momentum", sgd_schema());
}

}  // namespace zoo
