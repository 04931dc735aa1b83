#pragma once
#include <map>
#include <string>

#include "zoo/batch.h"
#include "zoo/component.h"
#include "zoo/prediction.h"

namespace zoo {

struct MetricResult {
  std::map<std::string, std::map<int, double>> per_horizon;  // name -> horizon frame -> value
  std::map<std::string, double> scalars;                     // name -> value
};

// Accumulates over batches; `result` may be called at any time.
class Metric : public Component {
 public:
  ~Metric() override;
  virtual void reset() = 0;
  virtual void add(const Prediction& prediction, const Batch& batch) = 0;
  virtual MetricResult result() const = 0;
};

}  // namespace zoo
