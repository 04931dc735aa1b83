#pragma once
// SocialLstmModel: the grid-based LSTM baselines of Deo & Trivedi (2018),
// registered twice with different defaults:
//   "slstm"  S-LSTM, fully connected social pooling, one Gaussian future;
//   "cslstm" CS-LSTM, convolutional social pooling and the maneuver-based
//            decoder (3 lateral x 2 longitudinal classes, a Gaussian future
//            for each).
// Both predict the target (slot 0) only. S-LSTM pools on the lane grid
// (layout "lanes") or on the metric occupancy grid of Alahi et al. around
// the target (`grid = "metric"`, the default of the layout "nearest");
// CS-LSTM reads the lane grid and lane-change maneuvers, and refuses other
// layouts. The torch module lives in social_lstm.cpp so that this header
// stays free of torch.
#include <memory>

#include <zoo/config.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

#include "maneuver_model.h"
#include "social_grid.h"

namespace zoo::baselines {

struct SocialLstmImpl;  // the torch module, defined in social_lstm.cpp

class SocialLstmModel : public ManeuverModel {
 public:
  enum class Kind { SLstm, CsLstm };
  // Keys: README.md, section "slstm and cslstm".
  SocialLstmModel(const Config& config, Kind kind, const WindowSpec& window);
  static Schema schema(Kind kind);
  ~SocialLstmModel() override;

  std::shared_ptr<torch::nn::Module> module() override;

 protected:
  at::Tensor encode(const Batch& batch) override;
  ManeuverDecoder& decoder() override;

 private:
  SocialLstmModel(const Options& options, Kind kind, const WindowSpec& window);
  SocialGridOptions grid_;
  bool metric_ = false;  // the metric grid (metric_) instead of the lane grid
  MetricGridOptions metric_grid_;
  std::shared_ptr<SocialLstmImpl> net_;
};

// S-LSTM and CS-LSTM as classes of their own, for zoo::add_component.
class SLstmModel : public SocialLstmModel {
 public:
  SLstmModel(const Config& config, const WindowSpec& window)
      : SocialLstmModel(config, Kind::SLstm, window) {}
  static Schema schema() { return SocialLstmModel::schema(Kind::SLstm); }
};
class CsLstmModel : public SocialLstmModel {
 public:
  CsLstmModel(const Config& config, const WindowSpec& window)
      : SocialLstmModel(config, Kind::CsLstm, window) {}
  static Schema schema() { return SocialLstmModel::schema(Kind::CsLstm); }
};

}  // namespace zoo::baselines
