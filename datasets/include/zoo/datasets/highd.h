#pragma once
// The HighD reader (DESIGN §5): NN_tracks.csv + NN_tracksMeta.csv +
// NN_recordingMeta.csv -> one Recording per recording and driving direction,
// in the road frame of recording.h, resampled to HighdOptions::frame_rate.
// See datasets/READERS.md ("## HighD") for every rule.
#include <filesystem>
#include <limits>
#include <vector>

#include <zoo/datasets/recording.h>

namespace zoo::data {

struct HighdOptions {
  double frame_rate = 10.0;  // Hz of the output; at most the recording's frameRate (25)
  // Straight segment: keep the (resampled) samples whose x, in metres along
  // travel after flipping, lies in [min_x, max_x].
  double min_x = -std::numeric_limits<double>::infinity();
  double max_x = std::numeric_limits<double>::infinity();
};

// `inputs`: folders (every *_tracks.csv in them, in name order) and/or
// NN_tracks.csv files, each with its NN_tracksMeta.csv and
// NN_recordingMeta.csv beside it. Returns, per recording in input order, the
// upper ("highd-NN-upper", drivingDirection 1) and then the lower
// ("highd-NN-lower", drivingDirection 2) carriageway; a carriageway without
// any vehicle in tracksMeta is left out, and so is a track with no sample
// left. Throws zoo::Error (one line naming the file, the line and the
// column where they apply) for any inconsistency.
std::vector<Recording> read_highd(const std::vector<std::filesystem::path>& inputs,
                                  const HighdOptions& options);

}  // namespace zoo::data
