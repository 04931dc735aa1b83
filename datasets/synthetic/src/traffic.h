#pragma once
// The simulated vehicles and the per-lane longitudinal order.
#include <cstdint>
#include <vector>

#include <zoo/datasets/synthetic/idm.h>

namespace zoo::data::synthetic {

struct Vehicle {
  std::int64_t id = 0;
  bool truck = false;
  double length = 4.5, width = 1.8;  // m
  IdmParams idm;
  double politeness = 0.25;
  double x = 0.0;  // m, centre
  double v = 0.0;  // m/s
  double acc = 0.0;
  int lane = 0;                // current lane, or the target lane while changing
  int from_lane = 0;           // the lane being left while changing, else == lane
  double lc_elapsed = -1.0;    // s into the current lane change, < 0 when none
  double next_decision = 0.0;  // s, earliest time of the next MOBIL decision
  int leaders[2] = {-1, -1};   // leader index per occupied lane, set each step
  std::int64_t track = -1;     // index of its output track, -1 before the first frame

  bool changing() const { return lc_elapsed >= 0.0; }
  // A changing vehicle occupies both lanes until the change completes.
  bool occupies(int l) const { return lane == l || (changing() && from_lane == l); }
  double front() const { return x + 0.5 * length; }
  double rear() const { return x - 0.5 * length; }
};

// Bumper-to-bumper gap from follower to leader.
inline double gap_between(const Vehicle& follower, const Vehicle& leader) {
  return leader.rear() - follower.front();
}

// Occupants of each lane, sorted by x descending (ties by id).
class LaneIndex {
 public:
  void rebuild(const std::vector<Vehicle>& vehicles, int lanes);
  void insert(const std::vector<Vehicle>& vehicles, int vehicle, int lane);
  // Nearest occupant of `lane` strictly ahead of x / at or behind x, other than `self`; -1 if none.
  int leader(const std::vector<Vehicle>& vehicles, int lane, double x, int self) const;
  int follower(const std::vector<Vehicle>& vehicles, int lane, double x, int self) const;
  // The upstream-most occupant of `lane`, -1 if empty.
  int last(int lane) const;

 private:
  std::vector<std::vector<int>> lanes_;
};

}  // namespace zoo::data::synthetic
