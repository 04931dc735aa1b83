#include "social_lstm.h"

#include <tuple>

#include <fmt/format.h>
#include <torch/torch.h>

#include <zoo/nn/eval_scope.h>
#include <zoo/nn/gaussian.h>
#include <zoo/nn/lstm.h>

namespace zoo::baselines {

namespace {

constexpr int64_t kLanes = 3;         // grid columns: left, own, right
constexpr int64_t kLateral = 3;       // L, K, R (Batch::maneuver)
constexpr int64_t kLongitudinal = 2;  // normal, braking

struct SocialLstmOptions {
  int64_t embedding = 32;
  int64_t encoder_hidden = 64;
  int64_t decoder_hidden = 128;
  int64_t dynamics_embedding = 32;
  bool conv_pooling = true;
  int64_t conv_depth = 64;        // first (3 x 3) convolution's channels
  int64_t conv_3x1_depth = 16;    // second (3 x 1) convolution's channels
  int64_t social_embedding = 80;  // fully connected pooling's width
  bool maneuvers = true;
  bool displacements = false;  // decoder_output = "displacement"
  bool velocities = true;      // velocity_input: (vx, vy) beside (x, y) per frame
  int64_t grid_length = 13;

  // Width of the pooled social code: conv -> (L - 4) x 1 -> max pool (2, 1)
  // with padding (1, 0) -> floor((L - 4) / 2) + 1 rows of conv_3x1_depth.
  int64_t social_width() const {
    return conv_pooling ? ((grid_length - 4) / 2 + 1) * conv_3x1_depth : social_embedding;
  }
  int64_t code_width() const { return social_width() + dynamics_embedding; }
  // Per frame: x, y (target-centred, scaled), [vx, vy (scaled)], observed.
  int64_t features() const { return velocities ? 5 : 3; }
};

torch::Tensor leaky(const torch::Tensor& x) {
  return torch::leaky_relu(x, 0.1);
}

}  // namespace

// Shared LSTM encoder over every agent's history; social tensor of the
// neighbours' encodings on the 13 x 3 grid; pooling (conv or fc); the
// target's own dynamics embedding; maneuver heads; LSTM decoder.
struct SocialLstmImpl : torch::nn::Module {
  explicit SocialLstmImpl(const SocialLstmOptions& o)
      : options(o),
        embed(register_module("embed", torch::nn::Linear(o.features(), o.embedding))),
        encoder(register_module(
            "encoder",
            torch::nn::LSTM(
                torch::nn::LSTMOptions(o.embedding, o.encoder_hidden).batch_first(true)))),
        dynamics(
            register_module("dynamics", torch::nn::Linear(o.encoder_hidden, o.dynamics_embedding))),
        decoder(register_module(
            "decoder",
            torch::nn::LSTM(
                torch::nn::LSTMOptions(
                    o.code_width() + (o.maneuvers ? kLateral + kLongitudinal : 0), o.decoder_hidden)
                    .batch_first(true)))),
        head(register_module("head", torch::nn::Linear(o.decoder_hidden, 5))) {
    if (o.conv_pooling) {
      conv = register_module(
          "conv", torch::nn::Conv2d(torch::nn::Conv2dOptions(o.encoder_hidden, o.conv_depth, 3)));
      conv_3x1 = register_module("conv_3x1", torch::nn::Conv2d(torch::nn::Conv2dOptions(
                                                 o.conv_depth, o.conv_3x1_depth, {3, 1})));
      pool = register_module(
          "pool", torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions({2, 1}).padding({1, 0})));
    } else {
      pool_fc = register_module(
          "pool_fc",
          torch::nn::Linear(o.encoder_hidden * kLanes * o.grid_length, o.social_embedding));
    }
    if (o.maneuvers) {
      lateral = register_module("lateral", torch::nn::Linear(o.code_width(), kLateral));
      longitudinal =
          register_module("longitudinal", torch::nn::Linear(o.code_width(), kLongitudinal));
    }
  }

  // features [B, N, T', 3 or 5], cells [B, N] (grid cell or -1) -> code [B, E]
  torch::Tensor encode(const torch::Tensor& features, const torch::Tensor& cells) {
    const int64_t B = features.size(0), N = features.size(1), He = options.encoder_hidden;
    const int64_t L = options.grid_length, C = kLanes * L;
    // Only the targets and the slots that hold a grid cell run the encoder.
    auto is_target = torch::arange(N, cells.options()).unsqueeze(0) == 0;  // [1, N]
    auto used = ((cells >= 0) | is_target).flatten();                      // [B N]
    auto rows = used.nonzero().squeeze(-1);                                // [R]
    auto x = leaky(embed(features.flatten(0, 1).index_select(0, rows)));   // [R, T', emb]
    auto h = std::get<0>(std::get<1>(encoder(x)))[0];                      // h_n [R, He]
    auto all = torch::zeros({B * N, He}, h.options()).index_copy(0, rows, h).view({B, N, He});

    auto own = leaky(dynamics(all.select(1, 0)));  // [B, dyn]
    // Social tensor: cell c = lane * L + row of window b at b * C + c.
    auto flat_cells = cells.flatten();                                // [B N]
    auto in_grid = (flat_cells >= 0).nonzero().squeeze(-1);           // [G]
    auto window = torch::div(in_grid, N, "floor");                    // [G]
    auto slot_of = window * C + flat_cells.index_select(0, in_grid);  // [G]
    auto social = torch::zeros({B * C, He}, h.options())
                      .index_copy(0, slot_of, all.flatten(0, 1).index_select(0, in_grid))
                      .view({B, kLanes, L, He})
                      .permute({0, 3, 2, 1});  // [B, He, L, 3]: rows along the road, lanes across
    torch::Tensor pooled;
    if (options.conv_pooling) {
      pooled = pool(leaky(conv_3x1(leaky(conv(social))))).flatten(1);  // [B, social_width]
    } else {
      pooled = leaky(pool_fc(social.flatten(1)));  // [B, social_embedding]
    }
    return torch::cat({pooled, own}, -1);  // [B, E]
  }

  // code [R, E] (+ maneuver one-hots [R, 5]) -> raw Gaussian [R, S, 5] in scale units
  torch::Tensor decode(const torch::Tensor& input, int64_t steps) {
    auto gates = zoo::nn::lstm_input_gates(decoder, input);  // [R, 4 Hd], once per row
    auto h = zoo::nn::lstm_unroll(decoder, gates, steps);    // [R, S, Hd]
    auto g = zoo::nn::bivariate_activation(head(h));         // [R, S, 5]
    if (!options.displacements) return g;
    // Per-step displacements summed into positions (sigma, rho per step).
    return torch::cat({g.slice(-1, 0, 2).cumsum(1), g.slice(-1, 2, 5)}, -1);
  }

  SocialLstmOptions options;
  torch::nn::Linear embed;
  torch::nn::LSTM encoder;
  torch::nn::Linear dynamics;
  torch::nn::LSTM decoder;
  torch::nn::Linear head;
  torch::nn::Conv2d conv{nullptr}, conv_3x1{nullptr};
  torch::nn::MaxPool2d pool{nullptr};
  torch::nn::Linear pool_fc{nullptr};
  torch::nn::Linear lateral{nullptr}, longitudinal{nullptr};
};

Schema SocialLstmModel::schema(Kind kind) {
  const bool cs = kind == Kind::CsLstm;  // S-LSTM and CS-LSTM differ in their defaults
  return Schema()
      .integer("embedding", 32, 1, "input embedding width")
      .integer("encoder_hidden", 64, 1, "encoder LSTM (target and neighbours)")
      .integer("decoder_hidden", 128, 1, "decoder LSTM")
      .integer("dynamics_embedding", 32, 1, "the target's own encoding after its linear layer")
      .choice("pooling", {"conv", "fc"}, cs ? "conv" : "fc", "social pooling")
      .integer("conv_depth", 64, 1, "channels of the 3 x 3 convolution (conv)")
      .integer("conv_3x1_depth", 16, 1, "channels of the 3 x 1 convolution (conv)")
      .integer("social_embedding", 80, 1, "width of the fully connected pooling (fc)")
      .flag("maneuvers", cs, "the 3 x 2 maneuver-based decoder")
      .choice("decoder_output", {"position", "displacement"}, "position",
              "what the decoder's steps are: positions or displacements from the last one")
      .integer("grid_length", 13, 1, "grid cells along the road; at least 5 with conv pooling")
      .positive("grid_cell", 4.572, "m per grid cell (15 ft)")
      .integer("pretrain_epochs", 5, 0, "MSE epochs before the NLL")
      .integer("frame_stride", 2, 1, "data frames per network step")
      .positive("position_scale", 10.0, "metres per network unit")
      .flag("velocity_input", true,
            "the history's (vx, vy) as two more input channels (false: positions and the flag "
            "only, as Deo & Trivedi)")
      .positive("velocity_scale", 10.0, "m/s per network unit (read only with velocity_input)")
      .extend(zoo::nn::future_anchor_schema());
}

SocialLstmModel::SocialLstmModel(const Config& config, Kind kind)
    : name_(kind == Kind::CsLstm ? "cslstm" : "slstm") {
  const Options in(config, schema(kind));
  SocialLstmOptions o;
  o.embedding = in.integer("embedding");
  o.encoder_hidden = in.integer("encoder_hidden");
  o.decoder_hidden = in.integer("decoder_hidden");
  o.dynamics_embedding = in.integer("dynamics_embedding");
  o.conv_pooling = in.choice("pooling") == "conv";
  o.conv_depth = in.integer("conv_depth");
  o.conv_3x1_depth = in.integer("conv_3x1_depth");
  o.social_embedding = in.integer("social_embedding");
  o.maneuvers = in.flag("maneuvers");
  o.displacements = in.choice("decoder_output") == "displacement";
  o.velocities = in.flag("velocity_input");
  o.grid_length = in.integer("grid_length");
  if (o.conv_pooling && o.grid_length < 5)
    config.fail("grid_length", fmt::format("expected an integer >= 5, got {}", o.grid_length));
  grid_.length = o.grid_length;
  grid_.cell = in.number("grid_cell");
  maneuvers_ = o.maneuvers;
  pretrain_epochs_ = in.integer("pretrain_epochs");
  nll_ = pretrain_epochs_ == 0;
  position_scale_ = in.number("position_scale");
  velocity_scale_ = in.number("velocity_scale");
  anchor_ = zoo::nn::future_anchor_from_config(config);
  stride_.stride = in.integer("frame_stride");
  net_ = std::make_shared<SocialLstmImpl>(o);
}

SocialLstmModel::~SocialLstmModel() = default;

std::shared_ptr<torch::nn::Module> SocialLstmModel::module() {
  return net_;
}

bool SocialLstmModel::begin_epoch(int64_t epoch) {
  nll_ = epoch >= pretrain_epochs_;
  return epoch == pretrain_epochs_ && epoch > 0;
}

std::map<std::string, std::string> SocialLstmModel::notes() const {
  if (maneuvers_) return {{"point", "mean of the most probable of 3 x 2 maneuvers"}};
  return {{"point", "Gaussian mean"}};
}

at::Tensor SocialLstmModel::longitudinal_maneuver(const Batch& batch, double braking_ratio) {
  const int64_t T = batch.history_frames(), F = batch.future_frames();
  auto frames = [](int64_t n, const at::Tensor& like) {
    return torch::arange(n, like.options().dtype(torch::kLong)).unsqueeze(0);  // [1, n]
  };
  auto hist_mask = batch.history_mask.select(1, 0);  // [B, T]
  auto fut_mask = batch.future_mask.select(1, 0);    // [B, F]
  auto none = torch::full({}, -1, hist_mask.options().dtype(torch::kLong));
  auto first = torch::where(hist_mask, frames(T, hist_mask), torch::full({}, T, none.options()))
                   .amin(1);                                                // [B]
  auto last = torch::where(hist_mask, frames(T, hist_mask), none).amax(1);  // [B]
  auto end = torch::where(fut_mask, frames(F, fut_mask), none).amax(1);     // [B]
  auto x_hist = batch.history.select(1, 0).select(-1, 0);                   // [B, T]
  auto x_fut = batch.future.select(1, 0).select(-1, 0);                     // [B, F]
  auto at = [](const torch::Tensor& x, const torch::Tensor& i) {
    return x.gather(1, i.clamp_min(0).unsqueeze(1)).squeeze(1);  // [B]
  };
  auto x_last = at(x_hist, last);
  auto v_hist = (x_last - at(x_hist, first)) / (last - first).clamp_min(1);  // m per frame
  auto v_fut = (at(x_fut, end) - x_last) / (end + T - last).clamp_min(1);    // m per frame
  auto known = (last > first) & (end >= 0) & (v_hist > 0);
  return (known & (v_fut < braking_ratio * v_hist)).to(torch::kLong);  // [B]
}

namespace {

// The network's inputs: the strided history of every slot, target-centred
// positions over `scale`, velocities (if fed) over `velocity_scale`.
torch::Tensor input_features(const Batch& batch, const FrameStride& stride, double scale,
                             bool velocities, double velocity_scale) {
  auto frames = stride.history_frames(batch.history_frames(), batch.history.device());
  auto h = batch.history.index_select(2, frames);  // [B, N, T', 4]
  auto seen = batch.history_mask.index_select(2, frames).unsqueeze(-1).to(h.scalar_type());
  auto xy = h.slice(-1, 0, 2) / scale * seen;          // [B, N, T', 2]
  if (!velocities) return torch::cat({xy, seen}, -1);  // [B, N, T', 3]
  auto v = h.slice(-1, 2, 4) / velocity_scale * seen;  // [B, N, T', 2]
  return torch::cat({xy, v, seen}, -1);                // [B, N, T', 5]
}

torch::Tensor one_hot_float(const torch::Tensor& label, int64_t classes) {
  return torch::one_hot(label, classes).to(torch::kFloat);
}

}  // namespace

// Modes, mode index = longitudinal * 3 + lateral (Deo & Trivedi's order):
// each (lateral, longitudinal) pair decoded from the same code.
Prediction SocialLstmModel::predict(const Batch& batch, const PredictOptions&) {
  c10::InferenceMode inference;  // no autograd bookkeeping: fewer costs per op
  zoo::nn::EvalScope eval(*net_);
  const int64_t B = batch.batch_size(), N = batch.history.size(1), F = batch.future_frames();
  const int64_t S = stride_.future_steps(F);
  auto code = net_->encode(
      input_features(batch, stride_, position_scale_, net_->options.velocities, velocity_scale_),
      social_grid_cells(batch, grid_));  // [B, E]
  torch::Tensor g, prob;                 // [B, M, F, 5], [B, M]
  if (maneuvers_) {
    const int64_t M = kLateral * kLongitudinal;
    auto mode = torch::arange(M, batch.maneuver.options());                        // [M]
    auto lat = one_hot_float(mode.remainder(kLateral), kLateral);                  // [M, 3]
    auto lon = one_hot_float(torch::div(mode, kLateral, "floor"), kLongitudinal);  // [M, 2]
    auto input = torch::cat({code.unsqueeze(1).expand({B, M, code.size(-1)}),
                             torch::cat({lat, lon}, -1).unsqueeze(0).expand({B, M, 5})},
                            -1);                      // [B, M, E+5]
    auto raw = net_->decode(input.flatten(0, 1), S);  // [B M, S, 5]
    g = stride_.upsample(raw, F).view({B, M, F, 5});
    auto p_lat = torch::softmax(net_->lateral(code), -1);          // [B, 3]
    auto p_lon = torch::softmax(net_->longitudinal(code), -1);     // [B, 2]
    prob = (p_lon.unsqueeze(-1) * p_lat.unsqueeze(1)).flatten(1);  // [B, M]: lon * 3 + lat
  } else {
    g = stride_.upsample(net_->decode(code, S), F).unsqueeze(1);  // [B, 1, F, 5]
    prob = torch::ones({B, 1}, g.options());
  }
  // Scale units -> metres on the target's anchor; rho stays.
  auto anchor = zoo::nn::future_anchor(batch, anchor_).select(1, 0);  // [B, F, 2]
  g = torch::cat({g.slice(-1, 0, 2) * position_scale_ + anchor.unsqueeze(1),
                  g.slice(-1, 2, 4) * position_scale_, g.slice(-1, 4, 5)},
                 -1);
  auto target = batch.agent_mask.select(1, 0).to(g.scalar_type());  // [B]
  g = g * target.view({B, 1, 1, 1});
  prob = prob * target.view({B, 1});
  auto best = prob.argmax(-1);  // [B]
  auto point = g.slice(-1, 0, 2)
                   .gather(1, best.view({B, 1, 1, 1}).expand({B, 1, F, 2}))
                   .squeeze(1);                  // [B, F, 2]
  auto to_slots = [&](const torch::Tensor& t) {  // [B, ...] -> [B, N, ...], slot 0 only
    std::vector<int64_t> shape{B, N - 1};
    for (int64_t d = 1; d < t.dim(); ++d)
      shape.push_back(t.size(d));
    return torch::cat({t.unsqueeze(1), torch::zeros(shape, t.options())}, 1);
  };
  Prediction p;
  p.point = to_slots(point);                           // [B, N, F, 2]
  p.modes = to_slots(g.slice(-1, 0, 2).contiguous());  // [B, N, M, F, 2]
  p.mode_prob = to_slots(prob);                        // [B, N, M]
  p.gaussian = to_slots(g);                            // [B, N, M, F, 5]
  return p;
}

// The true maneuver's Gaussian (or the only one) at the coarse future
// frames: squared error (m^2) while pre-training, then the NLL (scale
// units) plus the maneuvers' cross entropies.
LossTerms SocialLstmModel::loss(const Batch& batch) {
  const int64_t F = batch.future_frames(), S = stride_.future_steps(F);
  auto code = net_->encode(
      input_features(batch, stride_, position_scale_, net_->options.velocities, velocity_scale_),
      social_grid_cells(batch, grid_));  // [B, E]
  auto input = code;
  torch::Tensor lateral, longitudinal;  // [B] int64
  if (maneuvers_) {
    lateral = batch.maneuver.select(1, 0);
    longitudinal = longitudinal_maneuver(batch);
    input = torch::cat(
        {code, one_hot_float(lateral, kLateral), one_hot_float(longitudinal, kLongitudinal)},
        -1);  // [B, E + 5]
  }
  auto frames = stride_.future_frames(F, code.device());        // [S']
  auto g = net_->decode(input, S).slice(1, 0, frames.size(0));  // [B, S', 5]
  // The network decodes the departure from the target's anchor.
  auto anchor = zoo::nn::future_anchor(batch, anchor_).select(1, 0);  // [B, F, 2]
  auto truth =
      (batch.future.select(1, 0) - anchor).index_select(1, frames) / position_scale_;  // [B, S', 2]
  auto mask = batch.future_mask.select(1, 0).index_select(1, frames) &
              batch.agent_mask.select(1, 0).unsqueeze(1);  // [B, S']
  auto count = mask.sum().clamp_min(1).to(g.scalar_type());
  auto zeros = torch::zeros({}, g.options());
  auto error = truth - g.slice(-1, 0, 2);  // [B, S', 2]
  auto mse = torch::where(mask, error.pow(2).sum(-1), zeros).sum() / count *
             (position_scale_ * position_scale_);                                       // m^2
  auto nll_frames = zoo::nn::bivariate_nll(error, g.slice(-1, 2, 4), g.select(-1, 4));  // [B, S']
  auto nll = torch::where(mask, nll_frames, zeros).sum() / count;
  LossTerms terms{{"mse", nll_ ? mse.detach() : mse}, {"nll", nll_ ? nll : nll.detach()}};
  auto total = nll_ ? nll : mse;
  if (maneuvers_) {
    auto ce_lat = torch::nn::functional::cross_entropy(net_->lateral(code), lateral);
    auto ce_lon = torch::nn::functional::cross_entropy(net_->longitudinal(code), longitudinal);
    terms["lateral_ce"] = nll_ ? ce_lat : ce_lat.detach();
    terms["longitudinal_ce"] = nll_ ? ce_lon : ce_lon.detach();
    if (nll_) total = total + ce_lat + ce_lon;
  }
  terms["total"] = total;
  return terms;
}

}  // namespace zoo::baselines
