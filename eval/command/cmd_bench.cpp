// zoo bench MODEL.toml [--batch 1,64] [--json] [--profile-ops]: inference and
// training-step time per batch size (median after warm-up), the peak resident
// memory and, with --profile-ops, where the time goes per op kind and the
// matrix-product FLOPs per window (op_profile.h).
#include <fmt/format.h>
#include <sys/resource.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>
#include <sstream>

#include <zoo/cpu.h>
#include <zoo/datasets/road.h>
#include <zoo/error.h>
#include <zoo/json.h>
#include <zoo/precision.h>

#include "commands.h"
#include "op_profile.h"
#include "pipeline.h"

namespace zoo::cli {
namespace {

// The instruction sets and kernels in effect (zoo/cpu.h), e.g. "avx512, zoo kernels".
std::string cpu_label() {
  const auto& f = zoo::cpu::features();
  const char* isa = f.isa == zoo::cpu::Isa::kAvx512 ? (f.avx512_bf16 ? "avx512+bf16" : "avx512")
                    : f.isa == zoo::cpu::Isa::kAvx2 ? "avx2"
                                                    : "baseline";
  return fmt::format("{}, {} kernels", isa, f.zoo_kernels ? "zoo" : "torch");
}

// B windows of nine vehicles on three lanes, driving at 20-30 m/s with
// small lateral drift: plausible input without any dataset.
Batch bench_batch(int64_t B, int64_t T, int64_t F) {
  Batch b = Batch::empty(B, T, F);
  auto speed = 20 + 10 * torch::rand({B, kNumSlots, 1});  // [B, N, 1]
  auto start_x = torch::randn({B, kNumSlots, 1}) * 30;    // [B, N, 1]
  auto lane_y = (torch::randint(-1, 2, {B, kNumSlots, 1})).to(torch::kFloat) * 3.66;
  auto t = (torch::arange(T + F, torch::kFloat) - (T - 1)) * b.dt;  // [T+F]
  auto x = start_x + speed * t;                                     // [B, N, T+F]
  auto y = lane_y + 0.2 * torch::sin(t * 0.5);                      // [B, N, T+F]
  b.history = torch::stack({x.slice(-1, 0, T), y.slice(-1, 0, T), speed.expand({B, kNumSlots, T}),
                            torch::zeros({B, kNumSlots, T})},
                           -1);
  b.future = torch::stack({x.slice(-1, T), y.slice(-1, T)}, -1);
  b.history_mask.fill_(true), b.future_mask.fill_(true), b.agent_mask.fill_(true);
  // Road context as the readers draw it (road.h): three lanes around the target's.
  data::Recording road;
  for (int k = 0; k <= 3; ++k)
    road.lane_markings.push_back((1.5 - k) * 3.66);
  const data::RoadShape shape;
  b.add_empty_road(shape.polylines, shape.points);
  const auto lines = data::lane_lines(road);
  for (int64_t i = 0; i < B; ++i)
    data::draw_lane_lines(lines, 0.0, shape, b.lanes[i].data_ptr<float>(),
                          b.lane_mask[i].data_ptr<bool>(), b.lane_type[i].data_ptr<int64_t>());
  return b;
}

template <class F>
double median_ms(int warmup, int repeats, F&& step) {
  for (int i = 0; i < warmup; ++i)
    step();
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    auto start = std::chrono::steady_clock::now();
    step();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// The ops of `repeats` profiled runs of `step`, per run.
struct StepProfile {
  std::vector<OpStat> ops;  // self time and FLOPs per run
  double flops = 0.0;       // matrix-product FLOPs per run
  double self_ms = 0.0;     // the ops' self times per run, summed (time inside LibTorch)
};

template <class F>
StepProfile profile_ms(int repeats, const std::string& by_shape, F&& step) {
  OpProfile profile(by_shape);
  for (int i = 0; i < repeats; ++i)
    step();
  StepProfile p;
  p.ops = profile.stop();
  const double n = static_cast<double>(repeats);
  for (OpStat& op : p.ops) {
    op.self_ms /= n, op.flops /= n;
    p.flops += op.flops, p.self_ms += op.self_ms;
  }
  return p;
}

struct Timing {
  int64_t batch = 0;
  double inference_ms = 0.0;
  double train_ms = -1;  // < 0: the model does not train
  std::optional<StepProfile> inference_profile, train_profile;
};

// The top ops of a profile, one line each, and what the products reached.
void print_profile(const char* what, const StepProfile& p, double step_ms, int64_t B, int top) {
  const double per_window = 1.0 / static_cast<double>(B);
  std::cout << fmt::format(
      "  {} (b {}): {:.1f} MFLOP a window in matrix products, {:.1f} GFLOP/s over the "
      "unprofiled step; ops' self time {:.1f} ms of {:.1f} ms (profiled)\n",
      what, B, p.flops * per_window * 1e-6, p.flops / step_ms * 1e-6, p.self_ms, step_ms);
  std::cout << "    op                                       calls   self ms     %   MFLOP/win  "
               "GFLOP/s\n";
  for (int i = 0; i < top && i < static_cast<int>(p.ops.size()); ++i) {
    const OpStat& op = p.ops[static_cast<std::size_t>(i)];
    std::string rate = op.flops > 0 ? fmt::format("{:8.1f}", op.flops / op.self_ms * 1e-6) : "";
    std::string flops = op.flops > 0 ? fmt::format("{:10.2f}", op.flops * per_window * 1e-6) : "";
    std::cout << fmt::format("    {:40} {:6} {:8.2f} {:5.1f}  {:>10} {:>8}\n", op.name, op.calls,
                             op.self_ms, 100.0 * op.self_ms / p.self_ms, flops, rate);
  }
}

void write_profile(JsonWriter& w, const StepProfile& p, int64_t B, int top) {
  w.begin_object().key("mflop_per_window").value(p.flops / static_cast<double>(B) * 1e-6);
  w.key("self_ms").value(p.self_ms).key("ops").begin_array();
  for (int i = 0; i < top && i < static_cast<int>(p.ops.size()); ++i) {
    const OpStat& op = p.ops[static_cast<std::size_t>(i)];
    w.begin_object().key("op").value(op.name).key("calls").value(op.calls);
    w.key("self_ms").value(op.self_ms).key("mflop").value(op.flops * 1e-6).end_object();
  }
  w.end_array().end_object();
}

int run(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string file, batches = "1,64", by_shape, precision_text, train_precision_text;
  bool json = false, profile_ops = false;
  int warmup = 3, repeats = 10, top = 15;
  int64_t history = 30, future = 50;
  po::options_description desc("options");
  desc.add_options()("model", po::value<std::string>(&file)->required(), "model config")(
      "batch", po::value<std::string>(&batches)->default_value(batches),
      "batch sizes, comma-separated")("warmup", po::value<int>(&warmup)->default_value(warmup),
                                      "untimed runs first")(
      "repeats", po::value<int>(&repeats)->default_value(repeats), "timed runs (median reported)")(
      "history", po::value<int64_t>(&history)->default_value(history), "T frames")(
      "future", po::value<int64_t>(&future)->default_value(future), "F frames")(
      "json", po::bool_switch(&json), "print one JSON object on stdout")(
      "profile-ops", po::bool_switch(&profile_ops),
      "then profile --repeats more runs: self time and FLOPs per op kind")(
      "top", po::value<int>(&top)->default_value(top), "ops listed per profile")(
      "precision", po::value<std::string>(&precision_text),
      "fp32, bf16, bf16-recurrent (the GRUs' products only) or auto: the matrix products at "
      "inference (default: [eval] precision, else fp32)")(
      "train-precision", po::value<std::string>(&train_precision_text),
      "the same for the training step (default: [train] precision, else fp32)")(
      "by-shape", po::value<std::string>(&by_shape),
      "with --profile-ops: list this op once per input shapes (aten::mm)");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("model", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  std::vector<int64_t> sizes;
  std::stringstream in(batches);
  for (std::string item; std::getline(in, item, ',');) {
    try {
      std::size_t used = 0;
      long long v = std::stoll(item, &used);
      if (used != item.size() || v < 1) throw std::invalid_argument(item);
      sizes.push_back(v);
    } catch (const std::exception&) {
      throw UsageError(
          fmt::format("--batch: expected positive integers like 1,64, got '{}'", item));
    }
  }
  if (sizes.empty()) throw UsageError("--batch: expected at least one batch size");
  if (warmup < 0 || repeats < 1 || history < 1 || future < 1 || top < 1) {
    throw UsageError("--warmup >= 0, --repeats >= 1, --history >= 1, --future >= 1 and --top >= 1");
  }
  Precision precision = Precision::kFloat32, train_precision = Precision::kFloat32;
  try {
    if (!precision_text.empty()) precision = precision_from_name(precision_text, "--precision");
    if (!train_precision_text.empty())
      train_precision = precision_from_name(train_precision_text, "--train-precision");
  } catch (const Error& e) {
    throw UsageError(e.what());
  }
  if ((precision != Precision::kFloat32 || train_precision != Precision::kFloat32) &&
      common.device != "cpu")
    throw UsageError("bf16 precision is for the CPU; on cuda use fp32");
  apply_runtime(common);
  Session session(common);
  Config config = session.load_config(file, common);
  WindowSpec window;  // the benchmark's hand-made windows, 10 Hz
  window.history = history, window.future = future;
  auto model = build_model(session, config, window, common.seed, common.device);
  // The config's own precisions unless a flag says otherwise.
  if (precision_text.empty()) precision = precision_from_config(config.table("eval"), "precision");
  const TrainOptions train_options =
      TrainOptions::from_config(config.table("train"), &session.registries);
  if (train_precision_text.empty()) train_precision = train_options.precision;
  if (common.device != "cpu") precision = train_precision = Precision::kFloat32;  // CPU only
  config.mark_used("train"), config.mark_used("eval"), config.mark_used("dataset");
  config.check_unused();
  auto module = model->module();
  const bool cuda = common.device == "cuda";

  std::vector<Timing> timings;
  for (int64_t B : sizes) {
    Batch batch = bench_batch(B, history, future);
    if (cuda) batch = batch.to(torch::kCUDA);
    Timing t;
    t.batch = B;
    if (module) module->eval();
    auto infer = [&] {
      torch::NoGradGuard no_grad;
      PrecisionScope scope(precision);
      Prediction p = model->predict(batch, {});
      if (cuda) p.point.cpu();  // wait for the device
    };
    t.inference_ms = median_ms(warmup, repeats, infer);
    if (profile_ops) t.inference_profile = profile_ms(repeats, by_shape, infer);
    if (model->trainable() && module) {
      module->train();
      // The trainer's own step: the config's optimizer, clipping and precision.
      TrainOptions step_options = train_options;
      step_options.precision = train_precision;
      TrainStep step(*model, step_options);
      auto train = [&] {
        step.forward_backward(batch, 0, 0);  // reads the loss: waits for a device
        step.apply();
      };
      t.train_ms = median_ms(warmup, repeats, train);
      if (profile_ops) t.train_profile = profile_ms(repeats, by_shape, train);
    }
    timings.push_back(t);
  }
  struct rusage usage {};
  ::getrusage(RUSAGE_SELF, &usage);
  const double peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;

  auto figures = [](JsonWriter& w, double ms, int64_t B) {
    w.begin_object()
        .key("ms_per_batch")
        .value(ms)
        .key("ms_per_window")
        .value(ms / static_cast<double>(B));
    w.key("windows_per_s").value(1000.0 * static_cast<double>(B) / ms).end_object();
  };
  if (json) {
    JsonWriter w;
    w.begin_object().key("model").value(model->name()).key("device").value(common.device);
    w.key("precision").value(precision_name(precision));
    w.key("train_precision").value(precision_name(train_precision));
    w.key("cpu").value(cpu_label());
    w.key("threads")
        .value(at::get_num_threads())
        .key("history")
        .value(history)
        .key("future")
        .value(future);
    w.key("warmup").value(warmup).key("repeats").value(repeats).key("batches").begin_array();
    for (const Timing& t : timings) {
      w.begin_object().key("batch").value(t.batch).key("inference");
      figures(w, t.inference_ms, t.batch);
      w.key("train_step");
      if (t.train_ms >= 0)
        figures(w, t.train_ms, t.batch);
      else
        w.null();
      if (t.inference_profile) {
        w.key("profile").begin_object().key("inference");
        write_profile(w, *t.inference_profile, t.batch, top);
        w.key("train_step");
        if (t.train_profile)
          write_profile(w, *t.train_profile, t.batch, top);
        else
          w.null();
        w.end_object();
      }
      w.end_object();
    }
    w.end_array().key("peak_rss_mb").value(peak_mb).end_object();
    std::cout << w.str() << "\n";
    return kExitOk;
  }
  std::cout << fmt::format(
      "{} on {} ({} threads, {} inference, {} training, {}), T={} F={}, median of {} after {} "
      "warm-up\n",
      model->name(), common.device, at::get_num_threads(), precision_name(precision),
      precision_name(train_precision), cpu_label(), history, future, repeats, warmup);
  std::cout
      << "batch  inference ms/batch  ms/window  windows/s   train ms/batch  ms/window  windows/s\n";
  for (const Timing& t : timings) {
    const double B = static_cast<double>(t.batch);
    std::string train = t.train_ms < 0 ? "   (no parameters)"
                                       : fmt::format("{:15.3f} {:10.4f} {:10.0f}", t.train_ms,
                                                     t.train_ms / B, 1000.0 * B / t.train_ms);
    std::cout << fmt::format("{:5}  {:18.3f} {:10.4f} {:10.0f}  {}\n", t.batch, t.inference_ms,
                             t.inference_ms / B, 1000.0 * B / t.inference_ms, train);
  }
  std::cout << fmt::format("peak resident memory: {:.1f} MB\n", peak_mb);
  for (const Timing& t : timings) {
    if (t.inference_profile)
      print_profile("inference", *t.inference_profile, t.inference_ms, t.batch, top);
    if (t.train_profile) print_profile("training step", *t.train_profile, t.train_ms, t.batch, top);
  }
  return kExitOk;
}

}  // namespace

Command bench_command() {
  return make_command("bench", "MODEL.toml [--batch 1,64] [--json]",
                      "time inference and a training step per batch size; peak memory", run);
}

}  // namespace zoo::cli
