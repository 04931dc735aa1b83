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

  // What a model offers to a later stage (a model that holds it) or to a
  // figure, each [B, N, ...]. Every name in use is one of the constants of
  // zoo::extras below (use them, not string literals); a plugin may add its
  // own, documented in its README.
  std::map<std::string, at::Tensor> extras;

  // The same prediction with every tensor, extras included, on `device`.
  Prediction to(const at::Device& device) const;

  // Throws zoo::Error naming the first field whose shape does not fit
  // `batch` (or each other), or whose values are not finite; extras need
  // only their leading [B, N].
  void validate(const Batch& batch) const;
};

// The keys of Prediction::extras that zoo's own plugins and the CLI use.
namespace extras {
// [B, N, D] per-agent representation (GIRAFFE: H~, the DGCN output).
inline constexpr const char* kEmbeddings = "embeddings";
// [B, N, M, D'] per agent and mode, the node features of an Agent-Behavior
// graph (GIRAFFE: v_{i,m}); what RHINO's stage hand-off reads.
inline constexpr const char* kBehaviorFeatures = "behavior_features";
// [B, N, N] learned pairwise affinity of the historical hypergraph (RHINO),
// [B, N, S1 * N] its incidence, [B, N, S1] the group size of each scale:
// what `zoo report --scene` draws.
inline constexpr const char* kHypergraphAffinity = "hypergraph_affinity";
inline constexpr const char* kHypergraphIncidence = "hypergraph_incidence";
inline constexpr const char* kHypergraphGroupSizes = "hypergraph_group_sizes";
}  // namespace extras

}  // namespace zoo
