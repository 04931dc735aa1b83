// The model "giraffe": agent graph -> DGCN encoder -> intention predictor and
// multi-modal decoder; loss w_pred L_pred + w_int L_int + w_fut L_fut.
#include <zoo/registry.h>
#include <optional>

#include "components.h"
#include "nets.h"

namespace zoo::giraffe {

// The whole network: one module so that a checkpoint holds every parameter.
struct GiraffeNetImpl : torch::nn::Module {
  explicit GiraffeNetImpl(const GiraffeOptions& o)
      : encoder(register_module("encoder", DgcnEncoderNet(o))),
        decoder(register_module("decoder", MultiModalDecoder(2 * o.hidden, o))) {}
  DgcnEncoderNet encoder;
  MultiModalDecoder decoder;
};
TORCH_MODULE(GiraffeNet);

GiraffeModel::GiraffeModel(const Config& config, const WindowSpec& window)
    : options_(std::make_unique<GiraffeOptions>(parse_options(config, GiraffeModel::schema()))),
      window_(window) {
  net_ = GiraffeNet(*options_).ptr();
}

std::map<std::string, std::vector<int64_t>> GiraffeModel::offered_extras() const {
  const int64_t h = 2 * options_->hidden;  // H~
  return {{extras::kEmbeddings, {h}},
          {extras::kBehaviorFeatures, {kNumManeuvers, h + 1 + 2 * window_.future}}};
}
GiraffeModel::~GiraffeModel() = default;
std::shared_ptr<torch::nn::Module> GiraffeModel::module() {
  return net_;
}

Prediction GiraffeModel::predict(const Batch& batch, const PredictOptions& options) {
  zoo::nn::PredictScope scope(*net_, options.keep_grad);
  auto h = net_->encoder->forward(batch, agent_adjacency(batch, *options_)).h;  // [B, N, 2H]
  auto out = net_->decoder->forward(h, batch, options.target_only);
  PredictionTensors t = to_prediction(out, batch);
  Prediction p;
  p.modes = t.modes, p.mode_prob = t.mode_prob, p.point = t.point, p.gaussian = t.gaussian;
  p.extras[extras::kEmbeddings] = h;  // H~ [B, N, 2H]
  // Every agent's candidates: not with target_only (a stage that reads them
  // asks for every slot, as RHINO does).
  if (!options.target_only)
    p.extras[extras::kBehaviorFeatures] =
        behavior_features(h, t.mode_prob, t.modes, batch, *options_);  // [B, N, 3, 2H + 1 + 2F]
  return p;
}

LossTerms GiraffeModel::loss(const Batch& batch) {
  const GiraffeOptions& o = *options_;
  auto encoding = net_->encoder->forward(batch, agent_adjacency(batch, o));
  const auto& h = encoding.h;                           // [B, N, 2H]
  auto mode_prob = net_->decoder->intention(h, batch);  // [B, N, 3]
  // Decode only the rows L_pred scores: each loss agent's ground-truth mode.
  LossRows rows = loss_rows(batch, o);
  auto pick = [&](const torch::Tensor& t) { return t.flatten(0, 1).index_select(0, rows.index); };
  auto p = pick(mode_prob).gather(1, rows.label.unsqueeze(-1)).squeeze(-1);  // [R]
  auto g = net_->decoder->decode(pick(h), p, rows.label,
                                 pick(zoo::nn::future_anchor(batch, o.anchor)));  // [R, F, 5]
  auto [l_pred, l_int] = prediction_losses(mode_prob, g, rows, batch, o);
  // L_fut: the predicted future interaction graph A^F against the one the
  // ground-truth futures give, over pairs of agents present in the history.
  auto [target, valid] = future_adjacency(batch, o.graph_radius, o.graph_scale);  // [B, N, N]
  auto present = batch.agent_mask & batch.history_mask.any(-1);                   // [B, N]
  valid = valid & present.unsqueeze(2) & present.unsqueeze(1);
  auto zeros = torch::zeros({}, target.options());
  auto l_fut = torch::where(valid, (encoding.future_weights - target).pow(2), zeros).sum() /
               valid.sum().clamp_min(1).to(target.scalar_type());
  auto total = o.w_pred * l_pred + o.w_int * l_int + o.w_fut * l_fut;
  return {{"total", total}, {"pred", l_pred}, {"int", l_int}, {"fut", l_fut}};
}

ZOO_REGISTER(models, GiraffeModel, "giraffe",
             "GIRAFFE: DGCN interaction encoder, intention predictor, multi-modal decoder");

}  // namespace zoo::giraffe
