#pragma once
// STDAN (Chen et al., "Intention-aware vehicle trajectory prediction based
// on spatial-temporal dynamic attention network for Internet of Vehicles",
// IEEE T-ITS 2022) on zoo's windows: every history step of the target
// attends to its grid neighbours' encodings at that step (spatial
// multi-head attention, absent cells masked), a gated linear unit and add &
// norm fuse it into the target's sequence, the fused sequence attends to
// itself (temporal attention, a second gate and add & norm), and its last
// step drives the lateral / longitudinal intention heads and the
// maneuver-based decoder (maneuver_model.h). README.md, section "stdan".
#include <memory>

#include <zoo/config.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

#include "maneuver_model.h"
#include "social_grid.h"

namespace zoo::baselines {

struct StdanImpl;  // the torch module, defined in stdan.cpp

class StdanModel : public ManeuverModel {
 public:
  explicit StdanModel(const Config& config);
  // Registered: refuses a dataset without lane slots (layout "nearest").
  StdanModel(const Config& config, const WindowSpec& window);
  static Schema schema();
  ~StdanModel() override;

  std::shared_ptr<torch::nn::Module> module() override;

 protected:
  at::Tensor encode(const Batch& batch) override;
  ManeuverDecoder& decoder() override;

 private:
  StdanModel(const Options& options);
  SocialGridOptions grid_;
  std::shared_ptr<StdanImpl> net_;
};

}  // namespace zoo::baselines
