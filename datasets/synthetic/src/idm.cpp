#include <zoo/datasets/synthetic/idm.h>

#include <algorithm>
#include <cmath>

namespace zoo::data::synthetic {

double idm_acceleration(const IdmParams& p, double v, double v0, double gap, double lead_speed) {
  const double a = p.max_accel, b = p.comfort_decel, delta = p.exponent;
  // IDM free road: a [1 - (v/v0)^delta]; above v0 (a lowered limit) IIDM's
  // -b [1 - (v0/v)^(a delta / b)], which brakes at most comfortably.
  const double free_road =
      v <= v0 ? a * (1.0 - std::pow(v / v0, delta)) : -b * (1.0 - std::pow(v0 / v, a * delta / b));
  if (!std::isfinite(gap)) return free_road;
  // IDM desired gap: s* = s0 + max(0, v T + v (v - v_lead) / (2 sqrt(a b))).
  const double s_star =
      p.min_gap +
      std::max(0.0, v * p.time_headway + v * (v - lead_speed) / (2.0 * std::sqrt(a * b)));
  const double s = std::max(gap, 1e-3);
  // IDM acceleration: a [1 - (v/v0)^delta - (s*/s)^2].
  return free_road - a * (s_star / s) * (s_star / s);
}

}  // namespace zoo::data::synthetic
