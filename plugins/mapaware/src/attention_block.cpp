#include "attention_block.h"

#include <fmt/format.h>

#include <zoo/error.h>
#include <zoo/nn/attention.h>

namespace zoo::mapaware {

AttentionBlockImpl::AttentionBlockImpl(const AttentionBlockOptions& o) : heads(o.heads) {
  if (o.width % o.heads != 0)
    throw Error(fmt::format("attention: width {} is not a multiple of heads {}", o.width, o.heads));
  q = register_module("q", torch::nn::Linear(o.width, o.width));
  k = register_module("k", torch::nn::Linear(o.width, o.width));
  v = register_module("v", torch::nn::Linear(o.width, o.width));
  out = register_module("out", torch::nn::Linear(o.width, o.width));
  feed_forward = register_module(
      "feed_forward", torch::nn::Sequential(torch::nn::Linear(o.width, o.feed_forward),
                                            torch::nn::GELU(), torch::nn::Dropout(o.dropout),
                                            torch::nn::Linear(o.feed_forward, o.width)));
  norm1 = register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.width})));
  norm2 = register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({o.width})));
  dropout = register_module("dropout", torch::nn::Dropout(o.dropout));
}

torch::Tensor AttentionBlockImpl::forward(const torch::Tensor& query, const torch::Tensor& memory,
                                          const torch::Tensor& mask) {
  zoo::nn::AttentionInputs in;
  in.query = zoo::nn::split_heads(q(query), heads);   // [R, Q, h, d/h]
  in.key = zoo::nn::split_heads(k(memory), heads);    // [R, S, h, d/h]
  in.value = zoo::nn::split_heads(v(memory), heads);  // [R, S, h, d/h]
  in.mask = mask;
  auto attended = out(zoo::nn::masked_attention(in).output.flatten(2));  // [R, Q, d]
  auto x = zoo::nn::layer_norm_fp32(norm1, query + dropout(attended));
  return zoo::nn::layer_norm_fp32(norm2, x + dropout(feed_forward->forward(x)));  // [R, Q, d]
}

}  // namespace zoo::mapaware
