#pragma once
// SmoothnessSums: how smooth the target's paths are laterally, for
// predicted paths and for the ground truth alike (DESIGN §7; README.md
// "Smoothness"). Over the windows whose target future is observed at every
// frame, each path y_1..y_F (lateral, m) gives
//   - its mean absolute lateral jerk, |y_{f+3} - 3 y_{f+2} + 3 y_{f+1} - y_f| / dt^3
//     averaged over f (m/s^3), then averaged over paths;
//   - whether it zig-zags: its lateral velocity (y_{f+1} - y_f) / dt changes
//     sign more than twice, a change counted when the velocity goes from
//     above +threshold to below -threshold or back (hysteresis, so that a
//     straight path's jitter around 0 counts nothing).
#include <cstdint>

#include <ATen/core/Tensor.h>

namespace zoo::eval {

class SmoothnessSums {
 public:
  // threshold 0.5 m/s: on the US-101 sample's recorded tracks, 0.5 % of 5 s
  // paths zig-zag so (0.1 m/s: 43 %, their measurement noise; 0.25: 10 %).
  explicit SmoothnessSums(double threshold = 0.5) : threshold_(threshold) {}
  void reset() { *this = SmoothnessSums(threshold_); }
  // paths: [P, F] lateral positions (any float dtype, F >= 4 to count jerk).
  void add(const at::Tensor& paths, double dt);

  double threshold() const { return threshold_; }  // m/s
  int64_t paths() const { return paths_; }
  double lateral_jerk() const;  // m/s^3, NaN without paths of 4 frames or more
  double zigzag_share() const;  // fraction of paths, NaN without paths

 private:
  double threshold_;
  int64_t paths_ = 0;
  int64_t jerk_paths_ = 0;  // paths of F >= 4 frames
  double jerk_sum_ = 0, zigzags_ = 0;
};

// Lateral-velocity sign changes of one path (hysteresis at +-threshold).
int sign_changes(const double* y, int64_t frames, double dt, double threshold);

}  // namespace zoo::eval
