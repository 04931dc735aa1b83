#include "zoo/eval/metrics.h"

#include <fmt/format.h>

#include "zoo/config.h"
#include "zoo/registry.h"
#include "zoo/slots.h"

namespace zoo::eval {

RmseMetric::RmseMetric(Protocol protocol, Horizons horizons)
    : horizons_(std::move(horizons)), sums_(protocol) {
  check_horizons(horizons_);
}

void RmseMetric::reset() {
  sums_.reset();
}

void RmseMetric::add(const Prediction& prediction, const Batch& batch) {
  check_horizons_fit(horizons_, batch.future_frames());
  sums_.add(prediction, batch);
}

MetricResult RmseMetric::result() const {
  MetricResult r;
  for (int h : horizons_) {
    r.per_horizon["rmse"][h] = sums_.rmse(h);
    r.per_horizon["rmse_lat"][h] = sums_.rmse_lat(h);
    r.per_horizon["rmse_lon"][h] = sums_.rmse_lon(h);
  }
  r.scalars["windows"] = static_cast<double>(sums_.windows());
  r.scalars["k"] = static_cast<double>(sums_.k());
  return r;
}

DisplacementMetric::DisplacementMetric(Protocol protocol, double miss_threshold)
    : sums_(protocol, miss_threshold) {}

void DisplacementMetric::reset() {
  sums_.reset();
}

void DisplacementMetric::add(const Prediction& prediction, const Batch& batch) {
  sums_.add(prediction, batch);
}

MetricResult DisplacementMetric::result() const {
  MetricResult r;
  r.scalars["ade"] = sums_.ade();
  r.scalars["fde"] = sums_.fde();
  r.scalars["miss_rate"] = sums_.miss_rate();
  r.scalars["windows"] = static_cast<double>(sums_.windows());
  r.scalars["k"] = static_cast<double>(sums_.k());
  return r;
}

NllMetric::NllMetric(Horizons horizons) : horizons_(std::move(horizons)) {
  check_horizons(horizons_);
}

void NllMetric::reset() {
  sums_.reset();
}

void NllMetric::add(const Prediction& prediction, const Batch& batch) {
  check_horizons_fit(horizons_, batch.future_frames());
  sums_.add(prediction, batch);
}

MetricResult NllMetric::result() const {
  MetricResult r;
  for (int h : horizons_)
    r.per_horizon["nll"][h] = sums_.nll(h);
  r.scalars["nll_mean"] = sums_.mean();
  return r;
}

void IntentionMetric::reset() {
  sums_.reset();
}

void IntentionMetric::add(const Prediction& prediction, const Batch& batch) {
  sums_.add(prediction, batch);
}

MetricResult IntentionMetric::result() const {
  const IntentionScores s = sums_.scores();
  MetricResult r;
  r.scalars["intention_accuracy"] = s.accuracy;
  r.scalars["windows"] = static_cast<double>(s.windows);
  for (std::size_t m = 0; m < s.share.size(); ++m) {
    r.scalars["share_" + std::string(kManeuverNames[m])] = s.share[m];
    r.scalars["recall_" + std::string(kManeuverNames[m])] = s.recall[m];
  }
  return r;
}

namespace {

Protocol protocol_from_config(const Config& config) {
  const std::string name = config.get_string("protocol", "point");
  if (auto p = parse_protocol(name)) return *p;
  config.fail("protocol", fmt::format("expected {}, got \"{}\"", protocol_choices(), name));
}

double miss_threshold_from_config(const Config& config) {
  const double t = config.get_double("miss_threshold", 2.0);
  if (!(t > 0)) config.fail("miss_threshold", fmt::format("expected metres > 0, got {}", t));
  return t;
}

}  // namespace

static Schema protocol_keys() {
  return Schema().text("protocol", "point",
                       "\"point\", \"best-of-K\" or \"mean-of-K\": which prediction is scored");
}
static Schema horizon_keys() {
  return Schema().integers("horizons", {10, 20, 30, 40, 50}, 1, 100000,
                           "frames after t, each at most F");
}

void register_builtin_metrics(Registries& registries) {
  registries.metrics.add(
      "rmse",
      [](const Config& c, const BuildContext&) -> std::unique_ptr<Metric> {
        return std::make_unique<RmseMetric>(protocol_from_config(c), horizons_from_config(c));
      },
      "RMSE of the target per horizon (rmse, rmse_lat, rmse_lon), metres",
      protocol_keys().extend(horizon_keys()));
  registries.metrics.add(
      "displacement",
      [](const Config& c, const BuildContext&) -> std::unique_ptr<Metric> {
        return std::make_unique<DisplacementMetric>(protocol_from_config(c),
                                                    miss_threshold_from_config(c));
      },
      "ADE, FDE and miss rate of the target (min over K for best-of-K), metres",
      protocol_keys().number("miss_threshold", 2.0,
                             "> 0: metres beyond which a final point is a miss"));
  registries.metrics.add(
      "nll",
      [](const Config& c, const BuildContext&) -> std::unique_ptr<Metric> {
        return std::make_unique<NllMetric>(horizons_from_config(c));
      },
      "NLL of the target under the Gaussian mixture per horizon, nats", horizon_keys());
  registries.metrics.add(
      "intention",
      [](const Config&, const BuildContext&) -> std::unique_ptr<Metric> {
        return std::make_unique<IntentionMetric>();
      },
      "L/K/R accuracy of the target's most probable mode, with each class's share and recall");
}

}  // namespace zoo::eval
