#pragma once
// The built-in Metric components (DESIGN §3, §7), all over the target agent
// in metres, registered in registries.metrics by register_builtin_metrics:
//
//   "rmse"          per_horizon rmse, rmse_lat, rmse_lon; scalars windows, k
//                   keys: protocol = "point" | "best-of-K" | "mean-of-K",
//                         horizons = [10, 20, 30, 40, 50]
//   "displacement"  scalars ade, fde, miss_rate, windows, k (min over K for best-of-K)
//                   keys: protocol, miss_threshold = 2.0 (metres, > 0)
//   "nll"           per_horizon nll; scalars nll_mean (nats)
//                   keys: horizons
//   "intention"     scalars intention_accuracy, windows, share_L/K/R, recall_L/K/R
//                   (argmax of mode_prob against the maneuver label); no keys
#include "zoo/eval/displacement.h"
#include "zoo/eval/horizons.h"
#include "zoo/eval/intention.h"
#include "zoo/eval/nll.h"
#include "zoo/metric.h"

namespace zoo {
struct Registries;
}

namespace zoo::eval {

class RmseMetric : public Metric {
 public:
  explicit RmseMetric(Protocol protocol, Horizons horizons = default_horizons());
  void reset() override;
  void add(const Prediction& prediction, const Batch& batch) override;
  MetricResult result() const override;

 private:
  Horizons horizons_;
  DisplacementSums sums_;
};

class DisplacementMetric : public Metric {
 public:
  explicit DisplacementMetric(Protocol protocol, double miss_threshold = 2.0);
  void reset() override;
  void add(const Prediction& prediction, const Batch& batch) override;
  MetricResult result() const override;

 private:
  DisplacementSums sums_;
};

class NllMetric : public Metric {
 public:
  explicit NllMetric(Horizons horizons = default_horizons());
  void reset() override;
  void add(const Prediction& prediction, const Batch& batch) override;
  MetricResult result() const override;

 private:
  Horizons horizons_;
  NllSums sums_;
};

class IntentionMetric : public Metric {
 public:
  void reset() override;
  void add(const Prediction& prediction, const Batch& batch) override;
  MetricResult result() const override;

 private:
  IntentionSums sums_;
};

// Adds "rmse", "displacement", "nll" and "intention" to registries.metrics.
void register_builtin_metrics(Registries& registries);

}  // namespace zoo::eval
