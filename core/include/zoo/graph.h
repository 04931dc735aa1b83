#pragma once
// Graph: what a GraphBuilder makes. A pairwise graph fills `adjacency`, a
// hypergraph fills `incidence`; masks say which nodes and edges exist.
#include <map>
#include <string>

#include <ATen/core/Tensor.h>

namespace zoo {

struct Graph {
  at::Tensor adjacency;  // [B, V, V]  edge weights (pairwise graphs)
  at::Tensor incidence;  // [B, V, E]  node-in-hyperedge weights (hypergraphs)
  at::Tensor node_mask;  // [B, V] bool
  at::Tensor edge_mask;  // [B, E] bool (hypergraphs)
  // [B, V, C] the node features an encoder of this graph reads (GIRAFFE's
  // Agent-Behavior nodes v_{i,m}; RHINO's history embeddings); undefined
  // when the builder has none and the model supplies them.
  at::Tensor features;
  // What a builder exposes beyond that, for drawing or for its own encoder;
  // keys in use: "forward", "backward" [B, V, V] (GIRAFFE's DGCN transition
  // matrices), "agent_adjacency" [B, N, N] (the Agent-Behavior graph's A^a),
  // "affinity" [B, V, V] and "group_sizes" [S1] (RHINO's learned topology).
  std::map<std::string, at::Tensor> extras;
};

}  // namespace zoo
