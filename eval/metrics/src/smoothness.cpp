#include "zoo/eval/smoothness.h"

#include <ATen/ATen.h>

#include <cmath>

#include "target.h"

namespace zoo::eval {

int sign_changes(const double* y, int64_t frames, double dt, double threshold) {
  int changes = 0, side = 0;  // side: -1 / +1 after the velocity last passed -+threshold
  for (int64_t f = 0; f + 1 < frames; ++f) {
    const double v = (y[f + 1] - y[f]) / dt;
    const int now = v > threshold ? 1 : v < -threshold ? -1 : 0;
    if (now == 0) continue;
    if (side != 0 && now != side) ++changes;
    side = now;
  }
  return changes;
}

void SmoothnessSums::add(const at::Tensor& paths, double dt) {
  const int64_t P = paths.size(0), F = paths.size(1);
  if (P == 0) return;
  const at::Tensor y = paths.detach().to(at::kCPU, at::kDouble).contiguous();  // [P, F]
  if (F >= 4) {
    const at::Tensor jerk = at::diff(y, 3, 1).abs().mean(1) / (dt * dt * dt);  // [P]
    jerk_sum_ += jerk.sum().item<double>();
    jerk_paths_ += P;
  }
  const double* d = y.data_ptr<double>();
  for (int64_t p = 0; p < P; ++p)
    zigzags_ += sign_changes(d + p * F, F, dt, threshold_) > 2 ? 1 : 0;
  paths_ += P;
}

double SmoothnessSums::lateral_jerk() const {
  return detail::ratio(jerk_sum_, static_cast<double>(jerk_paths_));
}
double SmoothnessSums::zigzag_share() const {
  return detail::ratio(zigzags_, static_cast<double>(paths_));
}

}  // namespace zoo::eval
