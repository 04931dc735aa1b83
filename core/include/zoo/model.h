#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "zoo/batch.h"
#include "zoo/component.h"
#include "zoo/prediction.h"

namespace zoo {

struct PredictOptions {
  int64_t samples = 0;  // K for generators; 0 = the model's configured default
  // Keep autograd through predict (a stage being fine-tuned by the model
  // that holds it); off, predict runs under no_grad in eval mode.
  bool keep_grad = false;
  // Only the target (slot 0) need be predicted: what every built-in metric
  // reads (zoo eval and zoo run set it when every metric of the run says
  // Metric::reads_target_only). The target's prediction is the same either
  // way; the other slots may then be zeros. Interaction models still encode
  // every agent; a model that gains nothing from it may ignore it.
  bool target_only = false;
};

// A predictor: wires its builders, encoders and generators from its config
// table. A model may hold another model as a stage (RHINO holds GIRAFFE).
class Model : public Component {
 public:
  ~Model() override;
  virtual std::string name() const = 0;
  virtual Prediction predict(const Batch& batch, const PredictOptions& options) = 0;
  // Loss terms for one training step; "total" is what the trainer optimises.
  // Models without parameters keep the default, which throws.
  virtual LossTerms loss(const Batch& batch);
  virtual bool trainable() const { return false; }
  // Called by the trainer before each training epoch (0-based; also before
  // the epoch a resumed run continues). A model whose objective changes
  // during training (CS-LSTM: MSE pre-training, then NLL) switches here,
  // as a function of `epoch` alone so that a resumed run switches the same
  // way. It returns true when this epoch's loss is not comparable with the
  // previous epoch's: the trainer then starts its choice of best.pt afresh.
  virtual bool begin_epoch(int64_t epoch) {
    (void)epoch;
    return false;
  }
  // The first epoch (0-based) of the model's last objective: early
  // stopping (TrainOptions::patience) waits for it, so that a pre-training
  // phase never ends the training.
  virtual int64_t final_objective_epoch() const { return 0; }
  // How this model's predictions are made, where a result needs saying so
  // (e.g. {"latent": "posterior"} for RHINO's Z); written into every
  // metrics.json as "model_notes" and shown in the reports.
  virtual std::map<std::string, std::string> notes() const { return {}; }
  // Properties of the conformance check (`zoo check`, DESIGN §8) that this
  // model breaks on purpose, by the check's property name ("causality",
  // "masked slots", "batch size", "determinism", "save/load", "edge
  // scenes", "gradients", "prediction"), each with the reason its README
  // gives. zoo check reports such a property as an exception with the
  // reason and the measured number instead of failing. Empty: every
  // property must pass.
  virtual std::map<std::string, std::string> check_exceptions() const { return {}; }
  // The extras (Prediction::extras, zoo::extras keys) predict() fills, each
  // with its shape after [B, N]: what a model holding this one as a stage
  // sizes itself by (GIRAFFE: behavior_features [3, D']), without running it.
  virtual std::map<std::string, std::vector<int64_t>> offered_extras() const { return {}; }
};

}  // namespace zoo
