#pragma once
// IntentionSums: how often the most probable lateral mode (argmax of
// prediction.mode_prob, M = 3 in slot order L, K, R) is the target's
// maneuver label, with the share of each true class so the accuracy can be
// compared with always answering K. Definitions: eval/metrics/README.md.
#include <array>
#include <cstdint>

#include "zoo/batch.h"
#include "zoo/prediction.h"

namespace zoo::eval {

struct IntentionScores {
  int64_t windows = 0;
  double accuracy = 0;             // NaN without windows
  std::array<double, 3> share{};   // of windows whose label is L, K, R
  std::array<double, 3> recall{};  // per true class; NaN for a class never seen
};

class IntentionSums {
 public:
  void reset();
  // Throws zoo::Error unless prediction.mode_prob is [B, N, 3]. Windows
  // whose target has no observed future frame are skipped.
  void add(const Prediction& prediction, const Batch& batch);
  int64_t windows() const;
  IntentionScores scores() const;

 private:
  std::array<std::array<double, 3>, 3> counts_{};  // [true][predicted]
};

}  // namespace zoo::eval
