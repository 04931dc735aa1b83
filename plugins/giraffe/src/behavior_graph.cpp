// The Agent-Behavior graph (paper §3.2): one node per agent i and lateral
// behaviour m in {L, K, R}, features v_{i,m} = [H~_i; m^_{i,m}; x^{m,i}]
// supplied by the caller, adjacency A^b = A^a (x) Lambda (Kronecker product
// of the agent graph and the behaviour relation), infeasible behaviours kept
// as nodes but isolated.
#include <fmt/format.h>

#include <zoo/error.h>
#include <zoo/registry.h>

#include "components.h"
#include "nets.h"

namespace zoo::giraffe {

// Lambda [3, 3]: "full" relates every behaviour of agent i to every
// behaviour of agent j; "same" only L-L, K-K and R-R.
BehaviorGraphBuilder::BehaviorGraphBuilder(const Config& config) {
  const Options o(config, BehaviorGraphBuilder::schema());
  radius_ = o.number("graph_radius");
  scale_ = o.number("graph_scale");
  full_ = o.choice("behavior_relation") == "full";
}
BehaviorGraphBuilder::~BehaviorGraphBuilder() = default;

Graph BehaviorGraphBuilder::build(const Batch& batch, const at::Tensor& node_features) {
  const int64_t B = batch.batch_size(), N = batch.history.size(1), M = kNumManeuvers;
  if (!node_features.defined() || node_features.dim() != 4 || node_features.size(0) != B ||
      node_features.size(1) != N || node_features.size(2) != M) {
    throw Error(
        fmt::format("giraffe_behavior_graph: expected node features [B={}, N={}, 3, D] "
                    "([H~_i; m^_im; x^mi] per agent and behaviour)",
                    B, N));
  }
  auto [positions, seen] = last_positions(batch);
  auto agents = batch.agent_mask & seen;                            // [B, N]
  auto a = distance_adjacency(positions, agents, radius_, scale_);  // [B, N, N] A^a
  auto lambda = full_ ? torch::ones({M, M}, a.options()) : torch::eye(M, a.options());  // [3, 3]
  // A^b[b, i*3+m, j*3+n] = A^a[b, i, j] * Lambda[m, n]
  auto kron = (a.view({B, N, 1, N, 1}) * lambda.view({1, 1, M, 1, M})).reshape({B, N * M, N * M});
  auto nodes = (agents.unsqueeze(-1) & batch.lane_feasible).reshape({B, N * M});  // [B, 3N]
  auto keep = (nodes.unsqueeze(2) & nodes.unsqueeze(1)).to(kron.scalar_type());   // [B, 3N, 3N]
  Graph g;
  g.adjacency = kron * keep;  // infeasible behaviour nodes: no edges
  g.node_mask = nodes;
  g.features = node_features.reshape({B, N * M, node_features.size(3)});  // [B, 3N, D]
  g.extras["agent_adjacency"] = a;
  return g;
}

torch::Tensor behavior_features(const torch::Tensor& h, const torch::Tensor& mode_prob,
                                const torch::Tensor& modes, const Batch& batch,
                                const GiraffeOptions& o) {
  const int64_t B = h.size(0), N = h.size(1), M = modes.size(2), F = modes.size(3);
  auto [last, seen] = last_positions(batch);
  auto keep = (batch.agent_mask & seen).to(h.scalar_type()).view({B, N, 1, 1, 1});
  auto x = (modes - last.view({B, N, 1, 1, 2})) * keep / o.position_scale;  // [B, N, 3, F, 2]
  return torch::cat({h.unsqueeze(2).expand({B, N, M, h.size(2)}), mode_prob.unsqueeze(-1),
                     x.reshape({B, N, M, 2 * F})},
                    -1);  // [B, N, 3, D + 1 + 2F]
}

ZOO_REGISTER(graph_builders, BehaviorGraphBuilder, "giraffe_behavior_graph",
             "Agent-Behavior graph: A^b = A^a (x) Lambda over agent x L/K/R nodes, infeasible "
             "behaviours isolated");

}  // namespace zoo::giraffe
