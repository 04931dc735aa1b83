#pragma once
// Internal to the NGSIM reader: the rows of all files after unit
// conversion (ngsim_reader.cpp), grouped into tracks by ngsim_tracks.cpp.
#include <cstdint>
#include <string>
#include <vector>

#include "zoo/datasets/ngsim.h"

namespace zoo::data::ngsim {

inline constexpr int64_t kFrameMs = 100;          // NGSIM's 10 Hz clock
inline constexpr int64_t kMaxGapFrames = 50;      // a longer gap (> 5 s) starts a new track
inline constexpr int64_t kRunsPerVehicle = 1000;  // track id = Vehicle_ID * 1000 + run

struct Row {
  int64_t vehicle = 0;
  int64_t time = 0;              // Global_Time, ms
  int64_t frame = 0;             // filled by build_recordings
  double x = 0, y = 0;           // m, road frame, vehicle centre
  double speed = 0;              // m/s (v_Vel)
  double length = 0, width = 0;  // m
  int lane = 0;                  // 0 = leftmost main lane, -1 = clipped auxiliary
  int location = 0;              // index into Rows::locations
  bool dropped = false;          // removed by the options; splits the track
};

struct Rows {
  std::vector<Row> rows;               // in file order
  std::vector<std::string> keys;       // Location value, "" for files without the column
  std::vector<std::string> locations;  // recording names, in order of first appearance
  std::vector<int64_t> t0;             // per location: the earliest Global_Time (all rows)
};

// Rows -> one Recording per location (frames, tracks, velocities); fills
// the duplicate and track counts of `stats`.
std::vector<Recording> build_recordings(Rows& rows, const NgsimOptions& options, NgsimStats& stats);

}  // namespace zoo::data::ngsim
