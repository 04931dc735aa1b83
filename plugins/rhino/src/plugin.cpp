// The rhino plugin: RHINO's topology builder, hypergraph encoder and model.
#include <zoo/plugin.h>
#include <zoo/registry.h>

#include "components.h"

namespace {

void register_components(zoo::Registries& r) {
  using namespace zoo::rhino;
  using zoo::add_component;
  add_component<HypergraphTopologyBuilder>(
      r.graph_builders, "rhino_hypergraph_topology",
      "multi-scale hypergraph topology: per node and scale its J most affine nodes (cosine "
      "affinity), scale 0 pairwise");
  add_component<HypergraphEncoder>(
      r.encoders, "rhino_hypergraph_encoder",
      "hypergraph relational encoder: node-to-hyperedge (strength, Gumbel categories), "
      "hyperedge-to-node, scales concatenated");
  add_component<RhinoModel>(r.models, "rhino",
                            "RHINO: hypergraph relational reasoning over GIRAFFE's L/K/R "
                            "candidates, CVAE, two-stage residual motion generator (K samples)");
}

}  // namespace

ZOO_PLUGIN("rhino", "0.1.0", "RHINO: hypergraph-based multi-modal motion generator",
           register_components)
