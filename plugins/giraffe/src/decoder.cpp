// The intention predictor and the multi-modal decoder (the generator), and
// the losses L_pred and L_int.
#include <cmath>

#include <zoo/nn/gaussian.h>
#include <zoo/nn/linear.h>
#include <zoo/registry.h>

#include "components.h"
#include "nets.h"

namespace zoo::giraffe {

namespace {
constexpr int64_t kModes = 3;    // L, K, R
constexpr int64_t kOutputs = 5;  // per step: dx, dy, log sigma_x, log sigma_y, rho (raw)
}  // namespace

MultiModalDecoderImpl::MultiModalDecoderImpl(int64_t in, const GiraffeOptions& options)
    : o(options) {
  int1 = register_module("int1", torch::nn::Linear(in, o.latent));
  int2 = register_module("int2", torch::nn::Linear(o.latent, o.latent));
  lateral = register_module("lateral", torch::nn::Linear(o.latent, kModes));
  w_map = register_parameter("w_map", torch::randn({kModes, in}) * 0.1);
  gru = register_module("gru", zoo::nn::ProjectedGru(in + kModes, o.decoder_hidden));
  out1 = register_module("out1", torch::nn::Linear(o.decoder_hidden, o.decoder_hidden));
  out2 = register_module("out2", torch::nn::Linear(o.decoder_hidden, kOutputs));
}

torch::Tensor MultiModalDecoderImpl::intention(const torch::Tensor& h, const Batch& batch) {
  // Two MLP layers to the latent, the lateral head, the feasibility mask as
  // -inf logits, the softmax (eq. M^).
  auto z = zoo::nn::linear(*int2, zoo::nn::linear(*int1, h).relu_()).relu_();  // [B, N, latent]
  auto logits = lateral(z).masked_fill(~batch.lane_feasible, -INFINITY);       // [B, N, 3]
  return torch::softmax(logits, -1);                                           // [B, N, 3]
}

torch::Tensor MultiModalDecoderImpl::decode(const torch::Tensor& h, const torch::Tensor& p,
                                            const torch::Tensor& mode,
                                            const torch::Tensor& anchor) {
  const int64_t D = h.size(1), F = anchor.size(1);
  // eq. W_hid = softmax(W_map (x) M^): for the row's mode m, a softmax over
  // the D channels of M^_m W_map[m], rescaled so that a uniform gate is 1.
  auto w_hid = torch::softmax(p.unsqueeze(-1) * w_map.index_select(0, mode), -1) *
               static_cast<double>(D);  // [R, D]
  // eq. H_dec = W_hid . H~ (channel-wise), with the mode's one-hot appended;
  // the same input at every step, so the GRU projects it once.
  auto one_hot = torch::one_hot(mode, kModes).to(h.scalar_type());              // [R, 3]
  auto decoded = gru->unroll(torch::cat({w_hid * h, one_hot}, -1), F).outputs;  // [R, F, Hd]
  // The two largest products of the model (R F rows): on zoo's packed kernels
  // in fp32, reading the states in the GRU's (time-major) storage order.
  auto raw = zoo::nn::linear_relu_linear(*out1, *out2, decoded);            // [R, F, 5]
  auto mean = anchor + (raw.slice(-1, 0, 2) * o.position_scale).cumsum(1);  // [R, F, 2]
  auto sigma = raw.slice(-1, 2, 4).clamp(-8.0, 8.0).exp() * o.position_scale;
  auto rho = 0.999 * torch::tanh(raw.slice(-1, 4, 5));
  return torch::cat({mean, sigma, rho}, -1);  // [R, F, 5]
}

MultiModalDecoderImpl::Output MultiModalDecoderImpl::forward(const torch::Tensor& h,
                                                             const Batch& batch, bool target_only) {
  const int64_t B = h.size(0), N = h.size(1), D = h.size(2), F = batch.future_frames();
  auto mode_prob = intention(h, batch);                                          // [B, N, 3]
  auto seen = last_positions(batch).second;                                      // [B, N]
  auto anchor = zoo::nn::future_anchor(batch, o.anchor).reshape({B, N, F * 2});  // [B, N, F 2]
  // Decode the three modes of the present agents only; absent slots stay 0.
  auto decoded = batch.agent_mask & seen;  // [B, N]
  if (target_only) decoded = decoded & (torch::arange(N, batch.maneuver.options()) == 0);
  auto agents = decoded.reshape({B * N}).nonzero().squeeze(-1);  // [A]
  const int64_t A = agents.size(0);
  auto rows = [&](const torch::Tensor& t, int64_t width) {  // [B, N, width] -> [A 3, width]
    return t.reshape({B * N, width})
        .index_select(0, agents)
        .unsqueeze(1)
        .expand({A, kModes, width})
        .reshape({A * kModes, width});
  };
  auto mode = torch::arange(kModes, h.options().dtype(torch::kLong)).repeat({A});  // [A 3]
  auto p = mode_prob.reshape({B * N, kModes}).index_select(0, agents).reshape({A * kModes});
  auto g =
      decode(rows(h, D), p, mode, rows(anchor, F * 2).view({A * kModes, F, 2}));  // [A 3, F, 5]
  auto gaussian = torch::zeros({B * N, kModes, F, kOutputs}, g.options())
                      .index_copy(0, agents, g.view({A, kModes, F, kOutputs}));
  return {mode_prob, gaussian.view({B, N, kModes, F, kOutputs})};  // [B, N, 3], [B, N, 3, F, 5]
}

PredictionTensors to_prediction(const MultiModalDecoderImpl::Output& out, const Batch& batch) {
  auto [last, seen] = last_positions(batch);
  auto keep = (batch.agent_mask & seen).to(out.gaussian.scalar_type());  // [B, N]
  const int64_t B = keep.size(0), N = keep.size(1), F = out.gaussian.size(3);
  PredictionTensors p;
  p.gaussian = out.gaussian * keep.view({B, N, 1, 1, 1});  // [B, N, 3, F, 5]
  p.modes = p.gaussian.slice(-1, 0, 2).contiguous();       // [B, N, 3, F, 2]
  p.mode_prob = out.mode_prob * keep.unsqueeze(-1);        // [B, N, 3]
  auto best = out.mode_prob.argmax(-1).view({B, N, 1, 1, 1}).expand({B, N, 1, F, 2});
  p.point = p.modes.gather(2, best).squeeze(2);  // [B, N, F, 2]
  return p;
}

LossRows loss_rows(const Batch& batch, const GiraffeOptions& o) {
  auto rows = batch.agent_mask & batch.history_mask.any(-1) & batch.future_mask.any(-1);  // [B, N]
  if (!o.all_agents)
    rows = rows & (torch::arange(rows.size(1), rows.options().dtype(torch::kLong)) == 0);
  LossRows r;
  r.index = rows.reshape({-1}).nonzero().squeeze(-1);                           // [R]
  r.label = batch.maneuver.clamp(0, 2).reshape({-1}).index_select(0, r.index);  // [R]
  return r;
}

torch::Tensor label_gaussians(const torch::Tensor& gaussian, const LossRows& rows) {
  const int64_t F = gaussian.size(3);
  auto flat = gaussian.reshape({-1, kModes, F, kOutputs}).index_select(0, rows.index);
  auto index = rows.label.view({-1, 1, 1, 1}).expand({flat.size(0), 1, F, kOutputs});
  return flat.gather(1, index).squeeze(1);  // [R, F, 5]
}

std::pair<torch::Tensor, torch::Tensor> prediction_losses(const torch::Tensor& mode_prob,
                                                          const torch::Tensor& g,
                                                          const LossRows& rows, const Batch& batch,
                                                          const GiraffeOptions& o) {
  auto zeros = torch::zeros({}, g.options());
  auto pick = [&](const torch::Tensor& t) {  // [B, N, ...] -> [R, ...]
    return t.flatten(0, 1).index_select(0, rows.index);
  };

  // L_pred: the ground-truth mode's Gaussian against the observed future.
  auto mask = pick(batch.future_mask);  // [R, F]
  auto count = mask.sum().clamp_min(1).to(g.scalar_type());
  auto error = pick(batch.future) - g.slice(-1, 0, 2);  // [R, F, 2]
  torch::Tensor l_pred;
  if (!o.nll) {
    l_pred = torch::where(mask, error.pow(2).sum(-1), zeros).sum() / count;  // m^2
  } else {  // bivariate Gaussian NLL in position_scale units
    auto s = (g.slice(-1, 2, 4) / o.position_scale).clamp_min(1e-6);                  // [R, F, 2]
    auto nll = zoo::nn::bivariate_nll(error / o.position_scale, s, g.select(-1, 4));  // [R, F]
    l_pred = torch::where(mask, nll, zeros).sum() / count;
  }

  // L_int: cross entropy of the maneuver over the feasible modes.
  auto label = rows.label.unsqueeze(-1);                                   // [R, 1]
  auto feasible = pick(batch.lane_feasible).gather(1, label).squeeze(-1);  // [R]
  auto p = pick(mode_prob).gather(1, label).squeeze(-1);                   // [R]
  auto ce = -p.clamp_min(1e-12).log();
  auto l_int =
      torch::where(feasible, ce, zeros).sum() / feasible.sum().clamp_min(1).to(g.scalar_type());
  return {l_pred, l_int};
}

// ---- component ----

GiraffeGenerator::GiraffeGenerator(const Config& config)
    : options_(
          std::make_unique<GiraffeOptions>(parse_options(config, GiraffeGenerator::schema()))) {
  const int64_t in = Options(config, GiraffeGenerator::schema()).integer("in_features");
  net_ = MultiModalDecoder(in, *options_).ptr();
}
GiraffeGenerator::~GiraffeGenerator() = default;
std::shared_ptr<torch::nn::Module> GiraffeGenerator::module() {
  return net_;
}

Prediction GiraffeGenerator::generate(const at::Tensor& embeddings, const Batch& batch) {
  PredictionTensors t = to_prediction(net_->forward(embeddings, batch), batch);
  Prediction p;
  p.modes = t.modes, p.mode_prob = t.mode_prob, p.point = t.point, p.gaussian = t.gaussian;
  return p;
}

LossTerms GiraffeGenerator::loss(const Prediction& prediction, const Batch& batch) {
  LossRows rows = loss_rows(batch, *options_);
  auto [l_pred, l_int] = prediction_losses(
      prediction.mode_prob, label_gaussians(prediction.gaussian, rows), rows, batch, *options_);
  return {{"total", options_->w_pred * l_pred + options_->w_int * l_int},
          {"pred", l_pred},
          {"int", l_int}};
}

ZOO_REGISTER(generators, GiraffeGenerator, "giraffe_decoder",
             "GIRAFFE's intention predictor (masked L/K/R) and multi-modal Gaussian decoder");

}  // namespace zoo::giraffe
