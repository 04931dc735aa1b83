#include "recording_index.h"

#include <algorithm>
#include <cmath>

#include <zoo/datasets/synthetic/neighbours.h>
#include <zoo/error.h>

namespace zoo::data::synthetic {

RecordingIndex::RecordingIndex(const Recording& recording) : rec_(&recording) {
  const bool complete = std::all_of(recording.tracks.begin(), recording.tracks.end(),
                                    [](const Track& t) { return t.neighbours.size() == t.size(); });
  if (!complete) {
    own_ = recording;
    assign_neighbours(own_);
    rec_ = &own_;
  }
  for (const Track& t : rec_->tracks)
    by_id_[t.id] = &t;
}

const Track* RecordingIndex::find(std::int64_t id) const {
  auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : it->second;
}

std::int64_t RecordingIndex::sample_at(const Track& track, std::int64_t frame) {
  auto it = std::lower_bound(track.frame.begin(), track.frame.end(), frame);
  if (it == track.frame.end() || *it != frame) return -1;
  return it - track.frame.begin();
}

Headway headway(const RecordingIndex& index, const Track& track, std::size_t i) {
  Headway h;
  const Track* lead = track.neighbours[i][0] ? index.find(track.neighbours[i][0]) : nullptr;
  if (!lead) return h;
  const std::int64_t j = RecordingIndex::sample_at(*lead, track.frame[i]);
  if (j < 0) return h;
  h.valid = true;
  h.id = lead->id;
  h.front_to_front = (lead->x[j] + 0.5 * lead->length) - (track.x[i] + 0.5 * track.length);
  h.gap = (lead->x[j] - 0.5 * lead->length) - (track.x[i] + 0.5 * track.length);
  h.lead_vx = lead->vx[j];
  return h;
}

double time_derivative(const Track& t, const std::vector<double>& v, std::size_t i, double rate) {
  const bool has_prev = i > 0 && t.frame[i - 1] == t.frame[i] - 1;
  const bool has_next = i + 1 < t.size() && t.frame[i + 1] == t.frame[i] + 1;
  if (has_prev && has_next) return (v[i + 1] - v[i - 1]) * rate * 0.5;
  if (has_next) return (v[i + 1] - v[i]) * rate;
  if (has_prev) return (v[i] - v[i - 1]) * rate;
  return 0.0;
}

void check_writable(const Recording& rec, double rate, const std::string& file) {
  if (std::abs(rec.frame_rate - rate) > 1e-9)
    throw Error("cannot write " + file + ": the layout is " + std::to_string(int(rate)) +
                " Hz but the recording is at " + std::to_string(rec.frame_rate) + " Hz");
  if (rec.num_lanes < 1 || static_cast<int>(rec.lane_markings.size()) != rec.num_lanes + 1)
    throw Error("cannot write " + file + ": the recording needs num_lanes + 1 lane markings");
}

}  // namespace zoo::data::synthetic
