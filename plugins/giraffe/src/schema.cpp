// The keys of GIRAFFE's components, declared once (README.md's key tables
// are printed from these by `zoo config schema NAME --markdown`), and
// GiraffeOptions read through them.
#include "components.h"
#include "nets.h"

#include <zoo/nn/rollout.h>

namespace zoo::giraffe {

Schema AgentGraphBuilder::schema() {
  return Schema()
      .positive("graph_radius", 60.0,
                "m; agents farther apart (at their last observed frame) share no edge")
      .positive("graph_scale", 20.0, "m; edge weight exp(-d / graph_scale)");
}

Schema BehaviorGraphBuilder::schema() {
  return AgentGraphBuilder::schema().choice(
      "behavior_relation", {"full", "same"}, "full",
      "Lambda of A^b = A^a (x) Lambda: \"full\" (every behaviour of neighbours linked) or "
      "\"same\" (L to L, K to K, R to R)");
}

namespace {

// The DGCN's own keys (every encoder has them).
Schema diffusion_keys() {
  return Schema()
      .integer("order", 2, 1, 16, "K, the diffusion order (K + 1 terms per direction)")
      .choice("basis", {"diffusion", "chebyshev"}, "diffusion",
              "\"diffusion\": P^k X; \"chebyshev\": T_0 = X, T_1 = P X, T_k = 2 P T_{k-1} - "
              "T_{k-2}");
}

Schema history_keys() {
  return Schema()
      .integer("embedding", 32, 1, 4096, "per-frame input embedding of the history GRU")
      .integer("hidden", 128, 1, 4096,
               "history GRU width and each DGCN branch; H~ has 2 hidden channels")
      .extend(diffusion_keys())
      .positive("position_scale", 10.0, "m per network unit (inputs, displacements, NLL units)")
      .positive("velocity_scale", 10.0, "m/s per network unit");
}

// The intention predictor's and the decoder's keys, less in_features.
Schema decoder_keys() {
  return Schema()
      .integer("latent", 64, 1, 4096, "width of the intention predictor's two MLP layers")
      .integer("decoder_hidden", 128, 1, 4096, "GRU decoder width (and its first output MLP layer)")
      .extend(nn::future_anchor_schema())
      .choice("pred_loss", {"nll", "mse"}, "nll",
              "L_pred: \"nll\" (bivariate Gaussian NLL in position_scale units) or \"mse\" (m^2)")
      .choice("loss_agents", {"all", "target"}, "all",
              "agents in L_pred and L_int: \"all\" present agents with a future, or \"target\"")
      .non_negative("loss_pred_weight", 1.0, "weight of L_pred in \"total\"")
      .non_negative("loss_int_weight", 1.0, "weight of L_int");
}

}  // namespace

Schema DiffusionConvEncoder::schema() {
  return Schema()
      .required_integer("in_features", 1, 16384,
                        "node feature width C of Graph::features [B, V, C]")
      .required_integer("out_features", 1, 16384, "output width per node")
      .extend(diffusion_keys());
}

Schema DgcnEncoder::schema() {
  return AgentGraphBuilder::schema().extend(history_keys());
}

Schema GiraffeGenerator::schema() {
  return Schema()
      .required_integer("in_features", 1, 16384,
                        "width of the embeddings it decodes (GIRAFFE: 2 hidden)")
      .extend(decoder_keys())
      .positive("position_scale", 10.0, "m per network unit (inputs, displacements, NLL units)");
}

Schema GiraffeModel::schema() {
  return AgentGraphBuilder::schema()
      .extend(history_keys())
      .extend(decoder_keys())
      .non_negative("loss_fut_weight", 1.0, "weight of L_fut");
}

GiraffeOptions parse_options(const Config& config, const Schema& schema) {
  GiraffeOptions o;
  const Options in(config, schema);
  auto declared = [&schema](const char* key) { return schema.has(key); };
  if (declared("graph_radius")) o.graph_radius = in.number("graph_radius");
  if (declared("graph_scale")) o.graph_scale = in.number("graph_scale");
  if (declared("embedding")) o.embedding = in.integer("embedding");
  if (declared("hidden")) o.hidden = in.integer("hidden");
  if (declared("order")) o.order = in.integer("order");
  if (declared("basis")) o.chebyshev = in.choice("basis") == "chebyshev";
  if (declared("latent")) o.latent = in.integer("latent");
  if (declared("decoder_hidden")) o.decoder_hidden = in.integer("decoder_hidden");
  if (declared("position_scale")) o.position_scale = in.number("position_scale");
  if (declared("velocity_scale")) o.velocity_scale = in.number("velocity_scale");
  if (declared("future_anchor")) o.anchor = nn::future_anchor_from_config(config);
  if (declared("pred_loss")) o.nll = in.choice("pred_loss") == "nll";
  if (declared("loss_agents")) o.all_agents = in.choice("loss_agents") == "all";
  if (declared("loss_pred_weight")) o.w_pred = in.number("loss_pred_weight");
  if (declared("loss_int_weight")) o.w_int = in.number("loss_int_weight");
  if (declared("loss_fut_weight")) o.w_fut = in.number("loss_fut_weight");
  return o;
}

}  // namespace zoo::giraffe
