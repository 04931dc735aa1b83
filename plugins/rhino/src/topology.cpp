// Multi-scale hypergraph topology inference (paper §3.3, after GroupNet):
// cosine affinity of node embeddings, then per node and scale the group of
// its most affine nodes.
#include <fmt/format.h>

#include <zoo/error.h>
#include <zoo/registry.h>

#include "components.h"
#include "nets.h"

namespace zoo::rhino {

torch::Tensor node_mask_for(const Batch& batch, int64_t V) {
  const int64_t B = batch.batch_size(), N = batch.history.size(1);
  auto agents = batch.agent_mask & batch.history_mask.any(-1);  // [B, N]
  if (V == N) return agents;
  if (V == 3 * N) return (agents.unsqueeze(-1) & batch.lane_feasible).reshape({B, V});
  throw Error(fmt::format(
      "rhino: {} nodes per window; expected N = {} agents or 3N = {} agent-behaviour nodes", V, N,
      3 * N));
}

Topology infer_topology(const torch::Tensor& q, const torch::Tensor& mask,
                        const std::vector<int64_t>& group_sizes, bool remove_duplicates) {
  const int64_t B = q.size(0), V = q.size(1);
  auto opts_bool = mask.options().dtype(torch::kBool);
  Topology t;
  t.group_sizes = group_sizes;
  auto unit = q / q.norm(2, -1, true).clamp_min(1e-8);              // [B, V, D]
  t.affinity = torch::matmul(unit, unit.transpose(1, 2)).detach();  // A_ij = cos(q_i, q_j)
  // Candidates of row i: valid nodes j, i itself first.
  auto score = t.affinity.masked_fill(~mask.unsqueeze(1), -INFINITY)
                   .masked_fill(torch::eye(V, opts_bool).unsqueeze(0), INFINITY);  // [B, V, V]
  auto owner = mask.to(q.scalar_type()).unsqueeze(-1);                             // [B, V, 1]
  std::vector<torch::Tensor> incidence, edges;
  for (int64_t J : group_sizes) {
    auto [value, index] = score.topk(std::min(J, V), -1);   // [B, V, J]
    auto picked = (value > -INFINITY).to(q.scalar_type());  // fewer valid nodes than J
    auto members = torch::zeros({B, V, V}, q.options()).scatter_(2, index, picked) *
                   owner;        // [B, edge (owner), node]
    auto exists = mask.clone();  // [B, V]
    if (remove_duplicates) {
      // Equal member sets: |e_l n e_m| = |e_l| = |e_m|; keep the first of each set.
      auto overlap = torch::matmul(members, members.transpose(1, 2));  // [B, V, V]
      auto size = members.sum(-1);                                     // [B, V]
      auto same = (overlap == size.unsqueeze(2)) & (overlap == size.unsqueeze(1)) &
                  mask.unsqueeze(1) & mask.unsqueeze(2);
      auto earlier = torch::ones({V, V}, opts_bool).tril(-1).unsqueeze(0);  // m < l
      exists = exists & ~(same & earlier).any(-1);
      members = members * exists.to(q.scalar_type()).unsqueeze(-1);
    }
    incidence.push_back(members.transpose(1, 2));  // [B, V, V] node x edge
    edges.push_back(exists);
  }
  t.incidence = torch::cat(incidence, 2);  // [B, V, S1 * V]
  t.edge_mask = torch::cat(edges, 1);      // [B, S1 * V]
  return t;
}

// ---- component ----

std::vector<int64_t> group_sizes_from(const Options& options) {
  const Config& config = options.config();
  std::vector<int64_t> scales = options.integers("scales");
  if (scales.empty()) config.fail("scales", "expected at least one group size, got []");
  for (int64_t J : scales)
    if (J < 2) config.fail("scales", fmt::format("expected group sizes >= 2, got {}", J));
  scales.insert(scales.begin(), 2);  // scale 0: pairwise
  return scales;
}

HypergraphTopologyBuilder::HypergraphTopologyBuilder(const Config& config) {
  const Options in(config, HypergraphTopologyBuilder::schema());
  group_sizes_ = group_sizes_from(in);
  remove_duplicates_ = in.choice("duplicates") == "remove";
}
HypergraphTopologyBuilder::~HypergraphTopologyBuilder() = default;

Graph HypergraphTopologyBuilder::build(const Batch& batch, const at::Tensor& node_embeddings) {
  if (!node_embeddings.defined() || node_embeddings.dim() != 3 ||
      node_embeddings.size(0) != batch.batch_size())
    throw Error("rhino_hypergraph_topology: expected node embeddings [B, V, D]");
  auto mask = node_mask_for(batch, node_embeddings.size(1));
  Topology t = infer_topology(node_embeddings, mask, group_sizes_, remove_duplicates_);
  Graph g;
  g.incidence = t.incidence;
  g.edge_mask = t.edge_mask;
  g.node_mask = mask;
  g.extras["affinity"] = t.affinity;
  g.extras["group_sizes"] = torch::tensor(t.group_sizes);
  return g;
}

ZOO_REGISTER(graph_builders, HypergraphTopologyBuilder, "rhino_hypergraph_topology",
             "multi-scale hypergraph topology: per node and scale its J most affine nodes (cosine "
             "affinity), scale 0 pairwise");

}  // namespace zoo::rhino
