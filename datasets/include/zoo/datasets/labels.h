#pragma once
// The maneuver label and lane feasibility rules of DESIGN §2, each in one
// function. Lanes follow recording.h: 0 = leftmost, increasing rightwards.
#include <array>
#include <cstdint>

#include <zoo/slots.h>

namespace zoo::data {

// Compares the lane at t with the lane at t + 4 s (the caller clamps that
// frame to the window): a lower lane index (further left) = L, a higher
// one = R, the same = K. Off-road lanes (< 0) count as no change.
Maneuver maneuver_label(int lane_at_t, int lane_later);

// L is infeasible in the leftmost lane, R in the rightmost; K always
// feasible. An off-road or unknown lane (< 0) keeps only K.
std::array<bool, kNumManeuvers> lane_feasible(int lane, int num_lanes);

}  // namespace zoo::data
