#include "pip.h"

#include <algorithm>

#include <fmt/format.h>
#include <torch/torch.h>

#include <zoo/nn/rollout.h>
#include <zoo/registry.h>
#include <zoo/slots.h>

#include "maneuver_parts.h"

namespace zoo::baselines {

namespace {

struct PipOptions {
  int64_t channels = 5;
  int64_t embedding = 32;
  int64_t encoder_hidden = 64;
  int64_t dynamics_embedding = 32;
  int64_t conv_depth = 64;
  int64_t conv_3x1_depth = 16;
  int64_t plan_hidden = 64;
  bool plan = true;    // the planning branch (plan_source != "none")
  bool fusion = true;  // the target fusion module
  int64_t grid_length = 13;

  // The coupled grids, convolved to (L - 4) x 1 each, side by side, max
  // pooled 2 x 2 with padding (1, 0): floor((L - 4) / 2) + 1 rows.
  int64_t social_width() const { return ((grid_length - 4) / 2 + 1) * conv_3x1_depth; }
  int64_t target_width() const { return social_width() + dynamics_embedding; }
  int64_t code_width() const { return fusion ? 2 * target_width() : target_width(); }
};

torch::nn::Conv2d conv(int64_t in, int64_t out, torch::ExpandingArray<2> kernel, int64_t pad = 0) {
  return torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, kernel).padding(pad));
}

}  // namespace

// The planning coupling module (history encodings and the plan encoding on
// the grid) and the target fusion module, as Song et al. name them.
struct PipImpl : torch::nn::Module {
  PipImpl(const PipOptions& o, const ManeuverDecoderOptions& d)
      : options(o),
        history(*this, o.channels, o.embedding, o.encoder_hidden),
        dynamics(
            register_module("dynamics", torch::nn::Linear(o.encoder_hidden, o.dynamics_embedding))),
        nbr_conv(register_module("nbr_conv", conv(o.encoder_hidden, o.conv_depth, 3))),
        nbr_conv_3x1(register_module("nbr_conv_3x1", conv(o.conv_depth, o.conv_3x1_depth, {3, 1}))),
        decoder(*this, d) {
    if (o.plan) {
      plan_embed = register_module("plan_embed", torch::nn::Linear(3, o.embedding));
      plan_encoder = register_module(
          "plan_encoder",
          torch::nn::LSTM(torch::nn::LSTMOptions(o.embedding, o.plan_hidden).batch_first(true)));
      plan_conv = register_module("plan_conv", conv(o.plan_hidden, o.conv_depth, 3));
      plan_conv_3x1 =
          register_module("plan_conv_3x1", conv(o.conv_depth, o.conv_3x1_depth, {3, 1}));
    }
    if (o.fusion) {
      const int64_t C = o.target_width();
      fuse_conv1 = register_module("fuse_conv1", conv(C, 2 * C, 3, 1));
      fuse_conv2 = register_module("fuse_conv2", conv(2 * C, 4 * C, 3, 1));
      auto up = [](int64_t in, int64_t out) {
        return torch::nn::ConvTranspose2d(
            torch::nn::ConvTranspose2dOptions(in, out, 3).stride(2).padding(1));
      };
      fuse_up1 = register_module("fuse_up1", up(4 * C, 2 * C));
      fuse_up2 = register_module("fuse_up2", up(2 * C, C));
      for (int i = 0; i < 4; ++i) {
        const int64_t width = i == 1 ? 4 * C : (i == 3 ? C : 2 * C);
        norms.push_back(
            register_module(fmt::format("fuse_norm{}", i + 1), torch::nn::BatchNorm2d(width)));
      }
    }
  }

  // plan [B, S', 3] -> h_n [B, Hp]
  torch::Tensor encode_plan(const torch::Tensor& plan) {
    return std::get<0>(std::get<1>(plan_encoder(leaky(plan_embed(plan)))))[0];
  }

  // Planning coupling: the neighbours' grid and the plan's grid, each through its
  // own 3 x 3 and 3 x 1 convolutions, side by side [B, D, L - 4, 2], max
  // pooled to the social context [B, social_width].
  torch::Tensor couple(const torch::Tensor& social, const torch::Tensor& plan_grid) {
    auto nbrs = leaky(nbr_conv_3x1(leaky(nbr_conv(social))));  // [B, D, L - 4, 1]
    if (!options.plan) {
      return torch::max_pool2d(nbrs, {2, 1}, {2, 1}, {1, 0}).flatten(1);
    }
    auto planned = leaky(plan_conv_3x1(leaky(plan_conv(plan_grid))));  // [B, D, L - 4, 1]
    return torch::max_pool2d(torch::cat({nbrs, planned}, 3), {2, 2}, {2, 2}, {1, 0}).flatten(1);
  }

  // Target fusion: the fully convolutional encoder-decoder over the grid of
  // target codes [B, C, L, 3], a skip at the half-size level; the fused
  // feature of the centre cell [B, C].
  torch::Tensor fuse(const torch::Tensor& grid, int64_t row) {
    auto pool = [](const torch::Tensor& x) {
      return torch::max_pool2d(x, {2, 2}, {2, 2}, {0, 0}, {1, 1}, /*ceil_mode=*/true);
    };
    auto f1 = pool(norms[0](torch::relu(fuse_conv1(grid))));  // [B, 2C, ceil(L/2), 2]
    auto f2 = pool(norms[1](torch::relu(fuse_conv2(f1))));    // [B, 4C, ., 1]
    auto u1 = norms[2](torch::relu(fuse_up1(f2, f1.sizes().slice(2))) + f1);  // [B, 2C, ., 2]
    auto u2 = norms[3](torch::relu(fuse_up2(u1, grid.sizes().slice(2))));     // [B, C, L, 3]
    return u2.select(3, 1).select(2, row);                                    // [B, C]
  }

  PipOptions options;
  HistoryEncoder history;
  torch::nn::Linear dynamics;
  torch::nn::Conv2d nbr_conv, nbr_conv_3x1;
  ManeuverDecoder decoder;
  torch::nn::Linear plan_embed{nullptr};
  torch::nn::LSTM plan_encoder{nullptr};
  torch::nn::Conv2d plan_conv{nullptr}, plan_conv_3x1{nullptr};
  torch::nn::Conv2d fuse_conv1{nullptr}, fuse_conv2{nullptr};
  torch::nn::ConvTranspose2d fuse_up1{nullptr}, fuse_up2{nullptr};
  std::vector<torch::nn::BatchNorm2d> norms;
};

namespace {

std::vector<std::string> neighbour_slot_names() {
  return {kSlotNames.begin() + 1, kSlotNames.end()};
}

}  // namespace

Schema PipModel::schema() {
  return Schema()
      .integer("embedding", 32, 1, 4096, "input embedding width (histories and the plan)")
      .integer("encoder_hidden", 64, 1, 4096, "history encoder LSTM (target and neighbours)")
      .integer("dynamics_embedding", 32, 1, 4096,
               "the target's own encoding after its linear layer")
      .integer("conv_depth", 64, 1, 4096, "channels of each grid's 3 x 3 convolution")
      .integer("conv_3x1_depth", 16, 1, 4096, "channels of each grid's 3 x 1 convolution")
      .integer("plan_hidden", 64, 1, 4096, "plan encoder LSTM")
      .choice("plan_slot", neighbour_slot_names(), "following",
              "the neighbour slot whose future is the plan (the controllable vehicle)")
      .choice("plan_source", {"ground-truth", "constant-velocity", "none"}, "ground-truth",
              "the plan: the slot's recorded future (the paper's; reads the future: zoo check "
              "exception), its constant-velocity roll-out (causal), or none")
      .flag("fusion", true, "the target fusion module (fully convolutional, over the grid)")
      .extend(social_grid_schema())
      .extend(decoder_schema(true))
      .extend(input_schema());
}

PipModel::PipModel(const Config& config) : PipModel(Options(config, schema())) {}

PipModel::PipModel(const Config& config, const WindowSpec& window)
    : PipModel((window.require_lane_slots("pip"), Options(config, schema()))) {}

PipModel::PipModel(const Options& in) : ManeuverModel("pip", in), grid_(social_grid_options(in)) {
  const std::string slot = in.choice("plan_slot");
  plan_slot_ = std::find(kSlotNames.begin(), kSlotNames.end(), slot) - kSlotNames.begin();
  const std::string source = in.choice("plan_source");
  plan_source_ = source == "ground-truth"        ? PlanSource::kGroundTruth
                 : source == "constant-velocity" ? PlanSource::kConstantVelocity
                                                 : PlanSource::kNone;
  PipOptions o;
  o.channels = input_channels();
  o.embedding = in.integer("embedding");
  o.encoder_hidden = in.integer("encoder_hidden");
  o.dynamics_embedding = in.integer("dynamics_embedding");
  o.conv_depth = in.integer("conv_depth");
  o.conv_3x1_depth = in.integer("conv_3x1_depth");
  o.plan_hidden = in.integer("plan_hidden");
  o.plan = plan_source_ != PlanSource::kNone;
  o.fusion = in.flag("fusion");
  o.grid_length = grid_.length;
  if (o.grid_length < 5)
    in.config().fail("grid_length", fmt::format("expected an integer >= 5, got {}", o.grid_length));
  net_ = std::make_shared<PipImpl>(o, ManeuverDecoderOptions::from(in, o.code_width()));
}

PipModel::~PipModel() = default;

std::shared_ptr<torch::nn::Module> PipModel::module() {
  return net_;
}

ManeuverDecoder& PipModel::decoder() {
  return net_->decoder;
}

std::map<std::string, std::string> PipModel::check_exceptions() const {
  if (plan_source_ != PlanSource::kGroundTruth) return {};
  return {{"causality",
           fmt::format("plan_source = \"ground-truth\" reads the {} vehicle's recorded future as "
                       "its plan, as PiP's paper does on NGSIM and HighD; plan_source = "
                       "\"constant-velocity\" is causal",
                       kSlotNames[static_cast<std::size_t>(plan_slot_)])}};
}

std::map<std::string, std::string> PipModel::notes() const {
  auto notes = ManeuverModel::notes();
  notes["plan"] = plan_source_ == PlanSource::kGroundTruth
                      ? fmt::format("recorded future of the {} vehicle (look-ahead)",
                                    kSlotNames[static_cast<std::size_t>(plan_slot_)])
                  : plan_source_ == PlanSource::kConstantVelocity
                      ? fmt::format("constant-velocity roll-out of the {} vehicle",
                                    kSlotNames[static_cast<std::size_t>(plan_slot_)])
                      : "none";
  return notes;
}

at::Tensor PipModel::plan_features(const Batch& batch) const {
  const int64_t F = batch.future_frames();
  auto frames = stride().future_frames(F, batch.future.device());  // [S']
  torch::Tensor path, seen;                                        // [B, F, 2], [B, F]
  auto present = batch.agent_mask.select(1, plan_slot_);           // [B]
  if (plan_source_ == PlanSource::kGroundTruth) {
    path = batch.future.select(1, plan_slot_).slice(-1, 0, 2);
    seen = batch.future_mask.select(1, plan_slot_) & present.unsqueeze(1);
  } else {
    path = zoo::nn::constant_velocity_rollout(batch).select(1, plan_slot_);
    seen = (batch.history_mask.select(1, plan_slot_).any(1) & present).unsqueeze(1).expand({-1, F});
  }
  auto flag = seen.index_select(1, frames).unsqueeze(-1).to(path.scalar_type());  // [B, S', 1]
  auto xy = path.index_select(1, frames) / position_scale() * flag;               // [B, S', 2]
  return torch::cat({xy, flag}, -1).flip(1);                                      // [B, S', 3]
}

at::Tensor PipModel::encode(const Batch& batch) {
  const PipOptions& o = net_->options;
  const int64_t B = batch.batch_size(), N = batch.history.size(1), L = grid_.length;
  auto cells = social_grid_cells(batch, grid_);                                 // [B, N]
  auto slot = torch::arange(N, cells.options()).unsqueeze(0);                   // [1, N]
  auto all = net_->history.slots(input_features(batch), encoded_slots(cells));  // [B, N, He]
  auto own = leaky(net_->dynamics(all.select(1, 0)));                           // [B, dyn]
  auto social = social_tensor(all, cells, L);                                   // [B, He, L, 3]
  torch::Tensor plan_grid;
  if (o.plan) {
    auto plan = net_->encode_plan(plan_features(batch));  // [B, Hp]
    auto values = torch::zeros({B, N, plan.size(-1)}, plan.options());
    values.select(1, plan_slot_).copy_(plan);
    auto plan_cells = torch::where(slot == plan_slot_, cells, torch::full({}, -1, cells.options()));
    plan_grid = social_tensor(values, plan_cells, L);  // [B, Hp, L, 3]: the plan at its cell
  }
  auto target = torch::cat({net_->couple(social, plan_grid), own}, -1);  // [B, C]
  if (!o.fusion) return target;
  // Each neighbour enters the fusion grid as a target code with its own
  // dynamics and no social part (a window holds no grid around it).
  auto others = torch::cat(
      {torch::zeros({B, N, o.social_width()}, own.options()), leaky(net_->dynamics(all))},
      -1);                                                                 // [B, N, C]
  auto values = torch::cat({target.unsqueeze(1), others.slice(1, 1)}, 1);  // [B, N, C]
  const int64_t row = target_row(L);
  auto grid = social_tensor(values, cells_with_target(cells, L), L);  // [B, C, L, 3]
  return torch::cat({target, net_->fuse(grid, row)}, -1);             // [B, 2C]
}

ZOO_REGISTER(
    models, PipModel, "pip",
    "PiP: planning coupling with a neighbour's plan, target fusion, maneuver-based decoder");

}  // namespace zoo::baselines
