#pragma once
// The format-specific part of a [dataset] table: which reader, its options
// and its files, checked up front; building the recordings is deferred so a
// cache hit reads nothing else.
#include <functional>
#include <string>
#include <vector>

#include <zoo/config.h>

#include "zoo/datasets/recording.h"

namespace zoo::data {

struct RecordingSource {
  std::function<std::vector<Recording>()> build;
  // Names, sizes and modification times of the input files: part of the
  // cache key, so replaced data files are read again.
  std::string fingerprint;
};

// Reads and checks every format-specific key: [dataset.simulation] for
// synthetic; files, lane_width, main_lanes, auxiliary, segment, location for
// ngsim; files and segment for highd.
RecordingSource recording_source(const Config& dataset, const std::string& format,
                                 double frame_rate);

}  // namespace zoo::data
