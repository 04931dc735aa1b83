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
  // Anything a builder wants to expose for drawing or for a later stage,
  // e.g. "affinity" [B, V, V] of a learned topology.
  std::map<std::string, at::Tensor> extras;
};

}  // namespace zoo
