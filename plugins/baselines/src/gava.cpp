#include "gava.h"

#include <fmt/format.h>
#include <torch/torch.h>
#include <zoo/nn/attention.h>
#include <zoo/registry.h>

#include <zoo/batch.h>

#include "maneuver_parts.h"

namespace zoo::baselines {

using nn::AttentionInputs;
using nn::GatedLinearUnit;
using nn::masked_attention;
using nn::split_heads;

namespace {

struct GavaOptions {
  int64_t channels = 5;
  int64_t embedding = 32;
  int64_t encoder_hidden = 64;
  int64_t dynamics_embedding = 32;
  int64_t heads = 4;
  int64_t head_size = 48;
  bool relative_state = true;  // keys and values carry the neighbour's state relative to the target
  int64_t code_width() const { return encoder_hidden + dynamics_embedding; }
};

// Each slot's (x, y, vx, vy) at its last observed frame [B, N, 4]; zeros if never observed.
torch::Tensor last_state(const Batch& batch) {
  const LastObserved lo = last_observed(batch);
  auto index = lo.index.clamp_min(0)
                   .view({lo.index.size(0), lo.index.size(1), 1, 1})
                   .expand({-1, -1, 1, batch.history.size(-1)});
  auto state = batch.history.gather(2, index).squeeze(2).slice(-1, 0, 4);  // [B, N, 4]
  return state * lo.seen.unsqueeze(-1).to(state.scalar_type());
}

}  // namespace

struct GavaImpl : torch::nn::Module {
  GavaImpl(const GavaOptions& o, const ManeuverDecoderOptions& d)
      : options(o),
        history(*this, o.channels, o.embedding, o.encoder_hidden),
        dynamics(
            register_module("dynamics", torch::nn::Linear(o.encoder_hidden, o.dynamics_embedding))),
        query(register_module("query", torch::nn::Linear(o.encoder_hidden, width()))),
        key(register_module("key", torch::nn::Linear(o.encoder_hidden, width()))),
        value(register_module("value", torch::nn::Linear(o.encoder_hidden, width()))),
        gate(register_module("gate", GatedLinearUnit(width(), o.encoder_hidden))),
        norm(register_module(
            "norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.encoder_hidden})))),
        decoder(*this, d) {
    if (o.relative_state)
      relative = register_module("relative", torch::nn::Linear(4, o.encoder_hidden));
  }

  int64_t width() const { return options.heads * options.head_size; }

  // The target h [B, H] over its neighbours e [B, N, H], sector weights
  // w [B, N] (0: not attended) -> [B, H]: softmax(q.k / sqrt(d) + log w) v.
  torch::Tensor observe(const torch::Tensor& h, const torch::Tensor& e, const torch::Tensor& w) {
    const int64_t K = options.heads;
    AttentionInputs in;
    in.query = split_heads(query(h), K).unsqueeze(1);  // [B, 1, K, d]
    in.key = split_heads(key(e), K);                   // [B, N, K, d]
    in.value = split_heads(value(e), K);
    in.mask = w > 0;
    in.bias = torch::log(w.clamp_min(1e-12));
    auto seen = masked_attention(in).output.flatten(1);     // [B, K d]
    return zoo::nn::layer_norm_fp32(norm, h + gate(seen));  // [B, H]
  }

  GavaOptions options;
  HistoryEncoder history;
  torch::nn::Linear dynamics;
  torch::nn::Linear query, key, value;
  GatedLinearUnit gate;
  torch::nn::LayerNorm norm;
  ManeuverDecoder decoder;
  torch::nn::Linear relative{nullptr};
};

Schema GavaModel::schema() {
  const VisualSector s;
  return Schema()
      .integer("embedding", 32, 1, 4096, "input embedding width")
      .integer("encoder_hidden", 64, 1, 4096, "history encoder LSTM (target and neighbours)")
      .integer("dynamics_embedding", 32, 1, 4096,
               "the target's own encoding after its linear layer")
      .integer("heads", 4, 1, 64, "attention heads")
      .integer("head_size", 48, 1, 4096, "query / key / value width per head")
      .flag("relative_state", true,
            "keys and values carry each neighbour's position and velocity relative to the target")
      .positive("near_speed", s.near_speed,
                "m/s: a target slower than this watches the near band (HLTP: 30 ft/s)")
      .positive("far_speed", s.far_speed,
                "m/s: a target at least this fast watches the far band (HLTP: 60 ft/s)")
      .integers("sector_bands", s.bands, 0, 64,
                "grid rows ahead or behind watched: near lo, hi, middle lo, hi, far lo, hi")
      .non_negative("outside_weight", s.outside_weight,
                    "attention weight of a neighbour outside the watched band (0: ignored)")
      .extend(social_grid_schema())
      .extend(decoder_schema(true))
      .extend(input_schema());
}

GavaModel::GavaModel(const Config& config) : GavaModel(Options(config, schema())) {}

GavaModel::GavaModel(const Config& config, const WindowSpec& window)
    : GavaModel((window.require_lane_slots("gava"), Options(config, schema()))) {}

GavaModel::GavaModel(const Options& in)
    : ManeuverModel("gava", in), grid_(social_grid_options(in)) {
  sector_.near_speed = in.number("near_speed");
  sector_.far_speed = in.number("far_speed");
  sector_.bands = in.integers("sector_bands");
  sector_.outside_weight = in.number("outside_weight");
  if (sector_.bands.size() != 6)
    in.config().fail("sector_bands", fmt::format("expected 6 integers (3 bands: lo, hi), got {}",
                                                 sector_.bands.size()));
  for (std::size_t i = 0; i < 6; i += 2)
    if (sector_.bands[i] < 0 || sector_.bands[i] > sector_.bands[i + 1])
      in.config().fail("sector_bands",
                       fmt::format("expected 0 <= lo <= hi in each band, got {}, {}",
                                   sector_.bands[i], sector_.bands[i + 1]));
  if (sector_.far_speed < sector_.near_speed)
    in.config().fail("far_speed", fmt::format("expected a number >= near_speed ({}), got {}",
                                              sector_.near_speed, sector_.far_speed));
  GavaOptions o;
  o.channels = input_channels();
  o.embedding = in.integer("embedding");
  o.encoder_hidden = in.integer("encoder_hidden");
  o.dynamics_embedding = in.integer("dynamics_embedding");
  o.heads = in.integer("heads");
  o.head_size = in.integer("head_size");
  o.relative_state = in.flag("relative_state");
  net_ = std::make_shared<GavaImpl>(o, ManeuverDecoderOptions::from(in, o.code_width()));
}

GavaModel::~GavaModel() = default;

std::shared_ptr<torch::nn::Module> GavaModel::module() {
  return net_;
}

ManeuverDecoder& GavaModel::decoder() {
  return net_->decoder;
}

at::Tensor GavaModel::sector_weights(const Batch& batch, const at::Tensor& cells,
                                     const VisualSector& s, int64_t grid_length) {
  auto speed =
      last_state(batch).select(1, 0).slice(-1, 2, 4).norm(2, -1).unsqueeze(1);  // [B, 1] m/s
  auto band = [&](std::size_t i) {
    auto lo_row = torch::full_like(speed, static_cast<double>(s.bands[i]));
    auto hi_row = torch::full_like(speed, static_cast<double>(s.bands[i + 1]));
    return std::make_pair(lo_row, hi_row);
  };
  auto [near_lo, near_hi] = band(0);
  auto [mid_lo, mid_hi] = band(2);
  auto [far_lo, far_hi] = band(4);
  auto is_near = speed < s.near_speed, is_far = speed >= s.far_speed;
  auto lo_row = torch::where(is_near, near_lo, torch::where(is_far, far_lo, mid_lo));  // [B, 1]
  auto hi_row = torch::where(is_near, near_hi, torch::where(is_far, far_hi, mid_hi));
  auto row = cells.remainder(grid_length);  // [B, N]
  auto away =
      (row - target_row(grid_length)).abs().to(speed.scalar_type());  // rows ahead or behind
  auto in_band = (away >= lo_row) & (away <= hi_row);
  auto weight =
      torch::where(in_band, torch::ones_like(away), torch::full_like(away, s.outside_weight));
  return torch::where(cells >= 0, weight, torch::zeros_like(weight));  // [B, N]
}

at::Tensor GavaModel::encode(const Batch& batch) {
  auto cells = social_grid_cells(batch, grid_);                                 // [B, N]
  auto all = net_->history.slots(input_features(batch), encoded_slots(cells));  // [B, N, H]
  auto h = all.select(1, 0);                                                    // [B, H]
  auto neighbours = all;
  if (net_->options.relative_state) {
    auto state = last_state(batch) / position_scale();        // [B, N, 4]
    auto relative = state - state.select(1, 0).unsqueeze(1);  // [B, N, 4]
    neighbours = all + net_->relative(relative);
  }
  auto w = sector_weights(batch, cells, sector_, grid_.length);  // [B, N]
  auto observed = net_->observe(h, neighbours, w);               // [B, H]
  return torch::cat({observed, leaky(net_->dynamics(h))}, -1);   // [B, H + dyn]
}

ZOO_REGISTER(models, GavaModel, "gava",
             "GaVa: speed-adaptive visual-sector attention over the neighbours, maneuver decoder");

}  // namespace zoo::baselines
