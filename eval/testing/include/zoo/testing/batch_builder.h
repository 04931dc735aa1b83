#pragma once
// Hand-made batches for model tests: Batch::empty (zoo/batch.h) plus
// vehicles on straight or curving paths.
#include <ATen/ATen.h>

#include <zoo/batch.h>

namespace zoo::testing {

// Puts a vehicle in slot n of window b: at time s (seconds from t) it is at
// x = x0 + vx s, y = y0 + vy s + ay s^2 / 2, over the history and future,
// every frame observed.
inline void put_vehicle(zoo::Batch& batch, int64_t b, int64_t n, float x0, float y0, float vx,
                        float vy, float ay = 0.0f) {
  const int64_t T = batch.history_frames(), F = batch.future_frames();
  const float dt = static_cast<float>(batch.dt);
  auto h = batch.history.accessor<float, 4>();
  auto f = batch.future.accessor<float, 4>();
  for (int64_t t = 0; t < T + F; ++t) {
    const float s = static_cast<float>(t - (T - 1)) * dt;
    const float x = x0 + vx * s, y = y0 + vy * s + 0.5f * ay * s * s;
    if (t < T) {
      h[b][n][t][0] = x, h[b][n][t][1] = y, h[b][n][t][2] = vx, h[b][n][t][3] = vy + ay * s;
    } else {
      f[b][n][t - T][0] = x, f[b][n][t - T][1] = y;
    }
  }
  batch.history_mask[b][n] = true;
  batch.future_mask[b][n] = true;
  batch.agent_mask[b][n] = true;
}

}  // namespace zoo::testing
