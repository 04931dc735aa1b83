#include "gameformer.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <zoo/nn/eval_scope.h>
#include <zoo/registry.h>

#include "gameformer_net.h"
#include "mixture.h"

namespace zoo::mapaware {

GameFormerImpl::GameFormerImpl(const GameFormerOptions& o) : options(o) {
  const int64_t d = o.decoder.block.width;
  history = register_module(
      "history",
      torch::nn::LSTM(torch::nn::LSTMOptions(kAgentFeatures, d).num_layers(2).batch_first(true)));
  lanes = register_module("lanes", PolylineEncoder(kLanePointFeatures, d, d, o.segment));
  encoder = register_module("encoder", torch::nn::ModuleList());
  for (int64_t l = 0; l < o.encoder_layers; ++l)
    encoder->push_back(AttentionBlock(o.decoder.block));
  decoder = register_module("decoder", LevelKDecoder(o.decoder));
}

LevelKDecoderImpl::Scene GameFormerImpl::encode(const Batch& batch, const torch::Tensor& anchor) {
  const int64_t B = batch.batch_size(), N = batch.history.size(1), T = batch.history_frames();
  const int64_t d = options.decoder.block.width;
  const LastObserved last = last_observed(batch);
  auto features = agent_features(batch, options.scales).view({B * N, T, kAgentFeatures});
  auto agents = std::get<0>(history->forward(features)).select(1, T - 1).view({B, N, d});
  auto road = lanes->forward(lane_point_features(batch, options.scales), batch.lane_mask);
  LevelKDecoderImpl::Scene scene;
  scene.agents = batch.agent_mask & last.seen;            // [B, N]
  scene.tokens = torch::cat({agents, road.value}, 1);     // [B, N + L S, d]
  scene.mask = torch::cat({scene.agents, road.mask}, 1);  // [B, N + L S]
  for (const auto& layer : *encoder)                      // the fusion encoder
    scene.tokens = layer->as<AttentionBlock>()->forward(scene.tokens, scene.tokens, scene.mask);
  scene.anchor = anchor;        // [B, N, F, 2]
  scene.start = last.position;  // [B, N, 2]
  return scene;
}

std::vector<Level> GameFormerImpl::forward(const Batch& batch, const torch::Tensor& anchor) {
  return decoder->forward(encode(batch, anchor));
}

Schema GameFormerModel::schema() {
  return Schema()
      .integer("width", 64, 1, 4096, "token width d (GameFormer: 256)")
      .integer("heads", 4, 1, 64, "attention heads; width must be a multiple (GameFormer: 8)")
      .integer("feed_forward", 256, 1, 4096, "feed-forward width of every block (GameFormer: 1024)")
      .non_negative("dropout", 0.1, "below 1: in every block and head; training mode only")
      .integer("encoder_layers", 3, 1, 32,
               "Transformer layers over the agent and lane tokens (GameFormer: 6 on Waymo, 3 "
               "on nuPlan)")
      .integer("levels", 3, 0, 32, "K: decoding levels 0 .. K (GameFormer: 3 for interaction)")
      .integer("modes", 6, 1, 64, "M futures per agent")
      .integer("segment", 10, 1, 100, "lane points per map token (GameFormer: 10)")
      .non_negative("label_smoothing", 0.2,
                    "below 1: of the score's cross entropy (GameFormer: 0.2)")
      .choice("loss_agents", {"all", "target"}, "all",
              "\"all\": every observed agent's futures (GameFormer's joint prediction); "
              "\"target\": slot 0 only")
      .extend(feature_scales_schema())
      .extend(zoo::nn::future_anchor_schema());
}

GameFormerModel::GameFormerModel(const Config& config, const WindowSpec& window) : window_(window) {
  const Options in(config, schema());
  window.require_road("gameformer");
  GameFormerOptions o;
  o.decoder.block.width = in.integer("width");
  o.decoder.block.heads = in.integer("heads");
  o.decoder.block.feed_forward = in.integer("feed_forward");
  o.decoder.block.dropout = in.number("dropout");
  if (!(o.decoder.block.dropout < 1.0))
    config.fail("dropout",
                fmt::format("expected a number in [0, 1), got {}", o.decoder.block.dropout));
  if (o.decoder.block.width % o.decoder.block.heads != 0)
    config.fail("heads", fmt::format("expected a divisor of width {}, got {}",
                                     o.decoder.block.width, o.decoder.block.heads));
  o.decoder.agents = window.slots;
  o.decoder.modes = in.integer("modes");
  o.decoder.levels = in.integer("levels");
  o.decoder.future = window.future;
  o.decoder.dt = window.dt();
  o.encoder_layers = in.integer("encoder_layers");
  o.segment = in.integer("segment");
  o.scales = feature_scales(in);
  o.decoder.position_scale = o.scales.position;
  o.decoder.velocity_scale = o.scales.velocity;
  smoothing_ = in.number("label_smoothing");
  if (!(smoothing_ < 1.0))
    config.fail("label_smoothing", fmt::format("expected a number in [0, 1), got {}", smoothing_));
  all_agents_ = in.choice("loss_agents") == "all";
  anchor_ = zoo::nn::future_anchor_from_config(config);
  net_ = std::make_shared<GameFormerImpl>(o);
}

GameFormerModel::~GameFormerModel() = default;

std::shared_ptr<torch::nn::Module> GameFormerModel::module() {
  return net_;
}

std::map<std::string, std::string> GameFormerModel::notes() const {
  return {{"levels", fmt::format("level-k decoding, k = 0 .. {}; predictions from level {}",
                                 net_->options.decoder.levels, net_->options.decoder.levels)}};
}

Prediction GameFormerModel::predict(const Batch& batch, const PredictOptions&) {
  window_.check_road(batch, "gameformer");
  c10::InferenceMode inference;
  zoo::nn::EvalScope eval(*net_);
  const int64_t B = batch.batch_size(), N = batch.history.size(1);
  auto levels = net_->forward(batch, zoo::nn::future_anchor(batch, anchor_));
  auto keep = (batch.agent_mask & last_observed(batch).seen).flatten();  // [B N]
  return mixture_prediction(levels.back().mixture, torch::arange(B * N, batch.maneuver.options()),
                            keep, B, N);
}

// Every level's hard-assignment NLL and score cross entropy, summed over
// the levels (GameFormer's level-k loss), on the agents the loss covers.
LossTerms GameFormerModel::loss(const Batch& batch) {
  window_.check_road(batch, "gameformer");
  const int64_t B = batch.batch_size(), N = batch.history.size(1), F = batch.future_frames();
  auto rows = batch.agent_mask & last_observed(batch).seen;  // [B, N]
  if (!all_agents_) rows = rows & (torch::arange(N, batch.maneuver.options()) == 0);
  auto mask = (batch.future_mask & rows.unsqueeze(-1)).view({B * N, F});  // [B N, F]
  auto truth = batch.future.view({B * N, F, 2});
  auto levels = net_->forward(batch, zoo::nn::future_anchor(batch, anchor_));
  LossTerms terms;
  torch::Tensor total;
  for (std::size_t k = 0; k < levels.size(); ++k) {
    MixtureLoss l =
        mixture_loss(levels[k].mixture, truth, mask, net_->options.scales.position, smoothing_);
    auto level = l.nll + l.ce;
    terms[fmt::format("level_{}", k)] = level;
    total = total.defined() ? total + level : level;
    if (k + 1 == levels.size()) terms["nll"] = l.nll, terms["ce"] = l.ce;
  }
  terms["total"] = total;
  return terms;
}

ZOO_REGISTER(models, GameFormerModel, "gameformer",
             "GameFormer: Transformer over agents and lane segments, level-k interactive decoding");

}  // namespace zoo::mapaware
