#include "maneuver_model.h"

#include <utility>
#include <vector>

#include <torch/torch.h>

#include <zoo/nn/eval_scope.h>
#include <zoo/nn/gaussian.h>

#include "maneuver_parts.h"

namespace zoo::baselines {

Schema ManeuverModel::decoder_schema(bool maneuvers, int64_t pretrain_epochs) {
  return Schema()
      .integer("decoder_hidden", 128, 1, 4096, "decoder LSTM")
      .flag("maneuvers", maneuvers, "the 3 x 2 maneuver-based decoder")
      .choice("decoder_output", {"position", "displacement"}, "position",
              "what the decoder's steps are: positions or displacements from the last one")
      .integer("pretrain_epochs", pretrain_epochs, 0, 100000, "MSE epochs before the NLL");
}

Schema ManeuverModel::input_schema() {
  return Schema()
      .integer("frame_stride", 2, 1, 100, "data frames per network step")
      .positive("position_scale", 10.0, "metres per network unit")
      .flag("velocity_input", true,
            "the history's (vx, vy) as two more input channels (false: positions and the flag "
            "only, as Deo & Trivedi)")
      .positive("velocity_scale", 10.0, "m/s per network unit (read only with velocity_input)")
      .extend(zoo::nn::future_anchor_schema());
}

ManeuverModel::ManeuverModel(std::string name, const Options& in)
    : name_(std::move(name)),
      maneuvers_(in.flag("maneuvers")),
      pretrain_epochs_(in.integer("pretrain_epochs")),
      nll_(pretrain_epochs_ == 0),
      position_scale_(in.number("position_scale")),
      velocities_(in.flag("velocity_input")),
      velocity_scale_(in.number("velocity_scale")),
      anchor_(zoo::nn::future_anchor_from_config(in.config())) {
  stride_.stride = in.integer("frame_stride");
}

ManeuverModel::~ManeuverModel() = default;

bool ManeuverModel::begin_epoch(int64_t epoch) {
  nll_ = epoch >= pretrain_epochs_;
  return epoch == pretrain_epochs_ && epoch > 0;
}

std::map<std::string, std::string> ManeuverModel::notes() const {
  if (maneuvers_) return {{"point", "mean of the most probable of 3 x 2 maneuvers"}};
  return {{"point", "Gaussian mean"}};
}

at::Tensor ManeuverModel::longitudinal_maneuver(const Batch& batch, double braking_ratio) {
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

at::Tensor ManeuverModel::input_features(const Batch& batch) const {
  auto frames = stride_.history_frames(batch.history_frames(), batch.history.device());
  auto h = batch.history.index_select(2, frames);  // [B, N, T', 4]
  auto seen = batch.history_mask.index_select(2, frames).unsqueeze(-1).to(h.scalar_type());
  auto xy = h.slice(-1, 0, 2) / position_scale_ * seen;  // [B, N, T', 2]
  if (!velocities_) return torch::cat({xy, seen}, -1);   // [B, N, T', 3]
  auto v = h.slice(-1, 2, 4) / velocity_scale_ * seen;   // [B, N, T', 2]
  return torch::cat({xy, v, seen}, -1);                  // [B, N, T', 5]
}

namespace {

torch::Tensor one_hot_float(const torch::Tensor& label, int64_t classes) {
  return torch::one_hot(label, classes).to(torch::kFloat);
}

}  // namespace

// Modes, mode index = longitudinal * 3 + lateral (Deo & Trivedi's order):
// each (lateral, longitudinal) pair decoded from the same code.
Prediction ManeuverModel::predict(const Batch& batch, const PredictOptions&) {
  c10::InferenceMode inference;  // no autograd bookkeeping: fewer costs per op
  zoo::nn::EvalScope eval(*module());
  const int64_t B = batch.batch_size(), N = batch.history.size(1), F = batch.future_frames();
  const int64_t S = stride_.future_steps(F);
  ManeuverDecoder& dec = decoder();
  auto code = encode(batch);  // [B, E]
  torch::Tensor g, prob;      // [B, M, F, 5], [B, M]
  if (maneuvers_) {
    const int64_t M = kLateral * kLongitudinal;
    auto mode = torch::arange(M, batch.maneuver.options());                        // [M]
    auto lat = one_hot_float(mode.remainder(kLateral), kLateral);                  // [M, 3]
    auto lon = one_hot_float(torch::div(mode, kLateral, "floor"), kLongitudinal);  // [M, 2]
    auto input = torch::cat({code.unsqueeze(1).expand({B, M, code.size(-1)}),
                             torch::cat({lat, lon}, -1).unsqueeze(0).expand({B, M, 5})},
                            -1);                    // [B, M, E+5]
    auto raw = dec.decode(input.flatten(0, 1), S);  // [B M, S, 5]
    g = stride_.upsample(raw, F).view({B, M, F, 5});
    auto p_lat = torch::softmax(dec.lateral(code), -1);            // [B, 3]
    auto p_lon = torch::softmax(dec.longitudinal(code), -1);       // [B, 2]
    prob = (p_lon.unsqueeze(-1) * p_lat.unsqueeze(1)).flatten(1);  // [B, M]: lon * 3 + lat
  } else {
    g = stride_.upsample(dec.decode(code, S), F).unsqueeze(1);  // [B, 1, F, 5]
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
LossTerms ManeuverModel::loss(const Batch& batch) {
  const int64_t F = batch.future_frames(), S = stride_.future_steps(F);
  ManeuverDecoder& dec = decoder();
  auto code = encode(batch);  // [B, E]
  auto input = code;
  torch::Tensor lateral, longitudinal;  // [B] int64
  if (maneuvers_) {
    lateral = batch.maneuver.select(1, 0);
    longitudinal = longitudinal_maneuver(batch);
    input = torch::cat(
        {code, one_hot_float(lateral, kLateral), one_hot_float(longitudinal, kLongitudinal)},
        -1);  // [B, E + 5]
  }
  auto frames = stride_.future_frames(F, code.device());      // [S']
  auto g = dec.decode(input, S).slice(1, 0, frames.size(0));  // [B, S', 5]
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
    auto ce_lat = torch::nn::functional::cross_entropy(dec.lateral(code), lateral);
    auto ce_lon = torch::nn::functional::cross_entropy(dec.longitudinal(code), longitudinal);
    terms["lateral_ce"] = nll_ ? ce_lat : ce_lat.detach();
    terms["longitudinal_ce"] = nll_ ? ce_lon : ce_lon.detach();
    if (nll_) total = total + ce_lat + ce_lon;
  }
  terms["total"] = total;
  return terms;
}

}  // namespace zoo::baselines
