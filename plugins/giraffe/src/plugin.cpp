// The giraffe plugin: GIRAFFE's agent graph, DGCN encoder, decoder and model.
#include <zoo/plugin.h>

#include "components.h"

namespace {

template <class T>
auto factory() {
  return [](const zoo::Config& config, const zoo::BuildContext&) {
    return std::make_unique<T>(config);
  };
}

void register_components(zoo::Registries& r) {
  using namespace zoo::giraffe;
  r.graph_builders.add("giraffe_agent_graph", factory<AgentGraphBuilder>(),
                       "agent graph: exp(-d / graph_scale) among present agents within "
                       "graph_radius, with the DGCN transition matrices",
                       agent_graph_schema());
  r.graph_builders.add("giraffe_behavior_graph", factory<BehaviorGraphBuilder>(),
                       "Agent-Behavior graph: A^b = A^a (x) Lambda over agent x L/K/R nodes, "
                       "infeasible behaviours isolated",
                       behavior_graph_schema());
  r.encoders.add("giraffe_diffusion_conv", factory<DiffusionConvEncoder>(),
                 "one DGCN layer over a graph's adjacency and node features (Graph::features)",
                 diffusion_conv_schema());
  r.encoders.add("giraffe_dgcn", factory<DgcnEncoder>(),
                 "GIRAFFE's DGCN interaction encoder: history GRU, observed and future branches",
                 dgcn_schema());
  r.generators.add("giraffe_decoder", factory<GiraffeGenerator>(),
                   "GIRAFFE's intention predictor (masked L/K/R) and multi-modal Gaussian decoder",
                   decoder_schema());
  r.models.add(
      "giraffe",
      [](const zoo::Config& config, const zoo::BuildContext& context) {
        return std::make_unique<GiraffeModel>(config, context.window);
      },
      "GIRAFFE: DGCN interaction encoder, intention predictor, multi-modal decoder",
      model_schema());
}

}  // namespace

ZOO_PLUGIN("giraffe", "0.1.0", "GIRAFFE: graph-based multi-modal trajectory predictor",
           register_components)
