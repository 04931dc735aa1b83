// TrainOptions: the [train] table, its optimizer and schedule tables
// built through the registries.
#include <fmt/format.h>

#include "zoo/registry.h"
#include "zoo/trainer.h"

namespace zoo {
namespace {

// `table` (train.optimizer or train.schedule) built by `registry`. The
// [train] keys of the default it replaces (`legacy`: lr_decay, lr_step;
// weight_decay) are refused in the file that gives the table, where they
// would contradict it, and superseded when they come from another (a
// config this one extends: vlstm.toml's lr_decay under a child's cosine).
template <class T>
std::shared_ptr<const T> build_table(const Config& train, const std::string& key,
                                     const Registry<T>& registry, Registries& registries,
                                     const std::vector<std::string>& legacy,
                                     const std::string& legacy_owner) {
  const Config table = train.table(key);
  for (const std::string& k : legacy) {
    if (train.has(k) && train.source_of(k) == train.source_of(key)) {
      train.fail(k, fmt::format("belongs to the default {}; with [{}.{}] give it there ({})", key,
                                train.prefix(), key, legacy_owner));
    }
  }
  return registry.create_named(table, BuildContext{registries, WindowSpec{}});
}

}  // namespace

Schema TrainOptions::schema() {
  const TrainOptions d;
  return Schema()
      .integer("epochs", d.epochs, 1, 100000, "epochs at most (early stopping may end sooner)")
      .positive("lr", d.lr, "learning rate (the schedule's factor multiplies it)")
      .number("lr_decay", d.lr_decay,
              "in (0, 1]: the default step schedule's factor (without [train.schedule])")
      .integer("lr_step", d.lr_step, 1, 100000, "epochs between two decays of the default schedule")
      .number("grad_clip", d.grad_clip, ">= 0: the largest gradient norm (0: no clipping)")
      .non_negative("weight_decay", d.weight_decay,
                    "the default Adam's L2 decay (without [train.optimizer])")
      .integer("patience", d.patience, 0, 100000,
               "early stopping: epochs without an improvement (0: off)")
      .non_negative("min_delta", d.min_delta, "an improvement is a fall of more than this")
      .text("precision", "fp32",
            "\"fp32\", \"bf16\", \"bf16-recurrent\" or \"auto\": the loss forward's products")
      .flag("smoke_test", d.smoke_test,
            "too short a training for results: reports mark the run as a smoke test")
      .table("optimizer", "[train.optimizer]: name = adam, adamw or sgd, and its keys")
      .table("schedule", "[train.schedule]: name = step, cosine, plateau or none, and its keys")
      .integer("batch_size", 64, 1, 1 << 20, "windows per training batch")
      .choice("augment", {"none", "rotate"}, "none",
              "rotate: each training window turned by a random angle about the target at t")
      .integer("max_windows", 0, 0, int64_t{1} << 40,
               "train on this many windows, a seeded draw (0: all)")
      .integer("val_max_windows", 0, 0, int64_t{1} << 40, "validate on this many windows (0: all)");
}

TrainOptions TrainOptions::from_config(const Config& c, Registries* registries) {
  schema().check(c, "[train]");
  const Options in(c, schema());
  TrainOptions o;
  o.epochs = in.integer("epochs");
  o.lr = in.number("lr");
  o.lr_decay = in.number("lr_decay");
  o.lr_step = in.integer("lr_step");
  o.grad_clip = in.number("grad_clip");
  o.weight_decay = in.number("weight_decay");
  o.patience = in.integer("patience");
  o.min_delta = in.number("min_delta");
  o.precision = precision_from_config(c, "precision");
  o.smoke_test = in.flag("smoke_test");
  if (!(o.lr_decay > 0 && o.lr_decay <= 1)) {
    c.fail("lr_decay", fmt::format("expected a number in (0, 1], got {}", o.lr_decay));
  }
  if (!(o.grad_clip >= 0)) {
    c.fail("grad_clip", fmt::format("expected a number >= 0 (0 = off), got {}", o.grad_clip));
  }
  if (c.has("optimizer") || c.has("schedule")) {
    Registries builtin;
    if (!registries) register_builtin_training(builtin);
    Registries& r = registries ? *registries : builtin;
    if (c.has("optimizer"))
      o.optimizer =
          build_table(c, "optimizer", r.optimizers, r, {"weight_decay"}, "as weight_decay");
    if (c.has("schedule"))
      o.schedule = build_table(c, "schedule", r.schedules, r, {"lr_decay", "lr_step"},
                               "the step schedule's decay and every");
  }
  return o;
}

std::shared_ptr<const Optimizer> TrainOptions::optimizer_or_default() const {
  return optimizer ? optimizer : adam_optimizer(weight_decay);
}

std::shared_ptr<const LrSchedule> TrainOptions::schedule_or_default() const {
  return schedule ? schedule : step_schedule(lr_decay, lr_step);
}

}  // namespace zoo
