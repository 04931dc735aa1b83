#pragma once
// Evaluation: every metric of DESIGN §7 at once, as used by `zoo eval` and
// `zoo run`. Feed it (prediction, batch) pairs, then read scores() or write
// the metrics.json object with to_json(). Definitions: eval/metrics/README.md.
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <zoo/metric.h>
#include <zoo/slots.h>

#include "zoo/eval/displacement.h"
#include "zoo/eval/horizons.h"
#include "zoo/eval/intention.h"
#include "zoo/eval/nll.h"
#include "zoo/eval/smoothness.h"
#include "zoo/eval/window_errors.h"

namespace zoo::eval {

// How the evaluated model was trained (from its checkpoint): written into
// metrics.json as "training" so a report shows convergence without logs.
struct TrainingSummary {
  int64_t max_epochs = 0;  // [train] epochs
  int64_t epochs = 0;      // epochs run
  int64_t best_epoch = 0;  // 1-based epoch of the evaluated checkpoint (0: not recorded)
  bool stopped_early = false;
  int64_t patience = 0;  // 0 = early stopping off
  double min_delta = 0.0;
  bool smoke_test = false;  // [train] smoke_test: written only when true
  struct Point {
    int64_t epoch;
    double train, val, lr;  // total losses; val NaN without validation
  };
  std::vector<Point> curve;  // one per epoch (empty: not recorded)
};

struct EvaluationInfo {
  std::string model;
  std::string dataset;
  std::string split = "test";
  std::map<std::string, std::string> model_notes;  // Model::notes()
  std::optional<TrainingSummary> training;         // trained models
  // The results of the metrics named in [eval] metrics beyond the built-in
  // ones (plugins' metrics), by name: metrics.json "metrics".
  std::map<std::string, MetricResult> metrics;
  // The precision of the model's products ("fp32", "bf16"; [eval]
  // precision): metrics.json "precision" when set.
  std::string precision;
};

// The numbers of one protocol; NaN where nothing was observed.
struct ProtocolScores {
  Protocol protocol = Protocol::kPoint;
  int64_t k = 1;                                   // candidates per window (1 for point)
  int64_t windows = 0;                             // windows with an observed future frame
  std::map<int, double> rmse, rmse_lat, rmse_lon;  // horizon frame -> metres
  double ade = 0, fde = 0, miss_rate = 0;          // (min)ADE, (min)FDE, fraction
  std::optional<double> brier_fde;                 // best-of-K over modes with probabilities
};

struct NllScores {
  std::map<int, double> per_horizon;  // horizon frame -> nats
  double mean = 0;                    // over every observed frame
};

// The scores of the windows whose target has one maneuver label (L, K or
// R over its future): the breakdown of DESIGN §7.
struct ManeuverScores {
  ProtocolScores point;
  std::optional<ProtocolScores> best_of_k, mean_of_k;  // when samples or modes were given
};

// Lateral smoothness (smoothness.h) over the windows whose target future
// is observed at every frame: of the ground truth, the point prediction and
// every candidate (samples or modes).
struct SmoothnessScores {
  struct Paths {
    int64_t paths = 0;
    double lateral_jerk = 0, zigzag_share = 0;
  };
  double threshold = 0.5;  // m/s of the sign-change hysteresis
  Paths ground_truth, point;
  std::optional<Paths> candidates;
};

struct EvaluationScores {
  int64_t windows = 0;  // windows scored (point protocol)
  double miss_threshold = 2.0;
  Conventions conventions;  // of best_of_k's minADE and minFDE
  ProtocolScores point;
  std::optional<ProtocolScores> best_of_k;   // when samples or modes were given
  std::optional<ProtocolScores> mean_of_k;   // same
  std::optional<NllScores> nll;              // when gaussian was given
  std::optional<IntentionScores> intention;  // when mode_prob has M = 3 (L, K, R)
  // By the target's label (index = Maneuver): empty for a label without windows.
  std::array<std::optional<ManeuverScores>, kNumManeuvers> by_maneuver;
  SmoothnessScores smoothness;
};

class Evaluation {
 public:
  explicit Evaluation(Horizons horizons = default_horizons(), double miss_threshold = 2.0,
                      Conventions conventions = {});

  void reset();
  // Throws zoo::Error for a prediction that does not fit the batch, a
  // horizon beyond F, or invalid Gaussian parameters.
  void add(const Prediction& prediction, const Batch& batch);

  const Horizons& horizons() const { return horizons_; }
  EvaluationScores scores() const;
  // Each window's squared errors, in the order the windows were added.
  const WindowErrors& window_errors() const { return errors_; }
  // One JSON object: model, dataset, split, windows, protocol ("point"),
  // miss_threshold, rmse/rmse_lat/rmse_lon {"h": m}, ade, fde, miss_rate,
  // best_of_k / mean_of_k {k, rmse, rmse_lat, rmse_lon, ade, fde, miss_rate,
  // brier_fde where the candidates are modes with probabilities} when
  // present, best_of {"per-agent" | "scene"} and min_ade_at {"own" |
  // "min-fde"} with best_of_k, nll {"h": nats, "mean": nats} when present, intention
  // {windows, accuracy, share {L, K, R}, recall {L, K, R}} when present,
  // by_maneuver {"L" | "K" | "R": {windows, rmse, ..., miss_rate, best_of_k,
  // mean_of_k}} for each label with windows, training {max_epochs, epochs,
  // best_epoch, stopped_early, patience, min_delta, curve [{epoch, train,
  // val, lr}]} when info has it, smoothness {threshold, ground_truth,
  // point, candidates: {paths, lateral_jerk, zigzag_share}}, metrics {NAME:
  // {scalars {k: v}, per_horizon {k: {"h": v}}}} when info has any.
  std::string to_json(const EvaluationInfo& info) const;

 private:
  void add_smoothness(const Prediction& prediction, const Batch& batch);
  // The point, best-of-K and mean-of-K sums of one set of windows.
  struct Sums {
    DisplacementSums point, best, mean;
    Sums(double miss_threshold, Conventions conventions);
    void add(const Prediction& prediction, const Batch& batch);
  };
  Horizons horizons_;
  Conventions conventions_;
  DisplacementSums point_, best_, mean_;
  std::vector<Sums> by_maneuver_;  // kNumManeuvers, by the target's label
  NllSums nll_;
  IntentionSums intention_;
  WindowErrors errors_;
  SmoothnessSums smooth_truth_, smooth_point_, smooth_candidates_;
};

// The scores of one protocol at `horizons`.
ProtocolScores protocol_scores(const DisplacementSums& sums, const Horizons& horizons);

}  // namespace zoo::eval
