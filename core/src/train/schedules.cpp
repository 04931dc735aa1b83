// The built-in learning-rate schedules: factors on [train] lr as functions
// of the progress through the run (and, for plateau, the epochs' scores),
// each times a linear warm-up.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "zoo/optimizer.h"
#include "zoo/registry.h"

namespace zoo {

LrSchedule::~LrSchedule() = default;

double Warmup::operator()(double progress) const {
  if (!(epochs > 0) || progress >= epochs) return 1.0;
  return start + (1.0 - start) * progress / epochs;
}

Schema Warmup::schema() {
  return Schema()
      .non_negative("warmup_epochs", 0.0,
                    "epochs of linear warm-up (fractions allowed: 0.5 is half an epoch)")
      .positive("warmup_start", 0.001, "the factor on the rate at the warm-up's first step");
}

Warmup Warmup::from(const Options& o) {
  Warmup w{o.number("warmup_epochs"), o.number("warmup_start")};
  if (!(w.start <= 1))
    o.config().fail("warmup_start", fmt::format("expected a number in (0, 1], got {}", w.start));
  return w;
}

namespace {

void check_at_most_one(const Options& o, const char* key) {
  const double v = o.number(key);
  if (v > 1) o.config().fail(key, fmt::format("expected a number at most 1, got {}", v));
}

// The rate times `decay` every `every` epochs (the trainer's long-standing
// schedule: [train] lr_decay and lr_step).
class StepSchedule : public LrSchedule {
 public:
  StepSchedule(double decay, int64_t every, Warmup warmup)
      : decay_(decay), every_(every), warmup_(warmup) {}
  double factor(double progress, int64_t, const std::vector<double>&) const override {
    const auto epoch = static_cast<int64_t>(std::floor(progress));
    return warmup_(progress) * std::pow(decay_, static_cast<double>(epoch / every_));
  }

 private:
  double decay_;
  int64_t every_;
  Warmup warmup_;
};

// Half a cosine from 1 to min_factor over the epochs after the warm-up
// (Loshchilov and Hutter's SGDR without restarts), step by step.
class CosineSchedule : public LrSchedule {
 public:
  CosineSchedule(double min_factor, Warmup warmup) : min_(min_factor), warmup_(warmup) {}
  double factor(double progress, int64_t epochs, const std::vector<double>&) const override {
    const double span = std::max(1e-9, static_cast<double>(epochs) - warmup_.epochs);
    const double t = std::clamp((progress - warmup_.epochs) / span, 0.0, 1.0);
    const double pi = std::acos(-1.0);
    return warmup_(progress) * (min_ + (1.0 - min_) * 0.5 * (1.0 + std::cos(pi * t)));
  }

 private:
  double min_;
  Warmup warmup_;
};

// The rate times `decay` each time `patience` epochs in a row have not
// improved the best score by more than `threshold` of it (torch's
// ReduceLROnPlateau in "min" / "rel" mode, without cool-down), never below
// min_factor.
class PlateauSchedule : public LrSchedule {
 public:
  PlateauSchedule(double decay, int64_t patience, double threshold, double min_factor,
                  Warmup warmup)
      : decay_(decay),
        patience_(patience),
        threshold_(threshold),
        min_(min_factor),
        warmup_(warmup) {}
  double factor(double progress, int64_t, const std::vector<double>& scores) const override {
    double best = std::numeric_limits<double>::infinity(), f = 1.0;
    int64_t bad = 0;
    for (double s : scores) {
      if (s < best * (1.0 - threshold_)) {
        best = s, bad = 0;
      } else if (++bad > patience_) {
        f = std::max(min_, f * decay_), bad = 0;
      }
    }
    return warmup_(progress) * f;
  }

 private:
  double decay_;
  int64_t patience_;
  double threshold_, min_;
  Warmup warmup_;
};

class ConstantSchedule : public LrSchedule {
 public:
  explicit ConstantSchedule(Warmup warmup) : warmup_(warmup) {}
  double factor(double progress, int64_t, const std::vector<double>&) const override {
    return warmup_(progress);
  }

 private:
  Warmup warmup_;
};

Schema step_keys() {
  return Schema()
      .positive("decay", 0.6, "the factor applied every `every` epochs (at most 1)")
      .integer("every", 1, 1, 100000, "epochs between two decays")
      .extend(Warmup::schema());
}
Schema cosine_keys() {
  return Schema()
      .non_negative("min_factor", 0.0, "the factor at the last epoch (at most 1)")
      .extend(Warmup::schema());
}
Schema plateau_keys() {
  return Schema()
      .positive("decay", 0.5, "the factor applied at each plateau (at most 1)")
      .integer("patience", 2, 0, 100000, "epochs without improvement before a decay")
      .non_negative("threshold", 1e-4, "an improvement is a fall of more than this fraction")
      .non_negative("min_factor", 0.0, "the factor never falls below this")
      .extend(Warmup::schema());
}

}  // namespace

std::shared_ptr<const LrSchedule> step_schedule(double decay, int64_t every) {
  return std::make_shared<StepSchedule>(decay, every, Warmup{});
}

void register_schedules(Registries& r) {
  r.schedules.add(
      "step",
      [](const Config& c, const BuildContext&) {
        Options o(c, step_keys());
        check_at_most_one(o, "decay");
        return std::make_unique<StepSchedule>(o.number("decay"), o.integer("every"),
                                              Warmup::from(o));
      },
      "the rate times `decay` every `every` epochs", step_keys());
  r.schedules.add(
      "cosine",
      [](const Config& c, const BuildContext&) {
        Options o(c, cosine_keys());
        check_at_most_one(o, "min_factor");
        return std::make_unique<CosineSchedule>(o.number("min_factor"), Warmup::from(o));
      },
      "half a cosine from the rate to min_factor times it over the run", cosine_keys());
  r.schedules.add(
      "plateau",
      [](const Config& c, const BuildContext&) {
        Options o(c, plateau_keys());
        check_at_most_one(o, "decay"), check_at_most_one(o, "min_factor");
        return std::make_unique<PlateauSchedule>(o.number("decay"), o.integer("patience"),
                                                 o.number("threshold"), o.number("min_factor"),
                                                 Warmup::from(o));
      },
      "the rate times `decay` when the score stops falling", plateau_keys());
  r.schedules.add(
      "none",
      [](const Config& c, const BuildContext&) {
        return std::make_unique<ConstantSchedule>(Warmup::from(Options(c, Warmup::schema())));
      },
      "a constant rate (after the warm-up)", Warmup::schema());
}

}  // namespace zoo
