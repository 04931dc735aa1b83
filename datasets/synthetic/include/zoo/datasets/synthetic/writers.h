#pragma once
// Writers of a Recording in the public HighD and original NGSIM layouts.
// Both write atomically (temporary file in the same folder, then rename) and
// throw zoo::Error with one line naming the file on failure. Tracks without
// neighbour ids get them from assign_neighbours().
#include <filesystem>

#include <zoo/datasets/recording.h>

namespace zoo::data::synthetic {

// Vehicle class from the length (the Recording has no class field).
inline bool is_truck_length(double length) {
  return length >= 8.0;
}

// NN_recordingMeta.csv, NN_tracksMeta.csv, NN_tracks.csv in `dir` (created if
// missing), NN = recording_id on two digits. The recording must be at 25 Hz
// and have num_lanes + 1 lane markings; it becomes the lower carriageway
// (drivingDirection 2) below an empty upper carriageway of as many lanes.
void write_highd(const Recording& recording, const std::filesystem::path& dir, int recording_id);

// The original NGSIM export (25 columns, feet, 10 Hz): the recording must be
// at 10 Hz and have num_lanes + 1 lane markings.
void write_ngsim(const Recording& recording, const std::filesystem::path& file);

}  // namespace zoo::data::synthetic
