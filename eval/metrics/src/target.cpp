#include "target.h"

#include <ATen/ATen.h>
#include <fmt/format.h>

#include <limits>

#include "zoo/error.h"
#include "zoo/slots.h"

namespace zoo::eval::detail {

Target target_of(const Batch& batch) {
  return {target_slot(batch.future), batch.future_mask.select(1, static_cast<int>(Slot::kTarget))};
}

at::Tensor target_slot(const at::Tensor& t) {
  return t.select(1, static_cast<int>(Slot::kTarget)).to(at::kDouble);
}

at::Tensor scored_futures(const Prediction& prediction, Protocol protocol) {
  if (protocol == Protocol::kPoint) return target_slot(prediction.point).unsqueeze(1);
  const at::Tensor& candidates =
      prediction.samples.defined() ? prediction.samples : prediction.modes;
  if (!candidates.defined()) {
    throw Error(
        fmt::format("prediction: the {} protocol needs prediction.samples or "
                    "prediction.modes, and both are undefined",
                    protocol_name(protocol)));
  }
  at::Tensor c = target_slot(candidates);  // [B, K, F, 2]
  return protocol == Protocol::kMeanOfK ? c.mean(1, /*keepdim=*/true) : c;
}

at::Tensor closest_squared_error(const Prediction& prediction, const Batch& batch,
                                 Protocol protocol) {
  const at::Tensor cand = scored_futures(prediction, protocol);  // [B, K', F, 2]
  const at::Tensor d2 = (cand - target_of(batch).future.unsqueeze(1)).square().sum(-1);
  return std::get<0>(d2.min(1));  // [B, F]
}

std::vector<double> to_doubles(const at::Tensor& t) {
  at::Tensor c = t.detach().to(at::kCPU, at::kDouble).contiguous().reshape({-1});
  const double* p = c.data_ptr<double>();
  return std::vector<double>(p, p + c.numel());
}

void fit_frames(std::initializer_list<std::vector<double>*> sums, int64_t future_frames) {
  const auto F = static_cast<std::size_t>(future_frames);
  for (std::vector<double>* s : sums) {
    if (s->empty()) {
      s->assign(F, 0.0);
    } else if (s->size() != F) {
      throw Error(fmt::format("batch.future: F = {} future frames, but earlier batches had F = {}",
                              F, s->size()));
    }
  }
}

void accumulate(std::vector<double>& sums, const std::vector<double>& values, std::size_t offset) {
  for (std::size_t i = 0; i < sums.size(); ++i)
    sums[i] += values[offset + i];
}

double ratio(double num, double den) {
  return den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace zoo::eval::detail
