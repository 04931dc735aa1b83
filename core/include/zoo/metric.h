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
  // Whether add() reads only the target's (slot 0's) prediction. Then zoo
  // eval and zoo run let models skip the other slots
  // (PredictOptions::target_only); a metric of all agents returns false.
  virtual bool reads_target_only() const { return true; }
};

}  // namespace zoo
