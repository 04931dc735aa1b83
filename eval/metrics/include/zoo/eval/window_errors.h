#pragma once
// WindowErrors: each scored window's squared displacement error of the
// target at every horizon, per protocol, kept so that two runs scored on
// the same windows can be compared window by window (a paired bootstrap of
// their RMSE difference, eval/report/bootstrap.h) without re-running models.
// RMSE(h) of a protocol is the root of the mean of its column h over the
// windows where it is not NaN: the same number DisplacementSums gives. Each
// window's ADE and FDE (best-of-K: the target's own best candidate, the
// per-agent minimum, with the min_ade_at convention) are kept too: their
// means are metrics.json's ade / fde under the per-agent convention.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "zoo/batch.h"
#include "zoo/eval/horizons.h"
#include "zoo/eval/protocol.h"
#include "zoo/prediction.h"

namespace zoo::eval {

class WindowErrors {
 public:
  explicit WindowErrors(Horizons horizons = default_horizons(), Conventions conventions = {});

  void reset();
  // Appends a row per window of `batch` to the point protocol, and to
  // best-of-K and mean-of-K when the prediction has samples or modes.
  void add(const Prediction& prediction, const Batch& batch);

  const Horizons& horizons() const { return horizons_; }
  int64_t windows() const { return windows_; }
  // Per protocol: windows x horizons values, row-major; NaN where the
  // window does not observe the horizon's frame. Protocols without
  // candidates are absent.
  const std::map<Protocol, std::vector<double>>& squared() const { return squared_; }
  // Per protocol, one ADE and one FDE per window (m); NaN where the window
  // observes no future frame (ADE) or not the last one (FDE).
  const std::map<Protocol, std::vector<double>>& ade() const { return ade_; }
  const std::map<Protocol, std::vector<double>>& fde() const { return fde_; }

  // The CSV written beside metrics.json: a comment line, the header
  // "window,protocol,<h>,...,ade,fde", then one row per window and protocol with
  // `ids[i]` naming window i (its index in the dataset's window set);
  // empty cells for NaN. Throws zoo::Error when ids.size() != windows().
  std::string to_csv(const std::vector<int64_t>& ids) const;

 private:
  Horizons horizons_;
  Conventions conventions_;
  int64_t windows_ = 0;
  std::map<Protocol, std::vector<double>> squared_, ade_, fde_;
};

}  // namespace zoo::eval
