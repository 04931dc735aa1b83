#pragma once
#include "zoo/batch.h"
#include "zoo/component.h"
#include "zoo/graph.h"

namespace zoo {

// Makes a Graph from a batch and, for learned topologies, node embeddings
// (undefined when the builder does not need them).
class GraphBuilder : public Component {
 public:
  ~GraphBuilder() override;
  virtual Graph build(const Batch& batch, const at::Tensor& node_embeddings) = 0;
};

}  // namespace zoo
