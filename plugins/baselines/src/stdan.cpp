#include "stdan.h"

#include <fmt/format.h>
#include <torch/torch.h>
#include <zoo/nn/attention.h>
#include <zoo/registry.h>

#include "maneuver_parts.h"

namespace zoo::baselines {

using nn::AttentionInputs;
using nn::GatedLinearUnit;
using nn::masked_attention;
using nn::split_heads;

namespace {

struct StdanOptions {
  int64_t channels = 5;
  int64_t embedding = 32;
  int64_t encoder_hidden = 64;
  int64_t heads = 4;
  int64_t head_size = 48;
  bool mask_absent = true;  // absent grid cells take no attention (false: STDAN's code)
  int64_t grid_length = 13;
};

}  // namespace

struct StdanImpl : torch::nn::Module {
  StdanImpl(const StdanOptions& o, const ManeuverDecoderOptions& d)
      : options(o),
        history(*this, o.channels, o.embedding, o.encoder_hidden),
        spatial_query(register_module("spatial_query", linear(o.encoder_hidden, width(o)))),
        spatial_key(register_module("spatial_key", linear(o.encoder_hidden, width(o)))),
        spatial_value(register_module("spatial_value", linear(o.encoder_hidden, width(o)))),
        spatial_gate(register_module("spatial_gate", GatedLinearUnit(width(o), o.encoder_hidden))),
        temporal_query(register_module("temporal_query", linear(o.encoder_hidden, width(o)))),
        temporal_key(register_module("temporal_key", linear(o.encoder_hidden, width(o)))),
        temporal_value(register_module("temporal_value", linear(o.encoder_hidden, width(o)))),
        temporal_gate(
            register_module("temporal_gate", GatedLinearUnit(width(o), o.encoder_hidden))),
        norm(register_module(
            "norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.encoder_hidden})))),
        decoder(*this, d) {}

  static int64_t width(const StdanOptions& o) { return o.heads * o.head_size; }
  static torch::nn::Linear linear(int64_t in, int64_t out) { return torch::nn::Linear(in, out); }

  // Spatial attention: target steps h [B, T', H] over the states at the
  // same step of memory [B, T', S, H], where allowed [B, S] (undefined:
  // all) -> [B, T', h d].
  torch::Tensor spatial(const torch::Tensor& h, const torch::Tensor& memory,
                        const torch::Tensor& allowed) {
    const int64_t B = h.size(0), T = h.size(1), S = memory.size(2), K = options.heads;
    AttentionInputs in;
    in.query = split_heads(spatial_query(h), K).reshape({B * T, 1, K, options.head_size});
    in.key = split_heads(spatial_key(memory), K).reshape({B * T, S, K, options.head_size});
    in.value = split_heads(spatial_value(memory), K).reshape({B * T, S, K, options.head_size});
    if (allowed.defined()) in.mask = allowed.unsqueeze(1).expand({B, T, S}).reshape({B * T, S});
    return masked_attention(in).output.reshape({B, T, width(options)});
  }

  // Temporal attention: the fused target sequence x [B, T', H] over itself -> [B, T', h d].
  torch::Tensor temporal(const torch::Tensor& x) {
    const int64_t K = options.heads;
    AttentionInputs in;
    in.query = split_heads(temporal_query(x), K);
    in.key = split_heads(temporal_key(x), K);
    in.value = split_heads(temporal_value(x), K);
    return masked_attention(in).output.flatten(2);
  }

  StdanOptions options;
  HistoryEncoder history;
  torch::nn::Linear spatial_query, spatial_key, spatial_value;
  GatedLinearUnit spatial_gate;
  torch::nn::Linear temporal_query, temporal_key, temporal_value;
  GatedLinearUnit temporal_gate;
  torch::nn::LayerNorm norm;
  ManeuverDecoder decoder;
};

Schema StdanModel::schema() {
  return Schema()
      .integer("embedding", 32, 1, 4096, "input embedding width")
      .integer("encoder_hidden", 64, 1, 4096, "history encoder LSTM (target and neighbours)")
      .integer("heads", 4, 1, 64, "attention heads (spatial and temporal)")
      .integer("head_size", 48, 1, 4096, "query / key / value width per head")
      .flag("mask_absent", true,
            "absent grid cells get no attention (false: STDAN's code, where empty cells are zero "
            "vectors in the softmax)")
      .extend(social_grid_schema())
      .extend(decoder_schema(true))
      .extend(input_schema());
}

StdanModel::StdanModel(const Config& config) : StdanModel(Options(config, schema())) {}

StdanModel::StdanModel(const Config& config, const WindowSpec& window)
    : StdanModel((window.require_lane_slots("stdan"), Options(config, schema()))) {}

StdanModel::StdanModel(const Options& in)
    : ManeuverModel("stdan", in), grid_(social_grid_options(in)) {
  StdanOptions o;
  o.channels = input_channels();
  o.embedding = in.integer("embedding");
  o.encoder_hidden = in.integer("encoder_hidden");
  o.heads = in.integer("heads");
  o.head_size = in.integer("head_size");
  o.mask_absent = in.flag("mask_absent");
  o.grid_length = grid_.length;
  net_ = std::make_shared<StdanImpl>(o, ManeuverDecoderOptions::from(in, o.encoder_hidden));
}

StdanModel::~StdanModel() = default;

std::shared_ptr<torch::nn::Module> StdanModel::module() {
  return net_;
}

ManeuverDecoder& StdanModel::decoder() {
  return net_->decoder;
}

at::Tensor StdanModel::encode(const Batch& batch) {
  auto features = input_features(batch);  // [B, N, T', C]
  const int64_t B = features.size(0), N = features.size(1), T = features.size(2);
  const int64_t H = net_->options.encoder_hidden, L = grid_.length;
  auto cells = social_grid_cells(batch, grid_);                                     // [B, N]
  auto used = true_rows(encoded_slots(cells));                                      // [R]
  auto seq = net_->history.sequence(features.flatten(0, 1).index_select(0, used));  // [R, T', H]
  auto all = torch::zeros({B * N, T, H}, seq.options()).index_copy(0, used, seq).view({B, N, T, H});
  // The spatial attention's memory. Masked, an empty cell's weight is
  // exactly 0, so attending to the slots that hold a cell is the same sum
  // over fewer keys (8 instead of 39). Unmasked (STDAN's code), every cell
  // of the grid takes part, the empty ones as zero vectors.
  torch::Tensor memory, allowed;
  if (net_->options.mask_absent) {
    memory = all.transpose(1, 2);  // [B, T', N, H]
    allowed = cells >= 0;          // [B, N]: the target's own cell is -1
  } else {
    memory = grid_values(all.flatten(2), cells, L)
                 .view({B, 3 * L, T, H})
                 .transpose(1, 2);  // [B, T', 3 L, H]
  }
  auto h = all.select(1, 0);  // [B, T', H]
  auto x = zoo::nn::layer_norm_fp32(
      net_->norm, h + net_->spatial_gate(net_->spatial(h, memory, allowed)));  // [B, T', H]
  auto y = zoo::nn::layer_norm_fp32(net_->norm,
                                    x + net_->temporal_gate(net_->temporal(x)));  // [B, T', H]
  return y.select(1, T - 1);                                                      // [B, H]
}

ZOO_REGISTER(
    models, StdanModel, "stdan",
    "STDAN: spatial and temporal multi-head attention, gated fusion, intention-based decoder");

}  // namespace zoo::baselines
