#pragma once
// Time handling of the HighD reader (internal): a track from the
// recording's rate to the output rate, causally (DESIGN §2 Causality).
#include <zoo/datasets/recording.h>

namespace zoo::data::highd {

// `in` holds integer frames at `in_rate` (time (frame - 1) / in_rate, so
// frame 1 is time 0). Returns the samples at the output frames k (time
// k / out_rate), each a function of the recorded frames at or before its
// time only:
// - an output time on a recorded frame is that frame;
// - an output time less than one recorded interval after a recorded frame f
//   (f not the track's first frame) is f moved on along the backward
//   difference of f and the frame before it: x = x_f + s (x_f - x_{f-1}) /
//   (f - (f-1)), s the fraction of the interval; vx, vy, lane and
//   neighbours are those of f;
// - any other time gives no sample: a missing recorded frame leaves a gap
//   (filling it would decide from the frame after the hole that the vehicle
//   is there), and so does the first interval of a track.
// A sample whose x lies outside [min_x, max_x] is dropped too. Requires
// out_rate <= in_rate.
Track resample(const Track& in, double in_rate, double out_rate, double min_x, double max_x);

}  // namespace zoo::data::highd
