#pragma once
// MOBIL lane-change model (Kesting, Treiber, Helbing 2007) with a keep-right
// bias.

namespace zoo::data::synthetic {

struct MobilParams {
  double politeness = 0.25;  // p
  double threshold = 0.1;    // Delta a_th, m/s^2
  double bias_right = 0.2;   // m/s^2, favours moves to the right
  double safe_decel = 4.0;   // b_safe, m/s^2
};

// IDM accelerations before and after the candidate change: c the changer,
// n its new follower (in the target lane), o its old follower. A missing
// follower has zeros.
struct MobilAccelerations {
  double self_before = 0, self_after = 0;
  double new_follower_before = 0, new_follower_after = 0;
  double old_follower_before = 0, old_follower_after = 0;
};

// MOBIL incentive: a~_c - a_c + p [(a~_n - a_n) + (a~_o - a_o)] (+bias to the right, -bias left)
double mobil_incentive(const MobilParams& params, const MobilAccelerations& acc, bool to_right);

// MOBIL safety: a~_n >= -b_safe, and the changer's own a~_c >= -b_safe.
bool mobil_safe(const MobilParams& params, const MobilAccelerations& acc);

// Safe and incentive > Delta a_th.
bool mobil_accepts(const MobilParams& params, const MobilAccelerations& acc, bool to_right);

}  // namespace zoo::data::synthetic
