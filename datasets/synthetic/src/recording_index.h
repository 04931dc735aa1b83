#pragma once
// Lookups and derived per-sample quantities shared by the two writers.
#include <cstdint>
#include <map>
#include <string>

#include <zoo/datasets/recording.h>

namespace zoo::data::synthetic {

class RecordingIndex {
 public:
  // Gives every track neighbours (assign_neighbours on a copy) if one lacks them.
  explicit RecordingIndex(const Recording& recording);
  const Recording& recording() const { return *rec_; }
  const Track* find(std::int64_t id) const;
  // Index of `frame` in the track, -1 if the track has no such frame.
  static std::int64_t sample_at(const Track& track, std::int64_t frame);

 private:
  Recording own_;
  const Recording* rec_;
  std::map<std::int64_t, const Track*> by_id_;
};

// The preceding vehicle (neighbours[0]) at sample i of `track`.
struct Headway {
  bool valid = false;
  std::int64_t id = 0;
  double gap = 0.0;             // m, rear of the leader minus front of the track's vehicle
  double front_to_front = 0.0;  // m
  double lead_vx = 0.0;         // m/s
};
Headway headway(const RecordingIndex& index, const Track& track, std::size_t i);

// d(values)/dt at sample i: central difference, one-sided at the ends and at gaps.
double time_derivative(const Track& track, const std::vector<double>& values, std::size_t i,
                       double frame_rate);

// Throws zoo::Error naming `file` unless the recording is at `rate` Hz with
// num_lanes + 1 lane markings.
void check_writable(const Recording& recording, double rate, const std::string& file);

}  // namespace zoo::data::synthetic
