#include <zoo/datasets/synthetic/mobil.h>

namespace zoo::data::synthetic {

double mobil_incentive(const MobilParams& p, const MobilAccelerations& m, bool to_right) {
  // MOBIL incentive: a~_c - a_c + p [(a~_n - a_n) + (a~_o - a_o)].
  const double own = m.self_after - m.self_before;
  const double others = (m.new_follower_after - m.new_follower_before) +
                        (m.old_follower_after - m.old_follower_before);
  return own + p.politeness * others + (to_right ? p.bias_right : -p.bias_right);
}

bool mobil_safe(const MobilParams& p, const MobilAccelerations& m) {
  // MOBIL safety: a~_n >= -b_safe (and the changer's a~_c >= -b_safe).
  return m.new_follower_after >= -p.safe_decel && m.self_after >= -p.safe_decel;
}

bool mobil_accepts(const MobilParams& p, const MobilAccelerations& m, bool to_right) {
  return mobil_safe(p, m) && mobil_incentive(p, m, to_right) > p.threshold;
}

}  // namespace zoo::data::synthetic
