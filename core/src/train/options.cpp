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

TrainOptions TrainOptions::from_config(const Config& c, Registries* registries) {
  TrainOptions o;
  o.epochs = c.get_int_at_least("epochs", 1, o.epochs);
  o.lr = c.get_positive("lr", o.lr);
  o.lr_decay = c.get_double("lr_decay", o.lr_decay);
  o.lr_step = c.get_int_at_least("lr_step", 1, o.lr_step);
  o.grad_clip = c.get_double("grad_clip", o.grad_clip);
  o.weight_decay = c.get_non_negative("weight_decay", o.weight_decay);
  o.patience = c.get_int_at_least("patience", 0, o.patience);
  o.min_delta = c.get_non_negative("min_delta", o.min_delta);
  o.precision = precision_from_config(c, "precision");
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
