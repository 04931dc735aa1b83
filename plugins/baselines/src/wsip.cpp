#include "wsip.h"

#include <fmt/format.h>
#include <torch/torch.h>
#include <zoo/registry.h>

#include "maneuver_parts.h"

namespace zoo::baselines {

namespace {

struct WsipOptions {
  int64_t channels = 5;
  int64_t embedding = 32;
  int64_t encoder_hidden = 64;
  int64_t dynamics_embedding = 32;
  int64_t local_window = 7;  // cells along the road the local pooling sums over
  int64_t wave_blocks = 1;
  int64_t mlp_ratio = 4;
  int64_t code_width() const { return encoder_hidden + dynamics_embedding; }
};

torch::nn::Conv2d conv1x1(int64_t in, int64_t out, bool bias) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 1).bias(bias));
}

// The grouped convolution that superposes each channel's wave over a window.
torch::nn::Conv2d mixing(int64_t C, torch::ExpandingArray<2> kernel) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(2 * C, C, kernel).groups(C).bias(false));
}

// The phase-aware token mixing of Wave-MLP over the grid: a wave per cell
// and channel for each of the two poolings (local: along the road;
// global: across every lane), a per-cell channel path, the three
// reweighted by a softmax from their mean (Tang et al., CVPR 2022).
struct WaveMixingImpl : torch::nn::Module {
  WaveMixingImpl(int64_t C, int64_t local_window, int64_t lanes)
      : local_phase(register_module("local_phase", conv1x1(C, C, true))),
        global_phase(register_module("global_phase", conv1x1(C, C, true))),
        local_phase_norm(register_module("local_phase_norm", torch::nn::BatchNorm2d(C))),
        global_phase_norm(register_module("global_phase_norm", torch::nn::BatchNorm2d(C))),
        local_amplitude(register_module("local_amplitude", conv1x1(C, C, false))),
        global_amplitude(register_module("global_amplitude", conv1x1(C, C, false))),
        local(register_module("local_mix", mixing(C, {local_window, 1}))),
        global(register_module("global_mix", mixing(C, {1, lanes}))),
        channel(register_module("channel", conv1x1(C, C, false))),
        reweight1(register_module("reweight1", torch::nn::Linear(C, std::max<int64_t>(C / 4, 1)))),
        reweight2(
            register_module("reweight2", torch::nn::Linear(std::max<int64_t>(C / 4, 1), 3 * C))),
        project(register_module("project", conv1x1(C, C, true))) {}

  // x [B, C, L, W] -> [B, C, L, W]
  torch::Tensor forward(const torch::Tensor& x) {
    const int64_t B = x.size(0), C = x.size(1);
    auto theta_l = torch::relu(local_phase_norm(local_phase(x)));
    auto theta_g = torch::relu(global_phase_norm(global_phase(x)));
    auto l = WsipModel::superpose(local_amplitude(x), theta_l, local->weight);    // [B, C, L, W]
    auto g = WsipModel::superpose(global_amplitude(x), theta_g, global->weight);  // [B, C, L, W]
    auto c = channel(x);
    auto mean = (l + g + c).mean({2, 3});  // [B, C]
    auto a = torch::softmax(reweight2(torch::gelu(reweight1(mean))).view({B, C, 3}), -1);
    auto w = [&](int64_t i) { return a.select(-1, i).view({B, C, 1, 1}); };
    return project(l * w(0) + g * w(1) + c * w(2));
  }

  torch::nn::Conv2d local_phase, global_phase;
  torch::nn::BatchNorm2d local_phase_norm, global_phase_norm;
  // Not "local" / "global": a checkpoint is a TorchScript archive, where
  // "global" is a keyword.
  torch::nn::Conv2d local_amplitude, global_amplitude, local, global, channel;
  torch::nn::Linear reweight1, reweight2;
  torch::nn::Conv2d project;
};
TORCH_MODULE(WaveMixing);

// x + mixing(norm(x)), then x + mlp(norm(x)) (Wave-MLP's block, WSiP's pooling).
struct WaveBlockImpl : torch::nn::Module {
  WaveBlockImpl(int64_t C, int64_t local_window, int64_t lanes, int64_t ratio)
      : norm1(register_module("norm1", torch::nn::BatchNorm2d(C))),
        mix(register_module("mix", WaveMixing(C, local_window, lanes))),
        norm2(register_module("norm2", torch::nn::BatchNorm2d(C))),
        expand(register_module("expand", conv1x1(C, ratio * C, true))),
        shrink(register_module("shrink", conv1x1(ratio * C, C, true))) {}

  torch::Tensor forward(torch::Tensor x) {
    x = x + mix(norm1(x));
    return x + shrink(torch::gelu(expand(norm2(x))));
  }

  torch::nn::BatchNorm2d norm1;
  WaveMixing mix;
  torch::nn::BatchNorm2d norm2;
  torch::nn::Conv2d expand, shrink;
};
TORCH_MODULE(WaveBlock);

constexpr int64_t kLanes = 3;

}  // namespace

struct WsipImpl : torch::nn::Module {
  WsipImpl(const WsipOptions& o, const ManeuverDecoderOptions& d)
      : options(o),
        history(*this, o.channels, o.embedding, o.encoder_hidden),
        dynamics(
            register_module("dynamics", torch::nn::Linear(o.encoder_hidden, o.dynamics_embedding))),
        decoder(*this, d) {
    for (int64_t i = 0; i < o.wave_blocks; ++i)
      blocks.push_back(
          register_module(fmt::format("wave{}", i + 1),
                          WaveBlock(o.encoder_hidden, o.local_window, kLanes, o.mlp_ratio)));
  }

  WsipOptions options;
  HistoryEncoder history;
  torch::nn::Linear dynamics;
  ManeuverDecoder decoder;
  std::vector<WaveBlock> blocks;
};

at::Tensor WsipModel::superpose(const at::Tensor& amplitude, const at::Tensor& phase,
                                const at::Tensor& weight) {
  const int64_t C = amplitude.size(1);
  // (A cos, A sin) of channel c at channels 2c, 2c + 1: the group of output c.
  auto waves = torch::stack({amplitude * torch::cos(phase), amplitude * torch::sin(phase)}, 2)
                   .flatten(1, 2);  // [B, 2C, L, W]
  const int64_t pad_h = weight.size(2) / 2, pad_w = weight.size(3) / 2;
  return torch::conv2d(waves, weight, {}, 1, {pad_h, pad_w}, 1, C);
}

Schema WsipModel::schema() {
  return Schema()
      .integer("embedding", 32, 1, 4096, "input embedding width")
      .integer("encoder_hidden", 64, 1, 4096,
               "history encoder LSTM (target and neighbours); the waves' channels")
      .integer("dynamics_embedding", 32, 1, 4096,
               "the target's own encoding after its linear layer")
      .integer("local_window", 7, 1, 101, "cells along the road the local pooling superposes (odd)")
      .integer("wave_blocks", 1, 1, 32, "wave pooling blocks, one after the other")
      .integer("mlp_ratio", 4, 1, 16, "hidden width of each block's channel MLP, in channels")
      .extend(social_grid_schema())
      .extend(decoder_schema(true))
      .extend(input_schema());
}

WsipModel::WsipModel(const Config& config) : WsipModel(Options(config, schema())) {}

WsipModel::WsipModel(const Config& config, const WindowSpec& window)
    : WsipModel((window.require_lane_slots("wsip"), Options(config, schema()))) {}

WsipModel::WsipModel(const Options& in)
    : ManeuverModel("wsip", in), grid_(social_grid_options(in)) {
  WsipOptions o;
  o.channels = input_channels();
  o.embedding = in.integer("embedding");
  o.encoder_hidden = in.integer("encoder_hidden");
  o.dynamics_embedding = in.integer("dynamics_embedding");
  o.local_window = in.integer("local_window");
  o.wave_blocks = in.integer("wave_blocks");
  o.mlp_ratio = in.integer("mlp_ratio");
  if (o.local_window % 2 == 0)
    in.config().fail("local_window",
                     fmt::format("expected an odd integer (a window centred on the cell), got {}",
                                 o.local_window));
  net_ = std::make_shared<WsipImpl>(o, ManeuverDecoderOptions::from(in, o.code_width()));
}

WsipModel::~WsipModel() = default;

std::shared_ptr<torch::nn::Module> WsipModel::module() {
  return net_;
}

ManeuverDecoder& WsipModel::decoder() {
  return net_->decoder;
}

at::Tensor WsipModel::encode(const Batch& batch) {
  const int64_t L = grid_.length, row = target_row(L);
  auto cells = social_grid_cells(batch, grid_);                                 // [B, N]
  auto all = net_->history.slots(input_features(batch), encoded_slots(cells));  // [B, N, H]
  // The target's own encoding at its centre cell, as the reference code does.
  auto x = social_tensor(all, cells_with_target(cells, L), L);  // [B, H, L, 3]
  for (auto& block : net_->blocks)
    x = block(x);
  auto pooled = x.select(3, 1).select(2, row);  // [B, H]: the target's cell
  return torch::cat({pooled, leaky(net_->dynamics(all.select(1, 0)))}, -1);  // [B, H + dyn]
}

ZOO_REGISTER(
    models, WsipModel, "wsip",
    "WSiP: vehicles as waves, local and global wave-superposition pooling, maneuver decoder");

}  // namespace zoo::baselines
