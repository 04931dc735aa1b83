#include "zoo/datasets/labels.h"

namespace zoo::data {

Maneuver maneuver_label(int lane_at_t, int lane_later) {
  if (lane_at_t < 0 || lane_later < 0 || lane_later == lane_at_t) return Maneuver::kKeep;
  return lane_later < lane_at_t ? Maneuver::kLeft : Maneuver::kRight;
}

std::array<bool, kNumManeuvers> lane_feasible(int lane, int num_lanes) {
  if (lane < 0 || lane >= num_lanes) return {false, true, false};
  return {lane > 0, true, lane < num_lanes - 1};
}

}  // namespace zoo::data
