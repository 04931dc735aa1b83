#pragma once
// Each agent's last observed history frame: shared by the baselines that
// anchor their future at the agent's last known position (cv, vlstm).
#include <ATen/core/Tensor.h>

#include <zoo/batch.h>

namespace zoo::baselines {

struct LastObserved {
  at::Tensor index;     // [B, N] int64, last observed frame, -1 if never observed
  at::Tensor position;  // [B, N, 2] x, y at that frame; zeros if never observed
  at::Tensor seen;      // [B, N] bool, observed at least once
};

LastObserved last_observed(const Batch& batch);

}  // namespace zoo::baselines
