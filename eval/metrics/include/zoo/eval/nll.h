#pragma once
// NllSums: running sums of the negative log-likelihood (nats) of the target's
// ground truth under prediction.gaussian, per future frame, in double.
// Definitions: eval/metrics/README.md.
#include <cstdint>
#include <vector>

#include "zoo/batch.h"
#include "zoo/prediction.h"

namespace zoo::eval {

class NllSums {
 public:
  void reset();
  // Throws zoo::Error when prediction.gaussian is undefined, a sigma is not
  // > 0, a |rho| is not < 1, or M > 1 comes without mode_prob.
  void add(const Prediction& prediction, const Batch& batch);

  int64_t future_frames() const { return static_cast<int64_t>(count_.size()); }
  int64_t windows_at(int h) const;
  // Mean over windows observing frame h; NaN when none. Throws for h outside 1..F.
  double nll(int h) const;
  // Mean over every observed (window, frame).
  double mean() const;

 private:
  std::vector<double> sum_, count_;  // per future frame
};

}  // namespace zoo::eval
