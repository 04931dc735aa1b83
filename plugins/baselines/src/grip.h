#pragma once
// GripModel ("grip"): GRIP of Li et al. (ITSC 2019, and GRIP++ 2019).
// Every agent of the window is a node of a graph that links vehicles
// closer than `neighbor_distance`; graph-convolution blocks (a graph
// operation over hop-k neighbours, then a temporal convolution) turn the
// history into per-agent features, and a GRU encoder-decoder rolls out
// every agent's future. The torch module lives in grip.cpp.
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <zoo/config.h>
#include <zoo/model.h>
#include <zoo/nn/rollout.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

#include "frame_stride.h"

namespace zoo::baselines {

struct GripImpl;  // the torch module, defined in grip.cpp

class GripModel : public Model {
 public:
  // Keys: README.md, section "grip".
  // `window` gives N (the importance weights are per slot pair).
  GripModel(const Config& config, const WindowSpec& window);
  static Schema schema();
  ~GripModel() override;

  std::string name() const override { return "grip"; }
  Prediction predict(const Batch& batch, const PredictOptions& options) override;
  LossTerms loss(const Batch& batch) override;
  bool trainable() const override { return true; }
  std::map<std::string, std::string> notes() const override {
    return {{"point", "the regressed trajectory (one mode)"}};
  }
  std::shared_ptr<torch::nn::Module> module() override;

  // The hop-k graph operators [B, K + 1, N, N] of each window: slot pairs
  // (both observed) at most `max_hop` links apart, where a link joins two
  // vehicles closer than `distance` m at their last observed frames;
  // D^-1/2 A D^-1/2 of that reachability (self included), split by the
  // exact hop count k = 0..K. Absent or never observed slots: all zero.
  static at::Tensor hop_operators(const Batch& batch, double distance, int64_t max_hop);

 private:
  // Every agent's future [B, N, F, 2] (metres, window frame).
  at::Tensor forward(const Batch& batch);

  double neighbor_distance_;
  int64_t max_hop_;
  bool all_agents_;               // loss_agents = "all"
  double position_scale_;         // metres per network unit
  zoo::nn::FutureAnchor anchor_;  // where the decoded displacements start
  FrameStride stride_;
  std::shared_ptr<GripImpl> net_;
};

}  // namespace zoo::baselines
