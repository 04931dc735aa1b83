#pragma once
// The NGSIM reader: the original data.transportation.gov export (feet, with
// Lane_ID, optionally a Location column) and the metric variant (columns
// local_x(m), local_y(m), ..., metres, no lanes, no vehicle sizes) -> one
// Recording per location at 10 Hz, in the road frame of recording.h.
// Torch-free. The rules (DESIGN §5, datasets/READERS.md "NGSIM"):
// - layout from the header; anything else is a one-line error;
// - x = Local_Y (front bumper) moved back by half the vehicle length to the
//   centre, y = -Local_X (Local_X grows to the right from the left edge);
// - frames from Global_Time (ms), not Frame_ID (it restarts per 15-minute
//   file): frame = round((Global_Time - t0) / 100 ms), t0 the earliest time
//   of the location in all files, so frames are a shared clock;
// - one track per (Vehicle_ID, time-contiguous run): a run ends at a gap of
//   more than 5 s or at a row the options drop; track id = Vehicle_ID * 1000
//   + the run's index (NGSIM reuses Vehicle_ID across 15-minute files);
// - duplicate rows (vehicle + frame): the first in file order is kept;
// - vx, vy by differences of the raw positions (v_Vel is a scalar speed);
// - Track::neighbours is left empty: the window builder rebuilds the slots
//   from lanes and positions (Preceding/Following are not used).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "zoo/datasets/recording.h"

namespace zoo::data {

struct NgsimOptions {
  // Lane width (m). Metric variant: lane = floor(local_x / lane_width), 0 =
  // leftmost (US-101 and I-80: 12 ft). Both layouts: the lane markings.
  double lane_width = 3.6576;
  // Main lanes: Lane_ID 1..main_lanes (original export), lanes
  // 0..main_lanes-1 (metric variant). Beyond: auxiliary lanes and ramps
  // (US-101: Lane_ID 6+, I-80: 7+).
  int main_lanes = 5;
  // "drop": rows on an auxiliary lane are removed and the track is split
  // there; "clip": they are kept with lane = -1 (not a main lane: never a
  // target nor a neighbour in the window builder).
  std::string auxiliary = "drop";
  // Straight segment: rows whose x (vehicle centre, m) lies outside
  // [min_x, max_x] are removed and the track is split there.
  double min_x = -std::numeric_limits<double>::infinity();
  double max_x = std::numeric_limits<double>::infinity();
  // Original export with a Location column: keep only this location
  // ("us-101", "i-80", ..., compared ignoring case); "" = all, one
  // Recording per location. Set on a file without a Location column: error.
  std::string location;
};

// What the reader skipped, for a log line; counts of data rows.
struct NgsimStats {
  int64_t rows = 0;             // data rows read
  int64_t samples = 0;          // samples in the returned tracks
  int64_t duplicates = 0;       // rows of a vehicle + frame already seen (dropped)
  int64_t conflicting = 0;      // ... of which with other values than the kept row
  int64_t auxiliary = 0;        // rows on an auxiliary lane (dropped or clipped)
  int64_t outside_segment = 0;  // rows outside [min_x, max_x] (dropped)
  int64_t other_location = 0;   // rows of another location (dropped)
  int64_t tracks = 0;           // tracks returned
};

// Reads `files` (plain or .gz CSV, one layout each, detected from the
// header) into one Recording per location (files without a Location column:
// one Recording named after the first such file). Recordings in order of
// first appearance, tracks sorted by id. Throws a one-line zoo::Error naming
// the file, line and column for every bad input.
std::vector<Recording> read_ngsim(const std::vector<std::filesystem::path>& files,
                                  const NgsimOptions& options, NgsimStats* stats = nullptr);

}  // namespace zoo::data
