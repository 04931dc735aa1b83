#pragma once
// PiP (Song et al., "PiP: Planning-informed Trajectory Prediction for
// Autonomous Driving", ECCV 2020) on zoo's windows: the target's prediction
// conditioned on the future plan of a controllable vehicle (one neighbour
// slot), through the planning coupling module (the neighbours' and the
// plan's grids, each convolved, then pooled together) and the target
// fusion module (a fully convolutional encoder-decoder over the grid), then
// the maneuver-based decoder (maneuver_model.h). README.md, section "pip".
#include <map>
#include <memory>
#include <string>

#include <zoo/config.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

#include "maneuver_model.h"
#include "social_grid.h"

namespace zoo::baselines {

struct PipImpl;  // the torch module, defined in pip.cpp

class PipModel : public ManeuverModel {
 public:
  // Where the plan comes from: the planned vehicle's recorded future (the
  // paper's setting, a look-ahead), its constant-velocity roll-out (causal),
  // or no plan at all.
  enum class PlanSource { kGroundTruth, kConstantVelocity, kNone };

  explicit PipModel(const Config& config);
  // Registered: refuses a dataset without lane slots (layout "nearest").
  PipModel(const Config& config, const WindowSpec& window);
  static Schema schema();
  ~PipModel() override;

  std::shared_ptr<torch::nn::Module> module() override;
  std::map<std::string, std::string> check_exceptions() const override;
  std::map<std::string, std::string> notes() const override;

  // The plan the coupling module reads [B, S', 3]: the planned slot's
  // position at each coarse future step ((k+1) stride - 1 frames ahead),
  // target-centred over position_scale, and an observed flag; latest step
  // first (PiP's order); zeros where the slot or the step is not there.
  at::Tensor plan_features(const Batch& batch) const;

 protected:
  at::Tensor encode(const Batch& batch) override;
  ManeuverDecoder& decoder() override;

 private:
  PipModel(const Options& options);
  int64_t plan_slot_;
  PlanSource plan_source_;
  SocialGridOptions grid_;
  std::shared_ptr<PipImpl> net_;
};

}  // namespace zoo::baselines
