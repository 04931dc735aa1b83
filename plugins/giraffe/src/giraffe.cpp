// The model "giraffe": agent graph -> DGCN encoder -> intention predictor and
// multi-modal decoder; loss w_pred L_pred + w_int L_int + w_fut L_fut.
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

namespace {

struct Forward {
  Encoding encoding;
  MultiModalDecoderImpl::Output output;
};

Forward run(GiraffeNetImpl& net, const GiraffeOptions& o, const Batch& batch) {
  auto [positions, seen] = last_positions(batch);
  auto adjacency =
      distance_adjacency(positions, batch.agent_mask & seen, o.graph_radius, o.graph_scale);
  Forward f;
  f.encoding = net.encoder->forward(batch, adjacency);   // H~ [B, N, 2H]
  f.output = net.decoder->forward(f.encoding.h, batch);  // M^, Gaussians
  return f;
}

}  // namespace

GiraffeModel::GiraffeModel(const Config& config)
    : options_(std::make_unique<GiraffeOptions>(parse_options(config))) {
  net_ = GiraffeNet(*options_).ptr();
}
GiraffeModel::~GiraffeModel() = default;
std::shared_ptr<torch::nn::Module> GiraffeModel::module() {
  return net_;
}

Prediction GiraffeModel::predict(const Batch& batch, const PredictOptions&) {
  torch::NoGradGuard no_grad;
  EvalScope eval(*net_);
  PredictionTensors t = to_prediction(run(*net_, *options_, batch).output, batch);
  Prediction p;
  p.modes = t.modes, p.mode_prob = t.mode_prob, p.point = t.point, p.gaussian = t.gaussian;
  return p;
}

LossTerms GiraffeModel::loss(const Batch& batch) {
  const GiraffeOptions& o = *options_;
  Forward f = run(*net_, o, batch);
  auto [l_pred, l_int] = prediction_losses(f.output.mode_prob, f.output.gaussian, batch, o);
  // L_fut: the predicted future interaction graph A^F against the one the
  // ground-truth futures give, over pairs of agents present in the history.
  auto [target, valid] = future_adjacency(batch, o.graph_radius, o.graph_scale);  // [B, N, N]
  auto present = batch.agent_mask & batch.history_mask.any(-1);                   // [B, N]
  valid = valid & present.unsqueeze(2) & present.unsqueeze(1);
  auto zeros = torch::zeros({}, target.options());
  auto l_fut = torch::where(valid, (f.encoding.future_weights - target).pow(2), zeros).sum() /
               valid.sum().clamp_min(1).to(target.scalar_type());
  auto total = o.w_pred * l_pred + o.w_int * l_int + o.w_fut * l_fut;
  return {{"total", total}, {"pred", l_pred}, {"int", l_int}, {"fut", l_fut}};
}

}  // namespace zoo::giraffe
