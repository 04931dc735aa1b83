// The intention predictor and the multi-modal decoder (the generator), and
// the losses L_pred and L_int.
#include <cmath>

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
  gru = register_module(
      "gru",
      torch::nn::GRU(torch::nn::GRUOptions(in + kModes, o.decoder_hidden).batch_first(true)));
  out1 = register_module("out1", torch::nn::Linear(o.decoder_hidden, o.decoder_hidden));
  out2 = register_module("out2", torch::nn::Linear(o.decoder_hidden, kOutputs));
}

MultiModalDecoderImpl::Output MultiModalDecoderImpl::forward(const torch::Tensor& h,
                                                             const Batch& batch) {
  const int64_t B = h.size(0), N = h.size(1), D = h.size(2), F = batch.future_frames();
  // Intention predictor: two MLP layers to the latent, the lateral head, the
  // feasibility mask as -inf logits, the softmax (eq. M^).
  auto z = torch::relu(int2(torch::relu(int1(h))));                       // [B, N, latent]
  auto logits = lateral(z).masked_fill(~batch.lane_feasible, -INFINITY);  // [B, N, 3]
  auto mode_prob = torch::softmax(logits, -1);                            // [B, N, 3]

  // eq. W_hid = softmax(W_map (x) M^): per agent and mode, a softmax over the
  // D channels of M^_m W_map[m], rescaled so that a uniform gate is 1.
  auto w_hid = torch::softmax(mode_prob.unsqueeze(-1) * w_map, -1) * static_cast<double>(D);
  // eq. H_dec = W_hid . H~ (channel-wise), with the mode's one-hot appended.
  auto h_dec = w_hid * h.unsqueeze(2);  // [B, N, 3, D]
  auto one_hot = torch::eye(kModes, h.options()).expand({B, N, kModes, kModes});
  auto input = torch::cat({h_dec, one_hot}, -1).view({B * N * kModes, 1, D + kModes});
  auto decoded = std::get<0>(gru(input.expand({B * N * kModes, F, D + kModes}).contiguous()));
  auto raw = out2(torch::relu(out1(decoded))).view({B, N, kModes, F, kOutputs});

  auto [last, seen] = last_positions(batch);  // [B, N, 2]
  auto mean = last.view({B, N, 1, 1, 2}) +
              (raw.slice(-1, 0, 2) * o.position_scale).cumsum(3);  // [B, N, 3, F, 2]
  auto sigma = raw.slice(-1, 2, 4).clamp(-8.0, 8.0).exp() * o.position_scale;
  auto rho = 0.999 * torch::tanh(raw.slice(-1, 4, 5));
  return {mode_prob, torch::cat({mean, sigma, rho}, -1)};  // [B, N, 3], [B, N, 3, F, 5]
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

torch::Tensor loss_agents(const Batch& batch, const GiraffeOptions& o) {
  auto rows = batch.agent_mask & batch.history_mask.any(-1) & batch.future_mask.any(-1);  // [B, N]
  if (!o.all_agents)
    rows = rows & (torch::arange(rows.size(1), rows.options().dtype(torch::kLong)) == 0);
  return rows;
}

std::pair<torch::Tensor, torch::Tensor> prediction_losses(const torch::Tensor& mode_prob,
                                                          const torch::Tensor& gaussian,
                                                          const Batch& batch,
                                                          const GiraffeOptions& o) {
  const int64_t B = gaussian.size(0), N = gaussian.size(1), F = gaussian.size(3);
  auto rows = loss_agents(batch, o);        // [B, N]
  auto label = batch.maneuver.clamp(0, 2);  // [B, N]
  auto zeros = torch::zeros({}, gaussian.options());

  // L_pred: the ground-truth mode's Gaussian against the observed future.
  auto index = label.view({B, N, 1, 1, 1}).expand({B, N, 1, F, 5});
  auto g = gaussian.gather(2, index).squeeze(2);       // [B, N, F, 5]
  auto mask = batch.future_mask & rows.unsqueeze(-1);  // [B, N, F]
  auto count = mask.sum().clamp_min(1).to(gaussian.scalar_type());
  auto error = batch.future - g.slice(-1, 0, 2);  // [B, N, F, 2]
  torch::Tensor l_pred;
  if (!o.nll) {
    l_pred = torch::where(mask, error.pow(2).sum(-1), zeros).sum() / count;  // m^2
  } else {  // bivariate Gaussian NLL in position_scale units
    auto d = error / o.position_scale;
    auto s = (g.slice(-1, 2, 4) / o.position_scale).clamp_min(1e-6);  // [B, N, F, 2]
    auto rho = g.select(-1, 4);                                       // [B, N, F]
    auto one_minus_rho2 = 1.0 - rho.pow(2);
    auto zx = d.select(-1, 0) / s.select(-1, 0), zy = d.select(-1, 1) / s.select(-1, 1);
    auto q = zx.pow(2) + zy.pow(2) - 2.0 * rho * zx * zy;
    auto nll = std::log(2.0 * M_PI) + s.log().sum(-1) + 0.5 * one_minus_rho2.log() +
               q / (2.0 * one_minus_rho2);  // [B, N, F]
    l_pred = torch::where(mask, nll, zeros).sum() / count;
  }

  // L_int: cross entropy of the maneuver over the feasible modes.
  auto feasible = batch.lane_feasible.gather(2, label.unsqueeze(-1)).squeeze(-1);  // [B, N]
  auto int_rows = rows & feasible;
  auto p = mode_prob.gather(2, label.unsqueeze(-1)).squeeze(-1);  // [B, N]
  auto ce = -p.clamp_min(1e-12).log();
  auto l_int = torch::where(int_rows, ce, zeros).sum() /
               int_rows.sum().clamp_min(1).to(gaussian.scalar_type());
  return {l_pred, l_int};
}

// ---- component ----

GiraffeGenerator::GiraffeGenerator(const Config& config)
    : options_(std::make_unique<GiraffeOptions>(parse_options(config))) {
  const int64_t in = config.get_int("in_features", 2 * options_->hidden);
  if (in < 1) config.fail("in_features", "expected an integer >= 1, got " + std::to_string(in));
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
  auto [l_pred, l_int] =
      prediction_losses(prediction.mode_prob, prediction.gaussian, batch, *options_);
  return {{"total", options_->w_pred * l_pred + options_->w_int * l_int},
          {"pred", l_pred},
          {"int", l_int}};
}

}  // namespace zoo::giraffe
