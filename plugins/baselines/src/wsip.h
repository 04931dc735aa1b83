#pragma once
// WSiP (Wang et al., "WSiP: Wave Superposition Inspired Pooling for Dynamic
// Interactions-Aware Trajectory Prediction", AAAI 2023) on zoo's windows:
// every vehicle on the grid is a wave, an amplitude and a phase computed
// from its history encoding; waves are pooled by superposition, locally
// along the road (a window of cells in the vehicle's lane) and globally
// across the lanes, in a Wave-MLP block (Tang et al., CVPR 2022) as the
// reference code does; the target's cell of the pooled grid and its own
// dynamics drive the maneuver-based decoder (maneuver_model.h). README.md,
// section "wsip".
#include <memory>

#include <ATen/core/Tensor.h>

#include <zoo/config.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

#include "maneuver_model.h"
#include "social_grid.h"

namespace zoo::baselines {

struct WsipImpl;  // the torch module, defined in wsip.cpp

class WsipModel : public ManeuverModel {
 public:
  explicit WsipModel(const Config& config);
  // Registered: refuses a dataset without lane slots (layout "nearest").
  WsipModel(const Config& config, const WindowSpec& window);
  static Schema schema();
  ~WsipModel() override;

  std::shared_ptr<torch::nn::Module> module() override;

  // Wave superposition (Wave-MLP's token mixing, which WSiP's pooling is):
  // waves z = A e^{i theta}, amplitude and phase [B, C, L, W], as the
  // channel pairs (A cos theta, A sin theta), summed over a window of cells
  // by a grouped convolution, weight [C, 2, kh, kw] (odd sizes, centred):
  // out_c(p) = sum_k K[c, 0, k] A_c(p + k) cos theta_c(p + k)
  //                + K[c, 1, k] A_c(p + k) sin theta_c(p + k)     [B, C, L, W]
  // Cells outside the grid count as no wave.
  static at::Tensor superpose(const at::Tensor& amplitude, const at::Tensor& phase,
                              const at::Tensor& weight);

 protected:
  at::Tensor encode(const Batch& batch) override;
  ManeuverDecoder& decoder() override;

 private:
  WsipModel(const Options& options);
  SocialGridOptions grid_;
  std::shared_ptr<WsipImpl> net_;
};

}  // namespace zoo::baselines
