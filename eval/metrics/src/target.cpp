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
