#pragma once
// HighD-style neighbour ids from the lanes and positions of a Recording.
#include <zoo/datasets/recording.h>

namespace zoo::data::synthetic {

// Fills every track's `neighbours` (one NeighbourIds per sample) from the
// samples at the same frame: preceding / following = nearest vehicle ahead /
// behind in the same lane (by centre x); in the lane to the left (lane - 1)
// and to the right (lane + 1): alongside = a vehicle whose extent along x
// overlaps the target's (the nearest centre if several), preceding /
// following = the nearest non-overlapping one ahead / behind. Samples off
// the main lanes (lane < 0) get and are no neighbours.
void assign_neighbours(Recording& recording);

}  // namespace zoo::data::synthetic
