#include "zoo/nn/attention.h"

#include <torch/torch.h>

#include <cmath>

namespace zoo::nn {

namespace {

// [R, S] or [R, Q, S] -> [R, 1, Q or 1, S], to broadcast over heads and queries.
torch::Tensor per_head(const torch::Tensor& x) {
  return x.dim() == 2 ? x.unsqueeze(1).unsqueeze(1) : x.unsqueeze(1);
}

}  // namespace

AttentionOutputs masked_attention(const AttentionInputs& in) {
  const double scale = 1.0 / std::sqrt(static_cast<double>(in.query.size(-1)));
  auto logits = torch::einsum("rqhd,rshd->rhqs", {in.query, in.key}) * scale;  // [R, h, Q, S]
  if (in.bias.defined()) logits = logits + per_head(in.bias);
  if (!in.mask.defined()) {
    auto weights = torch::softmax(logits, -1);
    return {torch::einsum("rhqs,rshd->rqhd", {weights, in.value}), weights};
  }
  auto allowed = per_head(in.mask).expand_as(logits);
  auto weights = torch::softmax(logits.masked_fill(~allowed, -1e9), -1);  // [R, h, Q, S]
  weights = weights * allowed.to(weights.scalar_type());                  // no key allowed: zeros
  return {torch::einsum("rhqs,rshd->rqhd", {weights, in.value}), weights};
}

torch::Tensor layer_norm_fp32(torch::nn::LayerNorm& norm, const torch::Tensor& x) {
  return norm(x.to(torch::kFloat));
}

torch::Tensor split_heads(const torch::Tensor& x, int64_t heads) {
  auto shape = x.sizes().vec();
  const int64_t width = shape.back();
  shape.back() = heads;
  shape.push_back(width / heads);
  return x.reshape(shape);
}

GatedLinearUnitImpl::GatedLinearUnitImpl(int64_t in, int64_t out)
    : value(register_module("value", torch::nn::Linear(in, out))),
      gate(register_module("gate", torch::nn::Linear(in, out))) {}

torch::Tensor GatedLinearUnitImpl::forward(const torch::Tensor& x) {
  return value(x) * torch::sigmoid(gate(x));
}

}  // namespace zoo::nn
