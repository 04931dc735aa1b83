// HighD layout writer. Geometry of the image: an empty upper carriageway
// (drivingDirection 1) whose top marking is at y = 8 m, a 3 m median, then
// the recording as the lower carriageway (drivingDirection 2, towards +x),
// its leftmost lane on top (next to the median). Lane ids as in HighD count
// the marking intervals from the top of the image: with n lanes per
// carriageway the upper lanes are 2..n+1, the median n+2, and the lower
// lanes n+3..2n+2, so recording lane l has laneId n + 3 + l (3 lanes: 6, 7,
// 8 with 6 the leftmost/fastest lane).
#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <zoo/datasets/synthetic/writers.h>
#include <zoo/error.h>

#include <zoo/atomic_file.h>
#include "csv_text.h"
#include "recording_index.h"

namespace zoo::data::synthetic {
namespace {

constexpr double kUpperTop = 8.0;  // m, image y of the upper carriageway's top marking
constexpr double kMedian = 3.0;    // m, between the two carriageways

struct TrackSummary {
  double min_dhw = -1, min_thw = -1, min_ttc = -1;
  double min_vx = 0, max_vx = 0, sum_vx = 0;
  int lane_changes = 0;
};

void keep_min(double* current, double value) {
  if (*current < 0 || value < *current) *current = value;
}

void put_markings(std::string& out, const std::vector<double>& ys) {
  for (std::size_t k = 0; k < ys.size(); ++k) {
    if (k) out += ';';
    put(out, ys[k], 2);
  }
}

}  // namespace

void write_highd(const Recording& recording, const std::filesystem::path& dir, int recording_id) {
  char prefix[16];
  std::snprintf(prefix, sizeof prefix, "%02d_", recording_id);
  const std::filesystem::path tracks_path = dir / (std::string(prefix) + "tracks.csv");
  if (recording_id < 1 || recording_id > 99)
    throw Error("cannot write " + tracks_path.string() +
                ": the HighD recording id must be in [1, 99], got " + std::to_string(recording_id));
  check_writable(recording, 25.0, tracks_path.string());
  ensure_directory(dir);
  const RecordingIndex index(recording);
  const Recording& rec = index.recording();
  const int n = rec.num_lanes;
  const std::vector<double>& m = rec.lane_markings;
  const double lower_top = kUpperTop + (m.front() - m.back()) + kMedian;
  std::vector<double> upper, lower;
  for (int k = 0; k <= n; ++k)
    upper.push_back(kUpperTop + (m[n - k] - m.back()));
  for (int k = 0; k <= n; ++k)
    lower.push_back(lower_top + (m.front() - m[k]));

  std::vector<const Track*> tracks;
  double section_end = 0.0;
  for (const Track& t : rec.tracks) {
    if (t.size() == 0) continue;
    tracks.push_back(&t);
    for (std::size_t i = 0; i < t.size(); ++i)
      section_end = std::max(section_end, t.x[i] + 0.5 * t.length);
  }
  std::sort(tracks.begin(), tracks.end(),
            [](const Track* a, const Track* b) { return a->id < b->id; });

  AtomicFile tracks_file(tracks_path);
  std::string& out = tracks_file.buffer();
  out +=
      "frame,id,x,y,width,height,xVelocity,yVelocity,xAcceleration,yAcceleration,"
      "frontSightDistance,backSightDistance,dhw,thw,ttc,precedingXVelocity,precedingId,"
      "followingId,leftPrecedingId,leftAlongsideId,leftFollowingId,rightPrecedingId,"
      "rightAlongsideId,rightFollowingId,laneId\n";
  std::vector<TrackSummary> summaries;
  std::int64_t first_frame = std::numeric_limits<std::int64_t>::max(), last_frame = 0;
  double total_distance = 0.0, total_time = 0.0;
  for (const Track* tp : tracks) {
    const Track& t = *tp;
    TrackSummary s;
    s.min_vx = std::numeric_limits<double>::infinity();
    s.max_vx = -s.min_vx;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const Headway h = headway(index, t, i);
      const double vx = t.vx[i];
      const double dhw = h.valid ? h.gap : 0.0;
      const double thw = h.valid && vx > 0 ? dhw / vx : 0.0;
      const double ttc = h.valid && vx > h.lead_vx ? dhw / (vx - h.lead_vx) : 0.0;
      if (h.valid) keep_min(&s.min_dhw, dhw);
      if (thw > 0) keep_min(&s.min_thw, thw);
      if (ttc > 0) keep_min(&s.min_ttc, ttc);
      s.min_vx = std::min(s.min_vx, vx);
      s.max_vx = std::max(s.max_vx, vx);
      s.sum_vx += vx;
      if (i > 0 && t.lane[i] != t.lane[i - 1]) ++s.lane_changes;
      put(out, t.frame[i]), out += ',';
      put(out, t.id), out += ',';
      put(out, t.x[i] - 0.5 * t.length, 3), out += ',';
      put(out, lower_top + (m.front() - t.y[i]) - 0.5 * t.width, 3), out += ',';
      put(out, t.length, 2), out += ',';
      put(out, t.width, 2), out += ',';
      put(out, vx, 3), out += ',';
      put(out, -t.vy[i], 3), out += ',';  // image y grows to the right of travel
      put(out, time_derivative(t, t.vx, i, rec.frame_rate), 3), out += ',';
      put(out, -time_derivative(t, t.vy, i, rec.frame_rate), 3), out += ',';
      put(out, section_end - t.x[i], 3), out += ',';
      put(out, t.x[i], 3), out += ',';
      put(out, dhw, 3), out += ',';
      put(out, thw, 3), out += ',';
      put(out, ttc, 3), out += ',';
      put(out, h.valid ? h.lead_vx : 0.0, 3);
      for (std::int64_t id : t.neighbours[i])
        out += ',', put(out, id);
      out += ',';
      put(out, std::int64_t{t.lane[i] >= 0 ? n + 3 + t.lane[i] : 0});
      out += '\n';
      tracks_file.flush_if_large();
    }
    first_frame = std::min(first_frame, t.frame.front());
    last_frame = std::max(last_frame, t.frame.back());
    total_distance += t.x.back() - t.x.front();
    total_time += static_cast<double>(t.size()) / rec.frame_rate;
    summaries.push_back(s);
  }

  AtomicFile meta_file(dir / (std::string(prefix) + "tracksMeta.csv"));
  std::string& meta = meta_file.buffer();
  meta +=
      "id,width,height,initialFrame,finalFrame,numFrames,class,drivingDirection,"
      "traveledDistance,minXVelocity,maxXVelocity,meanXVelocity,minDHW,minTHW,minTTC,"
      "numLaneChanges\n";
  int trucks = 0;
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    const Track& t = *tracks[k];
    const TrackSummary& s = summaries[k];
    const bool truck = is_truck_length(t.length);
    trucks += truck;
    put(meta, t.id), meta += ',';
    put(meta, t.length, 2), meta += ',';
    put(meta, t.width, 2), meta += ',';
    put(meta, t.frame.front()), meta += ',';
    put(meta, t.frame.back()), meta += ',';
    put(meta, static_cast<std::int64_t>(t.size())), meta += ',';
    meta += truck ? "Truck,2," : "Car,2,";
    put(meta, t.x.back() - t.x.front(), 2), meta += ',';
    put(meta, s.min_vx, 2), meta += ',';
    put(meta, s.max_vx, 2), meta += ',';
    put(meta, s.sum_vx / static_cast<double>(t.size()), 2), meta += ',';
    put(meta, s.min_dhw, 2), meta += ',';
    put(meta, s.min_thw, 2), meta += ',';
    put(meta, s.min_ttc, 2), meta += ',';
    put(meta, std::int64_t{s.lane_changes});
    meta += '\n';
  }

  AtomicFile rec_file(dir / (std::string(prefix) + "recordingMeta.csv"));
  std::string& r = rec_file.buffer();
  r += "id,frameRate,locationId,speedLimit,month,weekDay,startTime,duration,"
       "totalDrivenDistance,totalDrivenTime,numVehicles,numCars,numTrucks,upperLaneMarkings,"
       "lowerLaneMarkings\n";
  const double duration =
      tracks.empty() ? 0.0 : static_cast<double>(last_frame - first_frame + 1) / rec.frame_rate;
  put(r, std::int64_t{recording_id}), r += ",25,0,-1.00,01,Mon,08:00,";
  put(r, duration, 2), r += ',';
  put(r, total_distance, 2), r += ',';
  put(r, total_time, 2), r += ',';
  put(r, static_cast<std::int64_t>(tracks.size())), r += ',';
  put(r, static_cast<std::int64_t>(tracks.size()) - trucks), r += ',';
  put(r, std::int64_t{trucks}), r += ',';
  put_markings(r, upper), r += ',';
  put_markings(r, lower), r += '\n';

  tracks_file.commit();
  meta_file.commit();
  rec_file.commit();
}

}  // namespace zoo::data::synthetic
