#include "pipeline.h"

#include "augment.h"
#include "ranks.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include <zoo/checksum.h>
#include <zoo/datasets/loader.h>
#include <zoo/distributed.h>
#include <zoo/error.h>
#include <zoo/progress.h>
#include <zoo/runtime.h>
#include <zoo/text.h>

namespace zoo::cli {
namespace fs = std::filesystem;

RunConfigs load_run_configs(const Session& session, const std::string& model_file,
                            const std::string& dataset_file, const CommonOptions& common) {
  CommonOptions model_side = common, dataset_side = common;
  model_side.sets.clear(), dataset_side.sets.clear();
  for (const std::string& s : common.sets) {
    (s.rfind("dataset.", 0) == 0 ? dataset_side : model_side).sets.push_back(s);
  }
  dataset_side.profile.clear();  // --profile is the model's
  RunConfigs c{session.load_config(model_file, model_side),
               session.load_config(dataset_file, dataset_side)};
  // A run's config.toml holds both: each side ignores the other's tables.
  c.model.mark_used("dataset");
  for (const char* k : {"model", "train", "eval"})
    c.dataset.mark_used(k);
  return c;
}

std::shared_ptr<Model> build_model(Session& session, const Config& config, const WindowSpec& window,
                                   uint64_t seed, const std::string& device) {
  torch::manual_seed(seed);
  auto model = session.registries.create_model(config, window);
  if (auto m = model->module(); m && device == "cuda") m->to(torch::kCUDA);
  return model;
}

data::OpenedDataset open_dataset(const Config& dataset, const CommonOptions& common,
                                 Registries& registries) {
  return data::open_dataset(dataset.table("dataset"), data::default_cache_dir(),
                            common.quiet ? nullptr : &std::cerr, &registries);
}

std::string training_hash(const Config& c, const data::OpenedDataset& dataset, uint64_t seed) {
  // A stage attached by zoo run is identified by the hash it was trained
  // under, not by where its checkpoint lies: moving runs/ keeps every hash.
  Config model = Config::parse(c.table("model").to_toml(), "hash");
  if (model.has("stage.checkpoint_hash")) model.set("stage.checkpoint", "\"(by its hash)\"");
  // [train] smoke_test is a label for reports, not a setting: marking a
  // profile as a smoke test keeps its trained checkpoints.
  std::string train = c.table("train").to_toml();
  for (size_t at = train.find("smoke_test ="); at != std::string::npos;
       at = train.find("smoke_test =", at + 1)) {
    if (at > 0 && train[at - 1] != '\n') continue;  // a key ending in "smoke_test"
    const size_t end = train.find('\n', at);
    train.erase(at, end == std::string::npos ? std::string::npos : end - at + 1);
    break;
  }
  return fnv1a_hex(
      fmt::format("{}\n{}\n{}\nseed {}", model.to_toml(), train, dataset.spec.key, seed));
}

namespace {

data::LoaderOptions loader_options(const Config& table, int64_t default_batch, uint64_t seed,
                                   bool shuffle) {
  data::LoaderOptions o;
  o.batch_size = table.get_int_at_least("batch_size", 1, default_batch);
  o.max_windows = table.get_int("max_windows", 0);
  o.shuffle = shuffle;
  o.seed = seed;
  if (o.max_windows < 0) {
    table.fail("max_windows", fmt::format("expected 0 (all) or more, got {}", o.max_windows));
  }
  return o;
}

}  // namespace

const std::vector<std::string>& builtin_metric_names() {
  static const std::vector<std::string> names{"rmse", "displacement", "nll", "intention"};
  return names;
}

namespace {

// [eval] metrics = [...]: registered names, the built-in ones among them.
std::vector<std::pair<std::string, std::shared_ptr<Metric>>> read_metrics(
    const Config& e, const BuildContext& context) {
  const Registries& registries = context.registries;
  const std::vector<std::string>& builtin = builtin_metric_names();
  const std::vector<std::string> names = e.get_string_list("metrics", builtin);
  std::vector<std::pair<std::string, std::shared_ptr<Metric>>> out;
  for (const std::string& name : names) {
    try {
      registries.metrics.entry(name);  // "unknown metric 'x' (did you mean ...? known: ...)"
    } catch (const Error& unknown) {
      e.fail("metrics", unknown.what());
    }
    if (std::count(names.begin(), names.end(), name) > 1)
      e.fail("metrics", fmt::format("'{}' is listed twice", name));
    if (std::find(builtin.begin(), builtin.end(), name) == builtin.end())
      out.emplace_back(name, registries.metrics.create(name, e.table(name), context));
  }
  for (const std::string& name : builtin) {
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      e.fail("metrics", fmt::format("'{}' is missing: the built-in metrics ({}) are always "
                                    "computed, list them and add yours",
                                    name, join(builtin, ", ")));
    }
  }
  return out;
}

}  // namespace

Schema eval_schema() {
  return Schema()
      .integer("batch_size", 256, 1, 1 << 20, "windows per evaluation batch")
      .integer("max_windows", 0, 0, int64_t{1} << 40,
               "score this many test windows, a seeded draw (0: all)")
      .integers("horizons", {}, 1, 100000,
                "frames after t scored by RMSE and NLL (default: 10 .. 50 when F >= 50, else "
                "F's quarters)")
      .number("miss_threshold", 2.0, "> 0: metres beyond which a final point is a miss")
      .choice("best_of", {"per-agent", "scene"}, "per-agent",
              "best of K: each agent's minimum, or the scene's joint one (Social-GAN)")
      .choice("min_ade_at", {"own", "min-fde"}, "own",
              "minADE: each sample's own mean error, or that of the sample of minFDE")
      .texts("metrics", builtin_metric_names(),
             "the metrics computed: the built-in ones and registered ones, each with its "
             "[eval.NAME] table")
      .integer("samples", 0, 0, 1000, "K samples of a generative model (0: the model's own)")
      .text("precision", "fp32", "\"fp32\", \"bf16\", \"bf16-recurrent\" or \"auto\"")
      .flag("target_only", true,
            "predict the target slot only when every metric reads only it (the same scores)");
}

RunPlan read_plan(const Config& c, const WindowSpec& window, uint64_t seed,
                  Registries& registries) {
  RunPlan plan;
  plan.seed = seed;
  Config train = c.table("train");
  plan.train = TrainOptions::from_config(train, &registries);
  plan.train_loader = loader_options(train, 64, seed, true);
  plan.val_max_windows = train.get_int("val_max_windows", 0);
  if (plan.val_max_windows < 0) train.fail("val_max_windows", "expected 0 (all) or more");
  plan.rotate = train.get_choice("augment", {"none", "rotate"}, "none") == "rotate";
  Config e = c.table("eval");
  plan.eval_loader = loader_options(e, 256, 0, false);
  plan.horizons =
      e.has("horizons") ? eval::horizons_from_config(e) : eval::default_horizons(window.future);
  plan.miss_threshold = e.get_double("miss_threshold", 2.0);
  if (!(plan.miss_threshold > 0)) {
    e.fail("miss_threshold", fmt::format("expected metres > 0, got {}", plan.miss_threshold));
  }
  // How best-of-K takes its minima (eval/metrics/README.md "Conventions").
  plan.conventions.best_of = e.get_choice("best_of", {"per-agent", "scene"}, "per-agent") == "scene"
                                 ? eval::BestOf::kScene
                                 : eval::BestOf::kPerAgent;
  plan.conventions.min_ade_at = e.get_choice("min_ade_at", {"own", "min-fde"}, "own") == "min-fde"
                                    ? eval::MinAdeAt::kMinFde
                                    : eval::MinAdeAt::kOwn;
  plan.metrics = read_metrics(e, BuildContext{registries, window});
  {
    // The declared keys, and one [eval.NAME] table per registered metric listed.
    Schema declared = eval_schema();
    for (const auto& [name, metric] : plan.metrics)  // the registered ones, built above
      if (!declared.has(name)) declared.table(name, "metric '" + name + "'");
    declared.check(e, "[eval]");
  }
  plan.predict.samples = e.get_int("samples", 0);
  if (plan.predict.samples < 0) e.fail("samples", "expected 0 (the model's default) or more");
  plan.precision = precision_from_config(e, "precision");
  // Models may skip the slots no metric reads (PredictOptions::target_only);
  // false predicts every slot (the same scores, more work).
  plan.predict.target_only =
      e.get_bool("target_only", true) &&
      std::all_of(plan.metrics.begin(), plan.metrics.end(),
                  [](const auto& m) { return m.second->reads_target_only(); });
  try {
    eval::check_horizons_fit(plan.horizons, window.future);
  } catch (const Error& err) {
    e.fail("horizons", err.what());
  }
  return plan;
}

TrainOutcome train_model(Model& model, const RunPlan& plan, const std::string& hash,
                         const data::OpenedDataset& dataset, const fs::path& dir, bool resume,
                         const CommonOptions& common, ProcessGroup* group) {
  const fs::path checkpoints = dir / "checkpoint";
  TrainOutcome out;
  out.best = checkpoints / "best.pt";
  std::error_code ec;
  if (!resume && fs::exists(checkpoints / "last.pt", ec)) {
    Trainer::CheckpointInfo found = Trainer::inspect(checkpoints / "last.pt");
    if (found.config_hash == hash && found.finished(plan.train.epochs) &&
        fs::exists(out.best, ec)) {
      info(common,
           fmt::format("{}: reusing the trained checkpoint of this config", checkpoints.string()));
      return out;
    }
    resume = found.config_hash == hash;  // an interrupted run of this config: go on
    if (resume) {
      info(common, fmt::format("{}: resuming at epoch {}", checkpoints.string(), found.epochs + 1));
    }
  }
  const auto& set = dataset.set;
  const uint64_t seed = plan.train_loader.seed;
  data::WindowLoader train_source(
      set, data::split_indices(set, data::Split::kTrain, plan.train_loader.max_windows, seed),
      dataset.spec.windows, plan.train_loader);
  data::LoaderOptions val_loader = plan.train_loader;
  val_loader.shuffle = false, val_loader.max_windows = plan.val_max_windows;
  data::WindowLoader val_source(
      set, data::split_indices(set, data::Split::kVal, plan.val_max_windows, seed),
      dataset.spec.windows, val_loader);
  const bool leader = leads(group);
  // The same weights on every rank (built with the seed), then each rank's
  // own random draws (RHINO's samples, Gumbel noise) for its own windows.
  if (group && group->rank() > 0)
    torch::manual_seed(seed + 0x9e3779b97f4a7c15ull * static_cast<uint64_t>(group->rank()));
  if (leader) fs::create_directories(dir, ec);
  std::ostringstream elsewhere;  // the ranks after 0 keep no log
  std::ofstream file;
  if (leader) file.open(dir / "train.log", std::ios::app);
  std::ostream& log = leader ? static_cast<std::ostream&>(file) : elsewhere;
  int64_t parameters = 0;
  if (auto m = model.module())
    for (const auto& p : m->parameters())
      parameters += p.numel();
  log << fmt::format(
      "# {} on {}: {} train / {} val windows, {} parameters, seed {}, config hash {}{}\n",
      model.name(), dataset.spec.name, train_source.num_windows(), val_source.num_windows(),
      parameters, seed, hash, group ? fmt::format(", {} data-parallel ranks", group->size()) : "");
  Trainer trainer(plan.train, checkpoints, hash, common.quiet ? nullptr : &std::cerr, &log);
  trainer.set_process_group(group);
  trainer.set_window(dataset.spec.window());
  RotatedSource rotated(train_source, seed);
  BatchSource& training = plan.rotate ? static_cast<BatchSource&>(rotated) : train_source;
  out.result = trainer.fit(model, training, &val_source, resume);
  if (group) group->barrier();  // rank 0 has written the checkpoints the others may read next
  out.trained = true;
  if (out.result.interrupted) {
    throw Error(fmt::format("interrupted: saved {}; run the same command again to continue",
                            (checkpoints / "last.pt").string()));
  }
  log << fmt::format("# trained: {} of at most {} epochs ({}), best epoch {}\n",
                     out.result.completed_epochs, plan.train.epochs,
                     out.result.stopped_early
                         ? fmt::format("early stop, patience {}", plan.train.patience)
                         : "the maximum reached",
                     out.result.best_epoch);
  return out;
}

eval::TrainingSummary training_summary(const Trainer::CheckpointInfo& info,
                                       const TrainOptions& options) {
  eval::TrainingSummary t;
  t.max_epochs = options.epochs;
  t.epochs = info.epochs;
  t.best_epoch = info.best_epoch;
  t.stopped_early = info.stopped_early;
  t.patience = options.patience;
  t.min_delta = options.min_delta;
  t.smoke_test = options.smoke_test;
  for (const CurvePoint& p : info.curve)
    t.curve.push_back({p.epoch, p.train, p.val, p.lr});
  return t;
}

namespace {

// dir/checkpoint holds a finished training of `hash` (at least `epochs`).
bool complete_checkpoint(const fs::path& dir, const std::string& hash, int64_t epochs) {
  std::error_code ec;
  const fs::path last = dir / "checkpoint" / "last.pt";
  if (!fs::exists(last, ec) || !fs::exists(dir / "checkpoint" / "best.pt", ec)) return false;
  try {
    Trainer::CheckpointInfo found = Trainer::inspect(last);
    return found.config_hash == hash && found.finished(epochs);
  } catch (const Error&) {
    return false;  // an unreadable candidate is no candidate
  }
}

}  // namespace

fs::path adopt_trained_checkpoint(const fs::path& dir, const std::string& hash, int64_t epochs,
                                  const fs::path& runs_root, const CommonOptions& common) {
  std::error_code ec;
  // Its own checkpoint (finished or interrupted) is kept; one of another
  // config (a changed model or code) would be trained over anyway.
  if (fs::exists(dir / "checkpoint" / "last.pt", ec)) {
    try {
      if (Trainer::inspect(dir / "checkpoint" / "last.pt").config_hash == hash) return {};
    } catch (const Error&) {
      return {};  // unreadable: train_model says why
    }
  }
  const fs::path own = fs::weakly_canonical(dir, ec);
  for (const auto& experiment : fs::directory_iterator(runs_root, ec)) {
    const fs::path candidate = experiment.path() / dir.filename();
    if (fs::weakly_canonical(candidate, ec) == own || !complete_checkpoint(candidate, hash, epochs))
      continue;
    fs::create_directories(dir / "checkpoint");
    for (const char* file : {"best.pt", "last.pt"}) {  // last.pt last: it marks completion
      const fs::path to = dir / "checkpoint" / file, partial = to.string() + ".part";
      fs::copy_file(candidate / "checkpoint" / file, partial, fs::copy_options::overwrite_existing);
      fs::rename(partial, to);
    }
    std::ofstream(dir / "train.log", std::ios::app) << fmt::format(
        "# checkpoint copied from {} (the same config hash {})\n", candidate.string(), hash);
    info(common, fmt::format("{}: copied the trained checkpoint of this config from {}",
                             (dir / "checkpoint").string(), candidate.string()));
    return candidate;
  }
  return {};
}

void write_run_results(const fs::path& dir, const ScoredSplit& scored,
                       const eval::EvaluationInfo& info) {
  write_file_atomic(dir / "window_errors.csv",
                    scored.evaluation.window_errors().to_csv(scored.windows));
  eval::EvaluationInfo with_metrics = info;
  with_metrics.metrics = scored.metrics;
  write_file_atomic(dir / "metrics.json",
                    with_json_crc(scored.evaluation.to_json(with_metrics)) + "\n");
}

std::string split_name(data::Split split) {
  switch (split) {
    case data::Split::kTrain:
      return "train";
    case data::Split::kVal:
      return "val";
    default:
      return "test";
  }
}

data::Split parse_split(const std::string& name) {
  if (name == "train") return data::Split::kTrain;
  if (name == "val") return data::Split::kVal;
  if (name == "test") return data::Split::kTest;
  throw UsageError("--split: expected train, val or test, got '" + name + "'");
}

std::string resolved_run_config(const RunConfigs& configs) {
  Config both;
  for (const char* table : {"model", "train", "eval"}) {
    if (configs.model.has(table)) both.merge(table, configs.model.table(table));
  }
  both.merge("dataset", configs.dataset.table("dataset"));
  return "# resolved by zoo: the model and the dataset config of this run\n" + both.to_toml();
}

}  // namespace zoo::cli
