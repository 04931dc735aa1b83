#pragma once
// Hand-built highway scenes for `zoo check` (conformance.h): plausible
// windows without any dataset, and the edge scenes every model must survive.
#include <cstdint>
#include <string>
#include <vector>

#include <zoo/batch.h>

namespace zoo::check {

struct SceneShape {
  int64_t history = 30;  // T
  int64_t future = 50;   // F
  double dt = 0.1;       // s
};

// B windows on a three-lane road (3.66 m lanes): the target in a random
// lane at 15-30 m/s with a small acceleration, each neighbour slot filled
// with probability 0.6 at the slot's place (slots on a side without a lane
// stay empty), a fifth of the neighbours entering the scene during the
// history (their first frames unobserved), about one target in eight
// changing lanes over the future. Each window is a small recording that
// goes through the datasets' collate(), so masks, velocities (backward
// differences), labels and feasibility are what real data gives. Seeded;
// the same seed gives the same batch.
Batch scene_batch(int64_t B, const SceneShape& shape, uint64_t seed);

struct EdgeScene {
  std::string name;
  Batch batch;  // one window
};

// A target alone, a stationary target, a target in the leftmost and in the
// rightmost lane, every neighbour slot filled, and a history with gaps
// (every agent missing every third frame, the target too, but not t).
std::vector<EdgeScene> edge_scenes(const SceneShape& shape);

}  // namespace zoo::check
