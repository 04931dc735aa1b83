// evaluate_model (pipeline.h): a model's scores on a split, in one process
// or sharded over data-parallel ranks with the same result.
//
// Sharding: batch b is predicted by rank b % world; each round of `world`
// batches, rank 0 gathers the predictions (zoo::ProcessGroup::gather_bytes)
// and adds them, with the batches it collates itself, in batch order. The
// evaluation and every metric thus see the same predictions in the same
// order as one process: the scores are equal, not merely close (with the
// same threads per process: float sums of products depend on them). A sampling
// model draws with torch's RNG seeded per batch (batch_seed), so its
// samples do not depend on which rank, or which process, drew them.
#include <fmt/format.h>
#include <torch/torch.h>

#include <zoo/distributed.h>
#include <zoo/error.h>
#include <zoo/prefetch.h>
#include <zoo/progress.h>

#include "pipeline.h"

namespace zoo::cli {
namespace {

// Torch's seed before predicting batch `b` of an evaluation seeded `seed`.
uint64_t batch_seed(uint64_t seed, int64_t b) {
  return seed + 0x9e3779b97f4a7c15ull * static_cast<uint64_t>(b + 1);
}

// The tensor fields of a Prediction by name (its extras besides).
const std::vector<std::pair<const char*, at::Tensor Prediction::*>>& prediction_fields() {
  static const std::vector<std::pair<const char*, at::Tensor Prediction::*>> fields{
      {"modes", &Prediction::modes},
      {"mode_prob", &Prediction::mode_prob},
      {"samples", &Prediction::samples},
      {"point", &Prediction::point},
      {"gaussian", &Prediction::gaussian}};
  return fields;
}

// A prediction as bytes and back (torch's pickle format), on the CPU.
std::string prediction_bytes(const Prediction& p) {
  c10::Dict<std::string, at::Tensor> fields;
  auto put = [&](const std::string& name, const at::Tensor& t) {
    if (t.defined()) fields.insert(name, t.contiguous());
  };
  for (const auto& [name, field] : prediction_fields())
    put(name, p.*field);
  for (const auto& [name, t] : p.extras)
    put("extras." + name, t);
  const std::vector<char> bytes = torch::pickle_save(fields);
  return std::string(bytes.begin(), bytes.end());
}

Prediction prediction_from_bytes(const std::string& bytes, int64_t batch, int rank) {
  const c10::IValue value = torch::pickle_load(std::vector<char>(bytes.begin(), bytes.end()));
  if (!value.isGenericDict())
    throw Error(fmt::format("batch {}: rank {} sent no prediction", batch, rank));
  Prediction p;
  for (const auto& entry : value.toGenericDict()) {
    const std::string name = entry.key().toStringRef();
    if (name.rfind("extras.", 0) == 0) {
      p.extras[name.substr(7)] = entry.value().toTensor();
      continue;
    }
    for (const auto& [known, field] : prediction_fields())
      if (name == known) p.*field = entry.value().toTensor();
  }
  return p;
}

// The batches rank `rank` of `world` predicts: b = i * world + rank.
class RankShare : public BatchSource {
 public:
  RankShare(BatchSource& all, int rank, int world) : all_(all), rank_(rank), world_(world) {}
  int64_t num_batches() const override {
    return std::max<int64_t>(0, (all_.num_batches() - rank_ + world_ - 1) / world_);
  }
  int64_t num_windows() const override { return all_.num_windows(); }
  Batch batch(int64_t i, int64_t epoch) override { return all_.batch(i * world_ + rank_, epoch); }
  int64_t batch_windows(int64_t i) const override { return all_.batch_windows(i * world_ + rank_); }

 private:
  BatchSource& all_;
  int rank_, world_;
};

// What evaluate_model predicts a batch with: the model on its device, at
// the plan's precision, the result as fp32 on the CPU.
struct Predictor {
  Model& model;
  const RunPlan& plan;
  bool cuda = false;
  Precision precision = Precision::kFloat32;

  Prediction operator()(const Batch& batch, int64_t b) const {
    torch::manual_seed(batch_seed(plan.seed, b));
    Prediction p;
    {
      PrecisionScope scope(precision);
      p = model.predict(cuda ? batch.to(torch::kCUDA) : batch, plan.predict);
    }
    if (cuda) p = p.to(torch::kCPU);
    if (precision != Precision::kFloat32) p = to_float(p);
    return p;
  }
};

}  // namespace

ScoredSplit evaluate_model(Model& model, const RunPlan& plan, const data::OpenedDataset& dataset,
                           data::Split split, const CommonOptions& common, ProcessGroup* group) {
  const std::vector<std::size_t> indices =
      data::split_indices(dataset.set, split, plan.eval_loader.max_windows, 0);
  data::WindowLoader source(dataset.set, indices, dataset.spec.windows, plan.eval_loader);
  if (source.num_windows() == 0) {
    throw Error(fmt::format("dataset {}: the {} split has no windows", dataset.spec.name,
                            split_name(split)));
  }
  const int world = group ? group->size() : 1, rank = group ? group->rank() : 0;
  ScoredSplit scored{eval::Evaluation(plan.horizons, plan.miss_threshold, plan.conventions),
                     std::vector<int64_t>(indices.begin(), indices.end()),
                     {}};
  eval::Evaluation& evaluation = scored.evaluation;
  for (auto& [name, metric] : plan.metrics)
    metric->reset();
  auto module = model.module();
  // Eval mode for the pass, the caller's mode after it (a Python training
  // loop that evaluates between epochs goes on training).
  struct ModeRestore {
    std::shared_ptr<torch::nn::Module> module;
    bool training;
    ~ModeRestore() {
      if (module) module->train(training);
    }
  } restore{module, module && module->is_training()};
  if (module) module->eval();
  Predictor predict{model, plan};
  predict.cuda = module && !module->parameters().empty() && module->parameters().front().is_cuda();
  torch::NoGradGuard no_grad;
  // bf16 is the CPU's autocast: on cuda the products stay fp32, so that a
  // shipped config's precision = "auto" (bf16 on a CPU that has it) still
  // evaluates there; as zoo bench does.
  predict.precision = predict.cuda ? Precision::kFloat32 : plan.precision;
  if (predict.cuda && plan.precision != Precision::kFloat32)
    info(common, "[eval] precision: bf16 is for the CPU; evaluating in fp32 on cuda");
  const bool leader = rank == 0;
  Progress bar(leader && !common.quiet ? &std::cerr : nullptr, "eval " + model.name(),
               source.num_windows(), "windows");
  int64_t done = 0;
  auto add = [&](const Prediction& p, const Batch& batch) {
    evaluation.add(p, batch);
    for (auto& [name, metric] : plan.metrics)
      metric->add(p, batch);
    done += batch.batch_size();
    bar.update(done);
  };
  // Rank 0 builds every batch (it scores them all), the others their own;
  // built while the model runs.
  RankShare share(source, rank, world);
  BatchPrefetcher batches(leader ? static_cast<BatchSource&>(source) : share, 0, 0);
  const int64_t n = source.num_batches();
  for (int64_t start = 0; start < n; start += world) {
    const int64_t mine = start + rank;
    Batch batch;
    Prediction p;
    if (mine < n) p = predict(batch = batches.next(), mine);
    if (!group) {
      add(p, batch);
      continue;
    }
    // Rank 0 keeps its own prediction; the others send theirs.
    const std::vector<std::string> all =
        group->gather_bytes(mine < n && !leader ? prediction_bytes(p) : "");
    if (!leader) continue;
    add(p, batch);
    for (int r = 1; r < world && start + r < n; ++r)
      add(prediction_from_bytes(all[static_cast<std::size_t>(r)], start + r, r), batches.next());
  }
  bar.finish();
  if (!leader) return scored;  // its metrics saw nothing
  for (auto& [name, metric] : plan.metrics)
    scored.metrics[name] = metric->result();
  return scored;
}

}  // namespace zoo::cli
