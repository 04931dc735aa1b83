#pragma once
// Constant-velocity roll-outs: where each agent would be at every future
// frame if it kept the velocity of its last observed frames. The CV baseline
// predicts exactly this. A model with `future_anchor = "constant-velocity"`
// adds its decoded displacements to it, so it learns only how the future
// departs from constant velocity; from the last position instead
// ("last-position") the decoder must also reproduce the velocity itself,
// which costs accuracy at short horizons (plugins' READMEs, "Anchor").
#include <ATen/core/Tensor.h>

#include <string>

#include "zoo/batch.h"
#include "zoo/config.h"
#include "zoo/schema.h"

namespace zoo::nn {

// [B, N, F, 2]: the last observed position plus the mean (vx, vy) over the
// observed frames among the last `frames` history frames, times the time
// from the last observation to each future frame (so across a gap at the
// end of the history too); zeros for agents never observed. Causal: reads
// history frames only.
at::Tensor constant_velocity_rollout(const Batch& batch, int64_t frames = 1);

enum class FutureAnchor { kConstantVelocity, kLastPosition };

// config.future_anchor: "constant-velocity" (the default) or "last-position".
FutureAnchor future_anchor_from_config(const Config& config);
// The future_anchor key, declared once for every model that has it.
Schema future_anchor_schema();

// Where decoded displacements start, [B, N, F, 2]: the constant-velocity
// roll-out, or the last observed position at every frame.
at::Tensor future_anchor(const Batch& batch, FutureAnchor anchor);

}  // namespace zoo::nn
