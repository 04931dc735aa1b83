#pragma once
// Prediction: what a model returns (DESIGN §2). Fields a model does not
// produce stay undefined; `point` is always filled.
#include <map>
#include <string>

#include <ATen/core/Tensor.h>

namespace zoo {

struct Batch;

struct Prediction {
  at::Tensor modes;      // [B, N, M, F, 2]  multi-modal futures (GIRAFFE: M = 3, L/K/R)
  at::Tensor mode_prob;  // [B, N, M]        probability of each mode
  at::Tensor samples;    // [B, N, K, F, 2]  generated futures (RHINO: K = 20)
  at::Tensor point;      // [B, N, F, 2]     single best guess, every model
  at::Tensor gaussian;   // [B, N, M, F, 5]  mu_x, mu_y, sigma_x, sigma_y, rho (optional)

  // What a model offers to a later stage (a model that holds it), each
  // [B, N, ...]. Names in use (DESIGN §6):
  //   "embeddings"         [B, N, D]     per-agent representation (GIRAFFE: H~)
  //   "behavior_features"  [B, N, M, D'] per agent and mode, the node features
  //                        of an Agent-Behavior graph (GIRAFFE: v_{i,m})
  std::map<std::string, at::Tensor> extras;

  // Throws zoo::Error naming the first field whose shape does not fit
  // `batch` (or each other), or whose values are not finite; extras need
  // only their leading [B, N].
  void validate(const Batch& batch) const;
};

}  // namespace zoo
