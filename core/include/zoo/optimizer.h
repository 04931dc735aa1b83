#pragma once
// Optimizers and learning-rate schedules: two registry kinds
// (Registries::optimizers and Registries::schedules) that the trainer
// builds from [train.optimizer] and [train.schedule] (core/src/train/README.md).
// Built in: "adam", "adamw", "sgd"; "step", "cosine", "plateau", "none",
// each schedule with a linear warm-up. A plugin registers its own as it
// registers a model, with a declared Schema.
//
//   [train.optimizer]
//   name = "adamw"
//   weight_decay = 0.01
//   [train.schedule]
//   name = "cosine"
//   warmup_epochs = 1
//
// Without the tables the trainer keeps its long-standing behaviour: Adam
// with [train] weight_decay, the rate times [train] lr_decay every lr_step
// epochs.
#include <cstdint>
#include <memory>
#include <vector>

#include "zoo/component.h"
#include "zoo/schema.h"

namespace torch::optim {
class Optimizer;
}

namespace zoo {

struct Registries;

class Optimizer : public Component {
 public:
  ~Optimizer() override;
  // A torch optimizer over `parameters` at learning rate `lr`; the trainer
  // sets each step's rate through the groups' OptimizerOptions::set_lr.
  virtual std::unique_ptr<torch::optim::Optimizer> build(const std::vector<at::Tensor>& parameters,
                                                         double lr) const = 0;
};

class LrSchedule : public Component {
 public:
  ~LrSchedule() override;
  // The factor on [train] lr at `progress` epochs into a run of `epochs`
  // (batch b of B in epoch e: e + b / B). `scores` are the completed
  // epochs' scores (the validation total; the training total without a
  // validation split) of the model's last objective, oldest first. A
  // function of its arguments only: a resumed run recomputes the rate from
  // its checkpoint's learning curve, so nothing else is saved.
  virtual double factor(double progress, int64_t epochs,
                        const std::vector<double>& scores) const = 0;
};

// A linear warm-up from `start` times the rate to the full rate over the
// first `epochs` epochs (0: none). Every built-in schedule multiplies its
// factor by it; a plugin's schedule can do the same.
struct Warmup {
  double epochs = 0.0;
  double start = 0.001;
  double operator()(double progress) const;
  // The keys warmup_epochs and warmup_start, for a schedule's Schema::extend.
  static Schema schema();
  static Warmup from(const Options& options);
};

// Long-standing defaults, used where [train.optimizer] / [train.schedule]
// are absent: Adam (torch's betas and eps) with L2 weight decay, and the
// step schedule (`decay` every `every` epochs).
std::shared_ptr<const Optimizer> adam_optimizer(double weight_decay);
std::shared_ptr<const LrSchedule> step_schedule(double decay, int64_t every);

// Registers "adam", "adamw", "sgd" and "step", "cosine", "plateau", "none".
void register_builtin_training(Registries& registries);

}  // namespace zoo
