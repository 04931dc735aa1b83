#pragma once
// SocialLstmModel: the grid-based LSTM baselines of Deo & Trivedi (2018),
// registered twice with different defaults:
//   "slstm"  S-LSTM, fully connected social pooling, one Gaussian future;
//   "cslstm" CS-LSTM, convolutional social pooling and the maneuver-based
//            decoder (3 lateral x 2 longitudinal classes, a Gaussian future
//            for each).
// Both predict the target (slot 0) only. The torch module lives in
// social_lstm.cpp so that this header stays free of torch.
#include <cstdint>
#include <memory>
#include <string>

#include <zoo/config.h>
#include <zoo/model.h>
#include <zoo/nn/rollout.h>
#include <zoo/schema.h>

#include "frame_stride.h"
#include "social_grid.h"

namespace zoo::baselines {

struct SocialLstmImpl;  // the torch module, defined in social_lstm.cpp

class SocialLstmModel : public Model {
 public:
  enum class Kind { SLstm, CsLstm };
  // Keys: README.md, section "slstm and cslstm".
  SocialLstmModel(const Config& config, Kind kind);
  static Schema schema(Kind kind);
  ~SocialLstmModel() override;

  std::string name() const override { return name_; }
  Prediction predict(const Batch& batch, const PredictOptions& options) override;
  LossTerms loss(const Batch& batch) override;
  bool trainable() const override { return true; }
  bool begin_epoch(int64_t epoch) override;
  // Early stopping waits for the NLL epochs.
  int64_t final_objective_epoch() const override { return pretrain_epochs_; }
  std::map<std::string, std::string> notes() const override;
  std::shared_ptr<torch::nn::Module> module() override;

  // The longitudinal maneuver of each window's target [B] int64: 1
  // (braking) where its mean speed over the observed future is below
  // `braking_ratio` times its mean speed over the observed history, else 0.
  static at::Tensor longitudinal_maneuver(const Batch& batch, double braking_ratio = 0.8);

 private:
  std::string name_;
  bool maneuvers_;                // the maneuver-based decoder (6 modes) or one mode
  int64_t pretrain_epochs_;       // MSE epochs before the NLL
  bool nll_ = false;              // the objective of the current epoch
  double position_scale_;         // metres per network unit
  double velocity_scale_;         // m/s per network unit (velocity_input only)
  zoo::nn::FutureAnchor anchor_;  // where the decoded positions start
  FrameStride stride_;            // frames of the data per network step
  SocialGridOptions grid_;
  std::shared_ptr<SocialLstmImpl> net_;
};

}  // namespace zoo::baselines
