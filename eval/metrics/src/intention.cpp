#include "zoo/eval/intention.h"

#include <ATen/ATen.h>

#include "target.h"
#include "zoo/error.h"
#include "zoo/slots.h"

namespace zoo::eval {

void IntentionSums::reset() {
  counts_ = {};
}

void IntentionSums::add(const Prediction& prediction, const Batch& batch) {
  const at::Tensor& p = prediction.mode_prob;
  if (!p.defined() || p.dim() != 3 || p.size(2) != kNumManeuvers)
    throw Error("intention accuracy: needs prediction.mode_prob [B, N, 3] (L, K, R)");
  const int target = static_cast<int>(Slot::kTarget);
  auto scored = batch.future_mask.select(1, target).any(-1);  // [B]
  auto label = batch.maneuver.select(1, target);              // [B]
  auto guess = p.select(1, target).argmax(-1);                // [B]
  std::vector<double> s = detail::to_doubles(scored), l = detail::to_doubles(label),
                      g = detail::to_doubles(guess);
  for (std::size_t b = 0; b < s.size(); ++b) {
    if (s[b] == 0 || l[b] < 0 || l[b] > 2) continue;
    counts_[static_cast<std::size_t>(l[b])][static_cast<std::size_t>(g[b])] += 1;
  }
}

int64_t IntentionSums::windows() const {
  double n = 0;
  for (const auto& row : counts_)
    for (double c : row)
      n += c;
  return static_cast<int64_t>(n);
}

IntentionScores IntentionSums::scores() const {
  IntentionScores s;
  s.windows = windows();
  const double n = static_cast<double>(s.windows);
  double correct = 0;
  for (std::size_t t = 0; t < 3; ++t) {
    double of_class = counts_[t][0] + counts_[t][1] + counts_[t][2];
    correct += counts_[t][t];
    s.share[t] = detail::ratio(of_class, n);
    s.recall[t] = detail::ratio(counts_[t][t], of_class);
  }
  s.accuracy = detail::ratio(correct, n);
  return s;
}

}  // namespace zoo::eval
