#pragma once
// GaVa (Liao et al., "Human Observation-Inspired Trajectory Prediction for
// Autonomous Driving in Mixed-Autonomy Traffic Environments", ICRA 2024) on
// zoo's windows, as far as the paper's text establishes it, the rest from
// the same authors' public HLTP code (README.md, section "gava"): an
// adaptive visual sector (which band of the grid a driver watches depends
// on its speed), a multi-head attention of the target over its neighbours
// whose logits are biased by the sector (log weight), keys and values that
// carry each neighbour's relative state, a gate and add & norm, then the
// maneuver-based decoder (maneuver_model.h).
#include <memory>
#include <vector>

#include <zoo/config.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

#include "maneuver_model.h"
#include "social_grid.h"

namespace zoo::baselines {

struct GavaImpl;  // the torch module, defined in gava.cpp

struct VisualSector {
  double near_speed = 9.144;  // m/s (30 ft/s): below it the near band is watched
  double far_speed = 18.288;  // m/s (60 ft/s): from it the far band
  // Bands of grid rows ahead or behind (|row - target row|), inclusive:
  // near, middle, far.
  std::vector<int64_t> bands{0, 2, 2, 4, 4, 6};
  double outside_weight = 0.2;  // attention weight of a neighbour outside the band
};

class GavaModel : public ManeuverModel {
 public:
  explicit GavaModel(const Config& config);
  // Registered: refuses a dataset without lane slots (layout "nearest").
  GavaModel(const Config& config, const WindowSpec& window);
  static Schema schema();
  ~GavaModel() override;

  std::shared_ptr<torch::nn::Module> module() override;

  // The sector weight of every slot [B, N]: 1 for a neighbour in the band
  // that the target's speed (at its last observed frame) selects, the
  // outside weight for the others, 0 for the target, absent slots and
  // slots off the grid (cells [B, N] from social_grid_cells).
  static at::Tensor sector_weights(const Batch& batch, const at::Tensor& cells,
                                   const VisualSector& sector, int64_t grid_length);

 protected:
  at::Tensor encode(const Batch& batch) override;
  ManeuverDecoder& decoder() override;

 private:
  GavaModel(const Options& options);
  SocialGridOptions grid_;
  VisualSector sector_;
  std::shared_ptr<GavaImpl> net_;
};

}  // namespace zoo::baselines
