// The giraffe plugin: GIRAFFE's agent graph, DGCN encoder, decoder and model.
#include <zoo/plugin.h>
#include <zoo/registry.h>

#include "components.h"

namespace {

void register_components(zoo::Registries& r) {
  using namespace zoo::giraffe;
  using zoo::add_component;
  add_component<AgentGraphBuilder>(r.graph_builders, "giraffe_agent_graph",
                                   "agent graph: exp(-d / graph_scale) among present agents "
                                   "within graph_radius, with the DGCN transition matrices");
  add_component<BehaviorGraphBuilder>(r.graph_builders, "giraffe_behavior_graph",
                                      "Agent-Behavior graph: A^b = A^a (x) Lambda over agent x "
                                      "L/K/R nodes, infeasible behaviours isolated");
  add_component<DiffusionConvEncoder>(
      r.encoders, "giraffe_diffusion_conv",
      "one DGCN layer over a graph's adjacency and node features (Graph::features)");
  add_component<DgcnEncoder>(
      r.encoders, "giraffe_dgcn",
      "GIRAFFE's DGCN interaction encoder: history GRU, observed and future branches");
  add_component<GiraffeGenerator>(
      r.generators, "giraffe_decoder",
      "GIRAFFE's intention predictor (masked L/K/R) and multi-modal Gaussian decoder");
  add_component<GiraffeModel>(
      r.models, "giraffe",
      "GIRAFFE: DGCN interaction encoder, intention predictor, multi-modal decoder");
}

}  // namespace

ZOO_PLUGIN("giraffe", "0.1.0", "GIRAFFE: graph-based multi-modal trajectory predictor",
           register_components)
