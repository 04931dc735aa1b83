// The agent graph, the DGCN transition matrices and the diffusion terms.
#include <cmath>

#include <fmt/format.h>

#include <zoo/nn/small_bmm.h>
#include <zoo/registry.h>

#include "components.h"
#include "nets.h"

namespace zoo::giraffe {

torch::Tensor agent_adjacency(const Batch& batch, const GiraffeOptions& o) {
  auto [positions, seen] = last_positions(batch);
  return distance_adjacency(positions, batch.agent_mask & seen, o.graph_radius, o.graph_scale);
}

torch::Tensor distance_adjacency(const torch::Tensor& positions, const torch::Tensor& present,
                                 double radius, double scale) {
  const int64_t N = positions.size(1);
  auto d = (positions.unsqueeze(2) - positions.unsqueeze(1)).pow(2).sum(-1).sqrt();  // [B, N, N]
  auto eye = torch::eye(N, present.options()).unsqueeze(0);                          // [1, N, N]
  auto pair = present.unsqueeze(2) & present.unsqueeze(1) & ~eye & (d <= radius);    // [B, N, N]
  return torch::where(pair, torch::exp(-d / scale), torch::zeros({}, positions.options()));
}

std::pair<torch::Tensor, torch::Tensor> future_adjacency(const Batch& batch, double radius,
                                                         double scale) {
  const auto& f = batch.future;        // [B, N, F, 2]
  auto positions = f.transpose(1, 2);  // [B, F, N, 2]
  auto present = (batch.future_mask & batch.agent_mask.unsqueeze(-1)).transpose(1, 2);  // [B, F, N]
  const int64_t B = f.size(0), N = f.size(1), F = f.size(2);
  auto a = distance_adjacency(positions.reshape({B * F, N, 2}), present.reshape({B * F, N}), radius,
                              scale)
               .view({B, F, N, N});
  auto both = (present.unsqueeze(3) & present.unsqueeze(2)).to(f.scalar_type());  // [B, F, N, N]
  auto count = both.sum(1);                                                       // [B, N, N]
  auto eye = torch::eye(N, batch.agent_mask.options()).unsqueeze(0);
  auto valid = (count > 0) & ~eye;  // [B, N, N]
  return {a.sum(1) / count.clamp_min(1.0), valid};
}

std::pair<torch::Tensor, torch::Tensor> transition_matrices(const torch::Tensor& adjacency) {
  auto normalise = [](const torch::Tensor& a) {  // D^-1 a, a [B, V, V]
    auto degree = a.sum(-1, true);               // [B, V, 1]
    return torch::where(degree > 0, a / degree.clamp_min(1e-12), torch::zeros_like(a));
  };
  return {normalise(adjacency), normalise(adjacency.transpose(1, 2))};
}

std::vector<torch::Tensor> diffusion_terms(const torch::Tensor& x, const torch::Tensor& p,
                                           int64_t order, bool chebyshev) {
  std::vector<torch::Tensor> terms{x};  // each [B, V, C]
  for (int64_t k = 1; k <= order; ++k) {
    auto next = zoo::nn::small_bmm(p, terms.back());  // [B, V, V] x [B, V, C]
    if (chebyshev && k >= 2) next = 2.0 * next - terms[k - 2];
    terms.push_back(next);
  }
  return terms;
}

AgentGraphBuilder::AgentGraphBuilder(const Config& config) {
  const GiraffeOptions o = parse_options(config, AgentGraphBuilder::schema());
  radius_ = o.graph_radius;
  scale_ = o.graph_scale;
}
AgentGraphBuilder::~AgentGraphBuilder() = default;

Graph AgentGraphBuilder::build(const Batch& batch, const at::Tensor&) {
  auto [positions, seen] = last_positions(batch);
  Graph g;
  g.node_mask = batch.agent_mask & seen;                                      // [B, N]
  g.adjacency = distance_adjacency(positions, g.node_mask, radius_, scale_);  // [B, N, N]
  auto [forward, backward] = transition_matrices(g.adjacency);
  g.extras["forward"] = forward;    // [B, N, N] P_f
  g.extras["backward"] = backward;  // [B, N, N] P_b
  return g;
}

ZOO_REGISTER(graph_builders, AgentGraphBuilder, "giraffe_agent_graph",
             "agent graph: exp(-d / graph_scale) among present agents within graph_radius, with "
             "the DGCN transition matrices");

}  // namespace zoo::giraffe
