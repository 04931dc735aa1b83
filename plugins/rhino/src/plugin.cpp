// The rhino plugin: RHINO's topology builder, hypergraph encoder and model.
#include <zoo/plugin.h>

#include "components.h"

namespace {

void register_components(zoo::Registries& r) {
  using namespace zoo::rhino;
  r.graph_builders.add(
      "rhino_hypergraph_topology",
      [](const zoo::Config& c, const zoo::BuildContext&) {
        return std::make_unique<HypergraphTopologyBuilder>(c);
      },
      "multi-scale hypergraph topology: per node and scale its J most affine nodes "
      "(cosine affinity), scale 0 pairwise",
      topology_schema());
  r.encoders.add(
      "rhino_hypergraph_encoder",
      [](const zoo::Config& c, const zoo::BuildContext&) {
        return std::make_unique<HypergraphEncoder>(c);
      },
      "hypergraph relational encoder: node-to-hyperedge (strength, Gumbel categories), "
      "hyperedge-to-node, scales concatenated",
      hypergraph_encoder_schema());
  r.models.add(
      "rhino",
      [](const zoo::Config& c, const zoo::BuildContext& context) {
        return std::make_unique<RhinoModel>(c, context);
      },
      "RHINO: hypergraph relational reasoning over GIRAFFE's L/K/R candidates, CVAE, "
      "two-stage residual motion generator (K samples)",
      model_schema());
}

}  // namespace

ZOO_PLUGIN("rhino", "0.1.0", "RHINO: hypergraph-based multi-modal motion generator",
           register_components)
