// NGSIM rows -> tracks: the shared 10 Hz clock from Global_Time, duplicate
// rows, the split into (vehicle, time-contiguous run) tracks.
#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <tuple>

#include <zoo/error.h>

#include "ngsim_rows.h"

namespace zoo::data::ngsim {
namespace {

bool same_values(const Row& a, const Row& b) {
  return a.x == b.x && a.y == b.y && a.speed == b.speed && a.lane == b.lane &&
         a.length == b.length && a.width == b.width && a.dropped == b.dropped;
}

void append(Track& t, const Row& r) {
  t.frame.push_back(r.frame);
  t.x.push_back(r.x);
  t.y.push_back(r.y);
  // The recorded velocity: v_Vel along travel. Windows derive theirs from
  // the history's positions (collate.h); nothing here reads another frame.
  t.vx.push_back(r.speed);
  t.vy.push_back(0.0);
  t.lane.push_back(r.lane);
}

Recording empty_recording(const std::string& name, const NgsimOptions& o) {
  Recording rec;
  rec.name = name;
  rec.frame_rate = 1000.0 / static_cast<double>(kFrameMs);
  rec.num_lanes = o.main_lanes;
  // Boundaries from the left edge (y = 0) to the right: 0, -w, -2w, ...
  for (int k = 0; k <= o.main_lanes; ++k)
    rec.lane_markings.push_back(-k * o.lane_width);
  return rec;
}

}  // namespace

std::vector<Recording> build_recordings(Rows& in, const NgsimOptions& options, NgsimStats& stats) {
  std::vector<Row>& rows = in.rows;
  // The shared clock: frame = round((Global_Time - t0) / 100 ms), t0 the
  // earliest time of the location (Frame_ID restarts per 15-minute file).
  for (Row& r : rows) {
    const int64_t since = r.time - in.t0[static_cast<std::size_t>(r.location)];
    r.frame = (since + kFrameMs / 2) / kFrameMs;
  }
  // Group by (location, vehicle), in time order; equal frames in file order
  // (the index), so the first row of a duplicate is the one kept.
  std::vector<std::size_t> order(rows.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const Row& p = rows[a];
    const Row& q = rows[b];
    return std::tie(p.location, p.vehicle, p.frame, a) <
           std::tie(q.location, q.vehicle, q.frame, b);
  });

  std::vector<Recording> out;
  for (const std::string& name : in.locations)
    out.push_back(empty_recording(name, options));

  // Pass 1: the runs (tracks) as ranges of kept rows, compacted in place
  // into the front of `order`; pass 2 fills each track at its exact size.
  struct Run {
    int location;
    int64_t id;
    std::size_t begin, end;
  };
  std::vector<Run> runs;
  std::size_t kept = 0;
  std::size_t k = 0;
  while (k < order.size()) {
    const Row& head = rows[order[k]];
    int64_t index = 0;              // the vehicle's run number
    bool open = false;              // the last run takes the next kept row
    const Row* previous = nullptr;  // the first row of the previous frame
    for (; k < order.size(); ++k) {
      const Row& r = rows[order[k]];
      if (r.location != head.location || r.vehicle != head.vehicle) break;
      if (previous && r.frame == previous->frame) {
        // Same vehicle and frame: keep the first row in file order, even when
        // this one has other values.
        ++stats.duplicates;
        if (!same_values(r, *previous)) ++stats.conflicting;
        continue;
      }
      // A run ends at a dropped row (auxiliary lane, outside the segment) and
      // at a gap of more than 5 s; shorter gaps stay gaps in the track.
      if (r.dropped || (previous && r.frame - previous->frame > kMaxGapFrames)) open = false;
      previous = &r;
      if (r.dropped) continue;
      if (!open) {
        if (index == kRunsPerVehicle) {
          throw Error(fmt::format("NGSIM: vehicle {} has more than {} separate runs", r.vehicle,
                                  kRunsPerVehicle));
        }
        runs.push_back({r.location, r.vehicle * kRunsPerVehicle + index++, kept, kept});
        open = true;
      }
      order[kept++] = order[k];
      runs.back().end = kept;
    }
  }
  for (const Run& run : runs) {
    const Row& first = rows[order[run.begin]];
    Track& t = out[static_cast<std::size_t>(run.location)].tracks.emplace_back();
    t.id = run.id;
    t.vehicle = first.vehicle;
    t.length = first.length;
    t.width = first.width;
    t.reserve(run.end - run.begin, false);
    for (std::size_t i = run.begin; i < run.end; ++i)
      append(t, rows[order[i]]);
  }
  // Tracks are in id order already: sorted by vehicle, runs numbered in time.
  for (Recording& rec : out) {
    for (const Track& t : rec.tracks)
      stats.samples += static_cast<int64_t>(t.size());
    stats.tracks += static_cast<int64_t>(rec.tracks.size());
  }
  return out;
}

}  // namespace zoo::data::ngsim
