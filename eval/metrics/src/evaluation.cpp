#include "zoo/eval/evaluation.h"

#include <ATen/ATen.h>

#include "zoo/json.h"
#include "zoo/select.h"
#include "zoo/slots.h"

namespace zoo::eval {

ProtocolScores protocol_scores(const DisplacementSums& sums, const Horizons& horizons) {
  ProtocolScores s;
  s.protocol = sums.protocol();
  s.k = sums.k();
  s.windows = sums.windows();
  for (int h : horizons) {
    s.rmse[h] = sums.rmse(h);
    s.rmse_lat[h] = sums.rmse_lat(h);
    s.rmse_lon[h] = sums.rmse_lon(h);
  }
  s.ade = sums.ade();
  s.fde = sums.fde();
  s.miss_rate = sums.miss_rate();
  s.brier_fde = sums.brier_fde();
  return s;
}

Evaluation::Sums::Sums(double miss_threshold, Conventions conventions)
    : point(Protocol::kPoint, miss_threshold),
      best(Protocol::kBestOfK, miss_threshold, conventions),
      mean(Protocol::kMeanOfK, miss_threshold) {}

void Evaluation::Sums::add(const Prediction& prediction, const Batch& batch) {
  point.add(prediction, batch);
  if (candidate_count(prediction) > 0) {
    best.add(prediction, batch);
    mean.add(prediction, batch);
  }
}

Evaluation::Evaluation(Horizons horizons, double miss_threshold, Conventions conventions)
    : horizons_(std::move(horizons)),
      conventions_(conventions),
      point_(Protocol::kPoint, miss_threshold),
      best_(Protocol::kBestOfK, miss_threshold, conventions),
      mean_(Protocol::kMeanOfK, miss_threshold),
      by_maneuver_(kNumManeuvers, Sums(miss_threshold, conventions)),
      errors_(horizons_, conventions) {
  check_horizons(horizons_);
}

void Evaluation::reset() {
  point_.reset(), best_.reset(), mean_.reset(), nll_.reset(), intention_.reset();
  errors_.reset(), smooth_truth_.reset(), smooth_point_.reset(), smooth_candidates_.reset();
  for (Sums& s : by_maneuver_)
    s.point.reset(), s.best.reset(), s.mean.reset();
}

void Evaluation::add_smoothness(const Prediction& prediction, const Batch& batch) {
  const int s = static_cast<int>(Slot::kTarget);
  const at::Tensor rows = batch.future_mask.select(1, s).all(1).nonzero().squeeze(-1);  // [R]
  if (rows.numel() == 0) return;
  const int64_t F = batch.future_frames();
  auto lateral = [&](const at::Tensor& t) {  // [B, N, ..., F, 2] -> [R * ..., F]
    return t.index_select(0, rows).select(1, s).select(-1, 1).reshape({-1, F});
  };
  smooth_truth_.add(lateral(batch.future), batch.dt);
  smooth_point_.add(lateral(prediction.point), batch.dt);
  const at::Tensor& candidates =
      prediction.samples.defined() ? prediction.samples : prediction.modes;
  if (candidates.defined()) smooth_candidates_.add(lateral(candidates), batch.dt);
}

void Evaluation::add(const Prediction& prediction, const Batch& batch) {
  check_horizons_fit(horizons_, batch.future_frames());
  point_.add(prediction, batch);
  if (candidate_count(prediction) > 0) {
    best_.add(prediction, batch);
    mean_.add(prediction, batch);
  }
  errors_.add(prediction, batch);
  add_smoothness(prediction, batch);
  if (prediction.gaussian.defined()) nll_.add(prediction, batch);
  if (prediction.mode_prob.defined() && prediction.mode_prob.size(2) == kNumManeuvers)
    intention_.add(prediction, batch);
  const at::Tensor label = batch.maneuver.select(1, 0);  // [B] the target's
  for (int m = 0; m < kNumManeuvers; ++m) {
    const at::Tensor rows = (label == m).nonzero().squeeze(-1);  // [R]
    if (rows.numel() > 0)
      by_maneuver_[static_cast<std::size_t>(m)].add(select_windows(prediction, rows),
                                                    select_windows(batch, rows));
  }
}

EvaluationScores Evaluation::scores() const {
  EvaluationScores s;
  s.windows = point_.windows();
  s.miss_threshold = point_.miss_threshold();
  s.conventions = conventions_;
  s.point = protocol_scores(point_, horizons_);
  if (best_.k() > 0) {
    s.best_of_k = protocol_scores(best_, horizons_);
    s.mean_of_k = protocol_scores(mean_, horizons_);
  }
  if (nll_.future_frames() > 0) {
    NllScores n;
    for (int h : horizons_)
      n.per_horizon[h] = nll_.nll(h);
    n.mean = nll_.mean();
    s.nll = n;
  }
  if (intention_.windows() > 0) s.intention = intention_.scores();
  for (std::size_t m = 0; m < by_maneuver_.size(); ++m) {
    const Sums& sums = by_maneuver_[m];
    if (sums.point.windows() == 0) continue;
    ManeuverScores ms{protocol_scores(sums.point, horizons_), std::nullopt, std::nullopt};
    if (sums.best.k() > 0) {
      ms.best_of_k = protocol_scores(sums.best, horizons_);
      ms.mean_of_k = protocol_scores(sums.mean, horizons_);
    }
    s.by_maneuver[m] = ms;
  }
  auto paths = [](const SmoothnessSums& sums) {
    return SmoothnessScores::Paths{sums.paths(), sums.lateral_jerk(), sums.zigzag_share()};
  };
  s.smoothness.threshold = smooth_truth_.threshold();
  s.smoothness.ground_truth = paths(smooth_truth_);
  s.smoothness.point = paths(smooth_point_);
  if (smooth_candidates_.paths() > 0) s.smoothness.candidates = paths(smooth_candidates_);
  return s;
}

namespace {

void write_horizons(JsonWriter& w, const char* key, const std::map<int, double>& values) {
  w.key(key).begin_object();
  for (const auto& [h, v] : values)
    w.key(std::to_string(h)).value(v);
  w.end_object();
}

// rmse, rmse_lat, rmse_lon, ade, fde, miss_rate of one protocol.
void write_errors(JsonWriter& w, const ProtocolScores& s) {
  write_horizons(w, "rmse", s.rmse);
  write_horizons(w, "rmse_lat", s.rmse_lat);
  write_horizons(w, "rmse_lon", s.rmse_lon);
  w.key("ade").value(s.ade);
  w.key("fde").value(s.fde);
  w.key("miss_rate").value(s.miss_rate);
  if (s.brier_fde) w.key("brier_fde").value(*s.brier_fde);
}

void write_candidates(JsonWriter& w, const char* key, const std::optional<ProtocolScores>& s) {
  if (!s) return;
  w.key(key).begin_object();
  w.key("k").value(s->k);
  write_errors(w, *s);
  w.end_object();
}

void write_smoothness(JsonWriter& w, const SmoothnessScores& s) {
  w.key("smoothness").begin_object().key("threshold").value(s.threshold);
  auto paths = [&w](const char* key, const SmoothnessScores::Paths& p) {
    w.key(key).begin_object().key("paths").value(p.paths);
    w.key("lateral_jerk").value(p.lateral_jerk).key("zigzag_share").value(p.zigzag_share);
    w.end_object();
  };
  paths("ground_truth", s.ground_truth);
  paths("point", s.point);
  if (s.candidates) paths("candidates", *s.candidates);
  w.end_object();
}

// Each plugin metric's MetricResult under "metrics".
void write_metric_results(JsonWriter& w, const std::map<std::string, MetricResult>& results) {
  w.key("metrics").begin_object();
  for (const auto& [name, r] : results) {
    w.key(name).begin_object().key("scalars").begin_object();
    for (const auto& [k, v] : r.scalars)
      w.key(k).value(v);
    w.end_object().key("per_horizon").begin_object();
    for (const auto& [k, values] : r.per_horizon) {
      w.key(k).begin_object();
      for (const auto& [h, v] : values)
        w.key(std::to_string(h)).value(v);
      w.end_object();
    }
    w.end_object().end_object();
  }
  w.end_object();
}

void write_training(JsonWriter& w, const TrainingSummary& t) {
  w.key("training").begin_object();
  w.key("max_epochs").value(t.max_epochs).key("epochs").value(t.epochs);
  w.key("best_epoch").value(t.best_epoch).key("stopped_early").value(t.stopped_early);
  w.key("patience").value(t.patience).key("min_delta").value(t.min_delta);
  if (t.smoke_test) w.key("smoke_test").value(true);
  w.key("curve").begin_array();
  for (const TrainingSummary::Point& p : t.curve) {
    w.begin_object().key("epoch").value(p.epoch).key("train").value(p.train);
    w.key("val").value(p.val).key("lr").value(p.lr).end_object();
  }
  w.end_array().end_object();
}

}  // namespace

std::string Evaluation::to_json(const EvaluationInfo& info) const {
  const EvaluationScores s = scores();
  JsonWriter w;
  w.begin_object();
  w.key("model").value(info.model);
  w.key("dataset").value(info.dataset);
  w.key("split").value(info.split);
  if (!info.precision.empty()) w.key("precision").value(info.precision);
  if (!info.model_notes.empty()) {
    w.key("model_notes").begin_object();
    for (const auto& [k, v] : info.model_notes)
      w.key(k).value(v);
    w.end_object();
  }
  w.key("windows").value(s.windows);
  w.key("protocol").value(protocol_name(Protocol::kPoint));
  w.key("miss_threshold").value(s.miss_threshold);
  write_errors(w, s.point);
  write_candidates(w, "best_of_k", s.best_of_k);
  if (s.best_of_k) {
    w.key("best_of").value(std::string(best_of_name(s.conventions.best_of)));
    w.key("min_ade_at").value(std::string(min_ade_at_name(s.conventions.min_ade_at)));
  }
  write_candidates(w, "mean_of_k", s.mean_of_k);
  if (s.nll) {
    w.key("nll").begin_object();
    for (const auto& [h, v] : s.nll->per_horizon)
      w.key(std::to_string(h)).value(v);
    w.key("mean").value(s.nll->mean);
    w.end_object();
  }
  if (s.intention) {
    auto per_class = [&](const char* key, const std::array<double, 3>& v) {
      w.key(key).begin_object();
      for (std::size_t m = 0; m < v.size(); ++m)
        w.key(std::string(kManeuverNames[m])).value(v[m]);
      w.end_object();
    };
    w.key("intention").begin_object();
    w.key("windows").value(s.intention->windows).key("accuracy").value(s.intention->accuracy);
    per_class("share", s.intention->share);
    per_class("recall", s.intention->recall);
    w.end_object();
  }
  w.key("by_maneuver").begin_object();
  for (std::size_t m = 0; m < s.by_maneuver.size(); ++m) {
    if (!s.by_maneuver[m]) continue;
    const ManeuverScores& ms = *s.by_maneuver[m];
    w.key(std::string(kManeuverNames[m])).begin_object();
    w.key("windows").value(ms.point.windows);
    write_errors(w, ms.point);
    write_candidates(w, "best_of_k", ms.best_of_k);
    write_candidates(w, "mean_of_k", ms.mean_of_k);
    w.end_object();
  }
  w.end_object();
  write_smoothness(w, s.smoothness);
  if (info.training) write_training(w, *info.training);
  if (!info.metrics.empty()) write_metric_results(w, info.metrics);
  w.end_object();
  return w.str();
}

}  // namespace zoo::eval
