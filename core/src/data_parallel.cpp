#include "data_parallel.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include "zoo/error.h"

namespace zoo::internal {

int64_t RankBatches::batch_windows(int64_t index) const {
  return std::max<int64_t>(1, weight(index));
}

int64_t RankBatches::weight(int64_t index) const {
  const Shard part = shard_of(all_.batch_windows(index), rank_, world_);
  return part.end - part.begin;
}

Batch RankBatches::batch(int64_t index, int64_t epoch) {
  const int64_t windows = all_.batch_windows(index);
  Shard part = shard_of(windows, rank_, world_);
  if (part.begin == part.end) part = {windows - 1, windows};  // a stand-in of weight 0
  return all_.batch_part(index, epoch, part.begin, part.end);
}

StepSums all_reduce_step(ProcessGroup& group, const std::vector<torch::Tensor>& parameters,
                         double weight, const std::map<std::string, double>& terms, bool stop) {
  const auto P = static_cast<int64_t>(parameters.size());
  // The scalars first, in double: the stop flag, the weight, which
  // parameters have a gradient on this rank, the weighted loss terms.
  torch::Tensor scalars =
      torch::zeros({2 + P + static_cast<int64_t>(terms.size())}, torch::kDouble);
  double* v = scalars.data_ptr<double>();
  v[0] = stop ? 1.0 : 0.0;
  v[1] = weight;
  for (int64_t i = 0; i < P; ++i)
    v[2 + i] = parameters[static_cast<std::size_t>(i)].grad().defined() ? 1.0 : 0.0;
  int64_t k = 2 + P;
  for (const auto& [name, value] : terms)
    v[k++] = value * weight;
  group.all_reduce_sum(scalars);
  const double total = v[1];
  if (!(total > 0))
    throw Error(fmt::format("rank {}: the ranks' loss weights sum to {} (expected > 0)",
                            group.rank(), total));
  const double share = weight / total;
  // Every gradient in one flat buffer: one all-reduce a step. A parameter
  // without a gradient here (not reached by this rank's windows) adds zeros;
  // one without a gradient on any rank keeps none (Adam then skips it, as
  // it does in one process).
  std::vector<torch::Tensor> flat;
  flat.reserve(parameters.size());
  for (const auto& p : parameters) {
    const auto& g = p.grad();
    flat.push_back(g.defined() ? g.reshape({-1}).to(torch::kFloat) * share
                               : torch::zeros({p.numel()}, p.options().dtype(torch::kFloat)));
  }
  torch::Tensor buffer = torch::cat(flat);  // [sum of numel]
  group.all_reduce_sum(buffer);
  int64_t offset = 0;
  for (int64_t i = 0; i < P; ++i) {
    const auto& p = parameters[static_cast<std::size_t>(i)];
    auto part = buffer.narrow(0, offset, p.numel()).view_as(p).to(p.scalar_type());
    offset += p.numel();
    if (p.grad().defined())
      p.mutable_grad().copy_(part);
    else if (v[2 + i] > 0)
      p.mutable_grad() = part.clone();
  }
  StepSums out;
  out.stop = v[0] > 0;
  k = 2 + P;
  for (const auto& [name, value] : terms)
    out.terms[name] = v[k++] / total;
  return out;
}

std::vector<std::map<std::string, double>> gather_batches(
    ProcessGroup& group, int64_t num_batches,
    const std::map<int64_t, std::map<std::string, double>>& mine) {
  if (mine.empty())
    throw Error(
        fmt::format("rank {}: no validation batch of {} to gather", group.rank(), num_batches));
  const auto& names = mine.begin()->second;  // the same terms on every rank and batch
  const auto K = static_cast<int64_t>(names.size());
  torch::Tensor table = torch::zeros({num_batches, K}, torch::kDouble);  // [batches, terms]
  auto acc = table.accessor<double, 2>();
  for (const auto& [b, terms] : mine) {
    if (static_cast<int64_t>(terms.size()) != K)
      throw Error(fmt::format("validation batch {}: {} loss terms, the first batch had {}", b,
                              terms.size(), K));
    int64_t k = 0;
    for (const auto& [name, value] : terms)
      acc[b][k++] = value;
  }
  group.all_reduce_sum(table);
  std::vector<std::map<std::string, double>> out(static_cast<std::size_t>(num_batches));
  for (int64_t b = 0; b < num_batches; ++b) {
    int64_t k = 0;
    for (const auto& [name, value] : names)
      out[static_cast<std::size_t>(b)][name] = acc[b][k++];
  }
  return out;
}

}  // namespace zoo::internal
