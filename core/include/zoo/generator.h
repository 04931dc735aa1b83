#pragma once
#include "zoo/batch.h"
#include "zoo/component.h"
#include "zoo/prediction.h"

namespace zoo {

// A torch module from node embeddings to a Prediction, plus its loss terms.
class Generator : public Component {
 public:
  ~Generator() override;
  virtual Prediction generate(const at::Tensor& embeddings, const Batch& batch) = 0;
  virtual LossTerms loss(const Prediction& prediction, const Batch& batch) = 0;
};

}  // namespace zoo
