// The keys of RHINO's components, declared once (README.md's key tables are
// printed from these by `zoo config schema NAME --markdown`).
#include "components.h"

#include <zoo/nn/rollout.h>

namespace zoo::rhino {

namespace {

Schema duplicates_key() {
  return Schema().choice("duplicates", {"keep", "remove"}, "keep",
                         "hyperedges that repeat another's node set: \"keep\" (the paper) or "
                         "\"remove\"");
}

Schema scales_key() {
  return Schema().integers("scales", {2, 3, 5}, 2, 64,
                           "group sizes J >= 2 of scales 1..S (scale 0, pairwise, is always "
                           "there)");
}

}  // namespace

Schema HypergraphTopologyBuilder::schema() {
  return scales_key().extend(duplicates_key());
}

Schema HypergraphEncoder::schema() {
  return Schema()
      .required_integer("in_features", 1, 16384, "node input width (RHINO sets it)")
      .integer("dim", 128, 1, 4096, "d: node and hyperedge width of each scale")
      .extend(scales_key())
      .integer("categories", 4, 1, 64, "L interaction categories")
      .positive("tau", 1.0, "Gumbel-softmax temperature")
      .flag("gumbel_at_eval", false, "draw the Gumbel noise in eval mode too")
      .integer("iterations", 1, 1, 32, "node -> hyperedge -> node rounds")
      .extend(duplicates_key());
}

Schema RhinoModel::schema() {
  return Schema()
      .integer("dim", 128, 1, 4096, "d: history embedding (and the encoders' input)")
      .integer("samples", 20, 1, 1000, "K samples at prediction")
      .integer("train_samples", 20, 1, 1000,
               "K drawn per training step (the variety loss' min over K); absent: samples")
      .positive("position_scale", 10.0, "m per network unit")
      .positive("velocity_scale", 10.0, "m/s per network unit")
      .extend(nn::future_anchor_schema())
      .non_negative("loss_pred_weight", 1.0, "alpha, of the prediction loss")
      .non_negative("loss_kl_weight", 0.8, "beta, of the KL term")
      .non_negative("loss_recon_weight", 0.5, "lambda, of the past reconstruction")
      .non_negative("loss_variety_weight", 1.0, "of the variety loss (min over K)")
      .positive("prior_variance", 0.5, "lambda of the prior N(0, lambda I) in the KL term")
      .choice("loss_agents", {"all", "target"}, "all",
              "\"all\" present agents with a future, or \"target\"")
      .stage("stage", "the GIRAFFE that proposes the candidates (keys below)")
      .table("inputs", "multimodal (below)")
      .table("generator", "the PDL and the motion generator (keys below)")
      .table("history_graph", "a graph builder: name (default giraffe_agent_graph) and its keys")
      .table("future_graph",
             "a graph builder: name (default giraffe_behavior_graph, giraffe_agent_graph w/o MM) "
             "and its keys")
      .table("history_encoder",
             "an encoder: name (default rhino_hypergraph_encoder) and its keys; in_features is "
             "set by RHINO")
      .table("future_encoder", "the same, over the Agent-Behavior nodes");
}

Schema stage_schema() {
  return Schema()
      .path("config", "GIRAFFE's model config, relative to the file (required)")
      .text("profile", "", "a profile applied to it")
      .path("checkpoint", "its trained weights; absent: an untrained stage (tests)")
      .text("checkpoint_hash", "",
            "set by zoo run's stage_run: the hash the checkpoint must have been trained under")
      .flag("finetune", false, "true: the stage is trained too, its own loss added as 'stage'");
}

Schema inputs_schema() {
  return Schema().flag("multimodal", true,
                       "true: 3 behaviour nodes per agent; false: RHINO w/o MM (one fused "
                       "candidate)");
}

Schema generator_schema() {
  return Schema()
      .flag("latent", true, "false: RHINO w/o PDL (no Z; K identical samples)")
      .choice("sample_from", {"posterior", "prior"}, "posterior",
              "where Z is drawn at prediction: the learned posterior, or a learned p(Z | V_T)")
      .integer("latent_dim", 32, 1, 4096, "width of Z")
      .integer("latent_layers", 1, 1, 32, "MLP layers before F_mu, F_sigma")
      .integer("latent_width", 128, 1, 4096, "their width")
      .integer("hidden", 64, 1, 4096, "GRU and MLP width of each residual stage")
      .integer("curve_degree", 0, 0, 16,
               "0: a value per frame (the paper); d > 0: each sample a Bezier curve of degree d "
               "from its anchor");
}

}  // namespace zoo::rhino
