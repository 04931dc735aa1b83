#include "social_lstm.h"

#include <fmt/format.h>
#include <torch/torch.h>
#include <zoo/registry.h>

#include "maneuver_parts.h"

namespace zoo::baselines {

namespace {

constexpr int64_t kLanes = 3;  // grid columns: left, own, right

struct SocialLstmOptions {
  int64_t channels = 5;  // per frame (ManeuverModel::input_channels)
  int64_t embedding = 32;
  int64_t encoder_hidden = 64;
  int64_t dynamics_embedding = 32;
  bool conv_pooling = true;
  int64_t conv_depth = 64;        // first (3 x 3) convolution's channels
  int64_t conv_3x1_depth = 16;    // second (3 x 1) convolution's channels
  int64_t social_embedding = 80;  // fully connected pooling's width
  int64_t grid_length = 13;
  int64_t grid_cells = 13 * 3;  // cells of the grid (L x 3 lanes, or N0 x N0 metric cells)
  bool metric = false;

  // Width of the pooled social code: conv -> (L - 4) x 1 -> max pool (2, 1)
  // with padding (1, 0) -> floor((L - 4) / 2) + 1 rows of conv_3x1_depth.
  int64_t social_width() const {
    return conv_pooling ? ((grid_length - 4) / 2 + 1) * conv_3x1_depth : social_embedding;
  }
  int64_t code_width() const { return social_width() + dynamics_embedding; }
};

}  // namespace

// Shared LSTM encoder over every agent's history; social tensor of the
// neighbours' encodings on the 13 x 3 grid; pooling (conv or fc); the
// target's own dynamics embedding; the maneuver-based decoder.
struct SocialLstmImpl : torch::nn::Module {
  SocialLstmImpl(const SocialLstmOptions& o, const ManeuverDecoderOptions& d)
      : options(o),
        history(*this, o.channels, o.embedding, o.encoder_hidden),
        dynamics(
            register_module("dynamics", torch::nn::Linear(o.encoder_hidden, o.dynamics_embedding))),
        decoder(*this, d) {
    if (o.conv_pooling) {
      conv = register_module(
          "conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(o.encoder_hidden, o.conv_depth, 3)));
      conv_3x1 = register_module("conv_3x1", torch::nn::Conv2d(torch::nn::Conv2dOptions(
                                                 o.conv_depth, o.conv_3x1_depth, {3, 1})));
      pool = register_module(
          "pool", torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions({2, 1}).padding({1, 0})));
    } else {
      pool_fc = register_module(
          "pool_fc", torch::nn::Linear(o.encoder_hidden * o.grid_cells, o.social_embedding));
    }
  }

  // features [B, N, T', C], cells [B, N] (grid cell or -1) -> code [B, E]
  torch::Tensor encode(const torch::Tensor& features, const torch::Tensor& cells) {
    // Only the targets and the slots that hold a grid cell run the encoder.
    auto all = history.slots(features, encoded_slots(cells));  // [B, N, He]
    auto own = leaky(dynamics(all.select(1, 0)));              // [B, dyn]
    auto social = options.metric ? social_tensor_sum(all, cells, options.grid_length)
                                 : social_tensor(all, cells, options.grid_length);  // [B, He, L, 3]
    torch::Tensor pooled;
    if (options.conv_pooling) {
      pooled = pool(leaky(conv_3x1(leaky(conv(social))))).flatten(1);  // [B, social_width]
    } else {
      pooled = leaky(pool_fc(social.flatten(1)));  // [B, social_embedding]
    }
    return torch::cat({pooled, own}, -1);  // [B, E]
  }

  SocialLstmOptions options;
  HistoryEncoder history;
  torch::nn::Linear dynamics;
  ManeuverDecoder decoder;
  torch::nn::Conv2d conv{nullptr}, conv_3x1{nullptr};
  torch::nn::MaxPool2d pool{nullptr};
  torch::nn::Linear pool_fc{nullptr};
};

Schema SocialLstmModel::schema(Kind kind) {
  const bool cs = kind == Kind::CsLstm;  // S-LSTM and CS-LSTM differ in their defaults
  Schema grids = social_grid_schema();   // CS-LSTM pools on the lane grid only
  if (!cs) {
    grids = Schema()
                .choice("grid", {"lanes", "metric"}, "lanes",
                        "social grid: lanes (Deo & Trivedi) or metric (Alahi et al.; what the "
                        "nearest layout takes)")
                .extend(social_grid_schema())
                .extend(metric_grid_schema());
  }
  return Schema()
      .integer("embedding", 32, 1, 4096, "input embedding width")
      .integer("encoder_hidden", 64, 1, 4096, "encoder LSTM (target and neighbours)")
      .integer("dynamics_embedding", 32, 1, 4096,
               "the target's own encoding after its linear layer")
      .choice("pooling", {"conv", "fc"}, cs ? "conv" : "fc", "social pooling")
      .integer("conv_depth", 64, 1, 4096, "channels of the 3 x 3 convolution (conv)")
      .integer("conv_3x1_depth", 16, 1, 4096, "channels of the 3 x 1 convolution (conv)")
      .integer("social_embedding", 80, 1, 4096, "width of the fully connected pooling (fc)")
      .extend(grids)
      .extend(decoder_schema(cs))
      .extend(input_schema());
}

SocialLstmModel::SocialLstmModel(const Config& config, Kind kind, const WindowSpec& window)
    : SocialLstmModel(Options(config, schema(kind)), kind, window) {}

SocialLstmModel::SocialLstmModel(const Options& in, Kind kind, const WindowSpec& window)
    : ManeuverModel(kind == Kind::CsLstm ? "cslstm" : "slstm", in), grid_(social_grid_options(in)) {
  // The lane grid reads the slots' lanes and the maneuver decoder's
  // longitudinal classes x along the road: CS-LSTM needs both. S-LSTM
  // takes the metric grid on the nearest layout, or when asked.
  if (kind == Kind::CsLstm) {
    window.require_lane_slots(name());
  } else {
    const bool nearest = window.layout == Layout::kNearest;
    if (nearest && in.config().has("grid") && in.choice("grid") == "lanes")
      window.require_lane_slots(name() + " with grid = \"lanes\"");
    metric_ = nearest || in.choice("grid") == "metric";
    if (metric_) metric_grid_ = metric_grid_options(in);
  }
  if (maneuvers()) window.require_lane_maneuvers(name() + " with maneuvers = true");
  SocialLstmOptions o;
  o.channels = input_channels();
  o.embedding = in.integer("embedding");
  o.encoder_hidden = in.integer("encoder_hidden");
  o.dynamics_embedding = in.integer("dynamics_embedding");
  o.conv_pooling = in.choice("pooling") == "conv";
  o.conv_depth = in.integer("conv_depth");
  o.conv_3x1_depth = in.integer("conv_3x1_depth");
  o.social_embedding = in.integer("social_embedding");
  o.grid_length = grid_.length;
  o.grid_cells = grid_.length * kLanes;
  if (metric_) {
    if (o.conv_pooling)
      in.config().fail("pooling", "the metric grid pools with \"fc\" (Alahi et al.'s sum pooling)");
    o.metric = true;
    o.grid_length = metric_grid_.cells;
    o.grid_cells = metric_grid_.cells * metric_grid_.cells;
  }
  if (o.conv_pooling && o.grid_length < 5)
    in.config().fail("grid_length", fmt::format("expected an integer >= 5, got {}", o.grid_length));
  net_ = std::make_shared<SocialLstmImpl>(o, ManeuverDecoderOptions::from(in, o.code_width()));
}

SocialLstmModel::~SocialLstmModel() = default;

std::shared_ptr<torch::nn::Module> SocialLstmModel::module() {
  return net_;
}

ManeuverDecoder& SocialLstmModel::decoder() {
  return net_->decoder;
}

at::Tensor SocialLstmModel::encode(const Batch& batch) {
  return net_->encode(input_features(batch), metric_ ? metric_grid_cells(batch, metric_grid_)
                                                     : social_grid_cells(batch, grid_));
}

ZOO_REGISTER(models, SLstmModel, "slstm",
             "S-LSTM: LSTM encoders, fully connected social pooling over a 13 x 3 lane grid (or "
             "Alahi et al.'s metric grid), LSTM decoder");
ZOO_REGISTER(models, CsLstmModel, "cslstm",
             "CS-LSTM: convolutional social pooling, 3 x 2 maneuver-based Gaussian decoder");

}  // namespace zoo::baselines
