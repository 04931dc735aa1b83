#include <zoo/datasets/synthetic/lane_change.h>

#include <algorithm>

namespace zoo::data::synthetic {

double lane_change_fraction(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
}

double lane_change_rate(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return 30.0 * t * t * (1.0 - t) * (1.0 - t);
}

}  // namespace zoo::data::synthetic
