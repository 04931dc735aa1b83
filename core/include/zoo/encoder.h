#pragma once
#include "zoo/batch.h"
#include "zoo/component.h"
#include "zoo/graph.h"

namespace zoo {

// A torch module from a batch (and a graph, may be null) to node embeddings.
class Encoder : public Component {
 public:
  ~Encoder() override;
  virtual at::Tensor encode(const Batch& batch, const Graph* graph) = 0;
  // The width of encode()'s last dimension, so that a model can size what
  // follows; 0 when it is not known before encoding.
  virtual int64_t out_features() const { return 0; }
};

}  // namespace zoo
