#pragma once
// Lateral motion of a lane change: the quintic (minimum-jerk) profile.

namespace zoo::data::synthetic {

// Fraction of the lateral offset done at tau = elapsed / duration in [0, 1]:
// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero lateral speed and acceleration at both ends).
double lane_change_fraction(double tau);

// ds/dtau = 30 tau^2 - 60 tau^3 + 30 tau^4; lateral speed = offset / duration * ds/dtau.
double lane_change_rate(double tau);

}  // namespace zoo::data::synthetic
