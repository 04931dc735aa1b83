// Hypergraph neural message passing (paper §3.3, after GroupNet), batched
// over windows and scales: node-to-hyperedge with interaction strength and
// Gumbel-softmax categories, hyperedge-to-node, outputs of all scales
// concatenated.
#include <cmath>

#include <fmt/format.h>

#include <zoo/error.h>
#include <zoo/nn/linear.h>
#include <zoo/nn/small_bmm.h>
#include <zoo/registry.h>

#include "components.h"
#include "nets.h"

namespace zoo::rhino {

torch::Tensor gumbel_softmax(const torch::Tensor& logits, double tau, bool noise) {
  if (!noise) return torch::softmax(logits / tau, -1);
  auto u = torch::rand_like(logits).clamp(1e-10, 1.0 - 1e-7);
  auto g = -torch::log(-torch::log(u));  // Gumbel(0, 1)
  return torch::softmax((logits + g) / tau, -1);
}

HypergraphEncoderNetImpl::HypergraphEncoderNetImpl(const HypergraphOptions& options) : o(options) {
  const int64_t d = o.dim;
  in1 = register_module("in1", torch::nn::Linear(o.in_features, d));
  in2 = register_module("in2", torch::nn::Linear(d, d));
  w_node = register_module("w_node", torch::nn::Linear(d, 1));
  w_edge = register_module("w_edge", torch::nn::Linear(torch::nn::LinearOptions(d, 1).bias(false)));
  f_r = register_module("f_r", torch::nn::Linear(d, 1));
  f_c = register_module("f_c", torch::nn::Linear(d, o.categories));
  f_l = register_module("f_l", torch::nn::Linear(d, o.categories * d));
  v1 = register_module("v1", torch::nn::Linear(2 * d, d));
  v2 = register_module("v2", torch::nn::Linear(d, d));
}

torch::Tensor HypergraphEncoderNetImpl::forward(const torch::Tensor& x, const torch::Tensor& mask,
                                                Topology* topology) {
  const int64_t B = x.size(0), V = x.size(1), d = o.dim, L = o.categories;
  std::vector<int64_t> sizes = o.scales;
  sizes.insert(sizes.begin(), 2);  // scale 0: pairwise
  const int64_t S1 = static_cast<int64_t>(sizes.size());
  auto node = mask.to(x.scalar_type()).unsqueeze(-1);           // [B, V, 1]
  auto v0 = zoo::nn::linear_relu_linear(*in1, *in2, x) * node;  // [B, V, d] v = F_in(x) = q
  Topology t = infer_topology(v0.detach(), mask, sizes, o.remove_duplicates);
  auto H = t.incidence.view({B, V, S1, V});  // [B, node i, scale s, edge l]
  auto Hs = H.permute({0, 2, 1, 3});         // [B, s, i, l]
  auto edge = t.edge_mask.view({B, S1, V, 1}).to(x.scalar_type());
  const bool noise = is_training() || o.gumbel_at_eval;

  // m [B, S1, i, l] x x [B, S1, l or i, d] for every window and scale, as
  // one batch of small products (torch's bmm calls the BLAS once per product).
  auto small_products = [&](const torch::Tensor& m, const torch::Tensor& x) {
    return zoo::nn::small_bmm(m.reshape({B * S1, V, V}), x.reshape({B * S1, V, d}))
        .view({B, S1, V, d});
  };
  auto per_edge = [&](const torch::Tensor& m, const torch::Tensor& x) {  // sum over i of m x
    return small_products(m.transpose(2, 3), x);
  };
  auto v = v0.unsqueeze(1).expand({B, S1, V, d});  // [B, S1, V, d] node states per scale
  for (int64_t it = 0; it < o.iterations; ++it) {
    auto e = per_edge(Hs, v);  // sum_{j in l} v_j  [B, S1, V, d]
    // w_j = F_w(v_j, sum_m v_m): one weight per member of each hyperedge
    auto w = torch::sigmoid(w_node(v) + w_edge(e).transpose(2, 3)) * Hs;  // [B, S1, i, l]
    auto z = per_edge(w, v);                        // z_l = sum_j w_j v_j  [B, S1, V, d]
    auto r = torch::sigmoid(f_r(z));                // r_l = sigma(F_r(z_l))  [B, S1, V, 1]
    auto c = gumbel_softmax(f_c(z), o.tau, noise);  // c_l  [B, S1, V, L]
    auto fl = zoo::nn::linear(*f_l, e).relu_().view({B, S1, V, L, d});  // F_l(sum v_j) per category
    auto u = r * (c.unsqueeze(-1) * fl).sum(3) * edge;                  // u_l  [B, S1, V, d]
    auto to_node = small_products(Hs, u);  // sum_{l ∋ i} u_l  [B, S1, V, d]
    v = zoo::nn::linear_relu_linear(*v1, *v2, torch::cat({v, to_node}, -1));  // F_v([v_i, sum u_j])
  }
  if (topology) *topology = t;
  return v.permute({0, 2, 1, 3}).reshape({B, V, S1 * d}) * node;  // [B, V, d * S1]
}

// ---- component ----

HypergraphEncoder::HypergraphEncoder(const Config& config) {
  const Options in(config, HypergraphEncoder::schema());
  HypergraphOptions o;
  o.in_features = in.integer("in_features");
  o.dim = in.integer("dim");
  std::vector<int64_t> sizes = group_sizes_from(in);
  o.scales.assign(sizes.begin() + 1, sizes.end());
  o.categories = in.integer("categories");
  o.tau = in.number("tau");
  o.gumbel_at_eval = in.flag("gumbel_at_eval");
  o.iterations = in.integer("iterations");
  o.remove_duplicates = in.choice("duplicates") == "remove";
  out_ = o.dim * static_cast<int64_t>(sizes.size());
  net_ = HypergraphEncoderNet(o).ptr();
}
HypergraphEncoder::~HypergraphEncoder() = default;
std::shared_ptr<torch::nn::Module> HypergraphEncoder::module() {
  return net_;
}

at::Tensor HypergraphEncoder::encode(const Batch& batch, const Graph* graph) {
  if (graph == nullptr || !graph->features.defined())
    throw Error("rhino_hypergraph_encoder: needs a graph with features [B, V, C]");
  const auto& x = graph->features;
  auto mask = graph->node_mask.defined() ? graph->node_mask : node_mask_for(batch, x.size(1));
  Topology t;
  auto out = net_->forward(x, mask, &t);  // [B, V, dim * S1]
  last_ = std::make_shared<Graph>();
  last_->incidence = t.incidence;
  last_->edge_mask = t.edge_mask;
  last_->node_mask = mask;
  last_->extras["affinity"] = t.affinity;
  last_->extras["group_sizes"] = torch::tensor(t.group_sizes);
  return out;
}

Graph HypergraphEncoder::last_hypergraph() const {
  return last_ ? *last_ : Graph{};
}

ZOO_REGISTER(encoders, HypergraphEncoder, "rhino_hypergraph_encoder",
             "hypergraph relational encoder: node-to-hyperedge (strength, Gumbel categories), "
             "hyperedge-to-node, scales concatenated");

}  // namespace zoo::rhino
