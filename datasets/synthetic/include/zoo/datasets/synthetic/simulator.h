#pragma once
// The synthetic highway: IDM car following, MOBIL lane changes with a quintic
// lateral profile, Poisson inflow, a cyclic slow zone that sends congestion
// waves upstream, and sensor noise on the output positions.
#include <cstdint>

#include <zoo/datasets/recording.h>
#include <zoo/datasets/synthetic/options.h>

namespace zoo::data::synthetic {

// Counters of one run (warm-up included).
struct SimulationStats {
  std::int64_t inserted = 0;            // vehicles that entered the road
  std::int64_t dropped = 0;             // arrivals dropped (more than max_pending waiting)
  std::int64_t lane_changes_left = 0;   // started towards a lower lane index
  std::int64_t lane_changes_right = 0;  // started towards a higher lane index
  std::int64_t safety_clamps = 0;       // steps where the no-overlap guard had to act
  double min_gap = 1e300;               // m, smallest bumper-to-bumper gap seen in a lane
};

// Simulates and samples at options.frame_rate. Frames count from 1 at the end
// of the warm-up; tracks get ids 1, 2, ... in order of first appearance; the
// road frame follows recording.h (y = 0 at the right road edge, lane 0 the
// leftmost); lane and neighbours come from the noise-free positions, x and y
// carry the noise. Deterministic for a given options (bit-identical).
Recording simulate(const SimulationOptions& options, SimulationStats* stats = nullptr);

}  // namespace zoo::data::synthetic
