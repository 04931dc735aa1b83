#pragma once
// Time handling of the HighD reader (internal): filling isolated missing
// frames and resampling a track from the recording's rate to the output rate.
#include <zoo/datasets/recording.h>

namespace zoo::data::highd {

// Fills every isolated missing frame (exactly one frame missing between two
// recorded ones) in place: positions and velocities halfway, lane and
// neighbours of the frame before.
void fill_isolated_frames(Track& track);

// `in` holds integer frames at `in_rate` (time (frame - 1) / in_rate, so
// frame 1 is time 0). Returns the samples at the output frames k (time
// k / out_rate) inside the track's time span: positions and velocities
// interpolated linearly between the two recorded frames around the time,
// lane and neighbours of the nearest recorded frame (the earlier one on a
// tie). A time strictly between two recorded frames more than one frame
// apart (a gap that fill_isolated_frames left) gives no sample, nor does a
// sample whose x lies outside [min_x, max_x]. Requires out_rate <= in_rate.
Track resample(const Track& in, double in_rate, double out_rate, double min_x, double max_x);

}  // namespace zoo::data::highd
