#include "zoo/testing/conformance.h"

#include <fmt/format.h>
#include <stdlib.h>
#include <torch/torch.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <zoo/error.h>
#include <zoo/select.h>
#include <zoo/text.h>
#include <zoo/trainer.h>

namespace zoo::check {
namespace fs = std::filesystem;
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Status = Property::Status;

std::string first_line(const std::string& s) {
  return s.substr(0, s.find('\n'));
}

std::string number(double v) {
  return std::isinf(v) ? "inf" : fmt::format("{:.3g}", v);
}

// The tensor fields of a prediction (extras left out), by name.
constexpr std::array<std::pair<const char*, at::Tensor Prediction::*>, 5> kFields = {{
    {"point", &Prediction::point},
    {"modes", &Prediction::modes},
    {"mode_prob", &Prediction::mode_prob},
    {"samples", &Prediction::samples},
    {"gaussian", &Prediction::gaussian},
}};

// Predicts with torch seeded by `seed`, the module in eval mode.
Prediction predict(Model& model, const Batch& batch, uint64_t seed, int64_t samples = 0) {
  if (auto m = model.module()) m->eval();
  torch::manual_seed(seed);
  PredictOptions options;
  options.samples = samples;
  return model.predict(batch, options);
}

// Window i of a batch, as the rows of select_windows().
at::Tensor only(const Batch& b, int64_t i) {
  return torch::full({1}, i, b.maneuver.options());
}

bool samples_of(const Prediction& p) {
  return p.samples.defined();
}

// What makes a prediction of `b` unusable, or "": the shapes and finite
// values Prediction::validate checks, and finite mode_prob and gaussian.
std::string finite_problem(const Prediction& p, const Batch& b) {
  try {
    p.validate(b);
  } catch (const std::exception& e) {
    return first_line(e.what());
  }
  for (auto [name, t] : {std::pair{"mode_prob", &p.mode_prob}, std::pair{"gaussian", &p.gaussian}})
    if (t->defined() && !torch::isfinite(*t).all().item<bool>())
      return fmt::format("prediction.{} has non-finite values", name);
  return "";
}

// The agents a model predicts: the present target, and each present
// neighbour whose `field` [B, N, ...] is not all 0 (a model may predict the
// target only, as the grid models do).
at::Tensor predicted(const at::Tensor& present, const at::Tensor& field) {
  auto filled = field.abs().flatten(2).amax(-1) != 0;  // [B, N]
  filled.select(1, 0).fill_(true);
  return present & filled;
}

// finite_problem, and for the predicted agents mode probabilities in [0, 1]
// that sum to 1 (to 0 for a neighbour the model does not predict) and
// Gaussians with sigma > 0 and |rho| < 1.
std::string contract_problem(const Prediction& p, const Batch& b) {
  if (std::string problem = finite_problem(p, b); !problem.empty()) return problem;
  const auto present = b.agent_mask;  // [B, N]
  if (p.mode_prob.defined()) {
    auto prob = p.mode_prob.index({predicted(present, p.mode_prob)});  // [A, M]
    if (prob.numel() && (prob.min().item<double>() < 0 || prob.max().item<double>() > 1))
      return "mode_prob outside [0, 1]";
    auto off = (prob.sum(-1) - 1).abs();  // [A]
    if (prob.numel() && off.max().item<double>() > 1e-4)
      return fmt::format(
          "mode_prob sums to {} for a predicted agent (the target, or a slot "
          "whose probabilities are not all 0), not 1",
          number(prob.sum(-1)[off.argmax()].item<double>()));
  }
  if (p.gaussian.defined()) {
    auto g = p.gaussian.index({predicted(present, p.gaussian)});  // [A, M, F, 5]
    if (g.numel() && g.narrow(-1, 2, 2).min().item<double>() <= 0)
      return "gaussian sigma <= 0 for a predicted agent";
    if (g.numel() && g.select(-1, 4).abs().max().item<double>() >= 1)
      return "gaussian |rho| >= 1 for a predicted agent";
  }
  return "";
}

// A property's measurement; passed = within its bound.
struct Measured {
  bool passed;
  std::string detail;
};

Measured causality(Model& model, const Batch& b, uint64_t seed) {
  Batch noisy = b;
  torch::manual_seed(seed + 101);
  noisy.future = torch::randn_like(b.future) * 30.0;
  noisy.future_mask = torch::rand(b.future_mask.sizes(), b.future.options()) < 0.5;
  noisy.maneuver = torch::randint(0, kNumManeuvers, b.maneuver.sizes(), b.maneuver.options());
  const double d =
      max_difference(predict(model, b, seed), predict(model, noisy, seed), b.agent_mask);
  return {d == 0.0, fmt::format("future, future_mask and maneuver replaced by noise: "
                                "predictions changed by {} m (must be 0)",
                                number(d))};
}

Measured masked_slots(Model& model, const Batch& b, uint64_t seed) {
  const auto absent = ~b.agent_mask;                           // [B, N]
  const auto hidden = absent.unsqueeze(-1) | ~b.history_mask;  // [B, N, T]
  const int64_t frames = (~b.history_mask & b.agent_mask.unsqueeze(-1)).sum().item<int64_t>();
  Batch g = b;
  torch::manual_seed(seed + 202);
  g.history = torch::where(hidden.unsqueeze(-1), (torch::rand_like(b.history) - 0.5) * 2e4,
                           b.history);  // +-1e4 m and m/s
  // Absent slots' L and R feasibility at random (K stays feasible: the contract).
  auto coin = torch::rand(b.lane_feasible.sizes(), b.history.options()) < 0.5;
  coin.select(-1, static_cast<int64_t>(Maneuver::kKeep)).fill_(true);
  g.lane_feasible = torch::where(absent.unsqueeze(-1), coin, b.lane_feasible);
  const double d = max_difference(predict(model, b, seed), predict(model, g, seed), b.agent_mask);
  return {d <= kMaskedTolerance,
          fmt::format("garbage (+-1e4; random L/R feasibility) in {} absent slots and {} "
                      "unobserved frames of present agents: present agents' predictions changed "
                      "by {} m (tolerance {})",
                      absent.sum().item<int64_t>(), frames, number(d), number(kMaskedTolerance))};
}

Measured batch_size(Model& model, const Batch& b, uint64_t seed) {
  const Prediction all = predict(model, b, seed);
  const int64_t B = b.batch_size();
  // A sampling model draws its noise for the whole batch: the same seed gives
  // a window the same draws only where it comes first.
  std::vector<int64_t> which =
      samples_of(all) ? std::vector<int64_t>{0} : std::vector<int64_t>{0, B / 3, B - 1};
  double worst = 0.0;
  for (int64_t i : which) {
    const Batch one = select_windows(b, only(b, i));
    worst = std::max(worst, max_difference(predict(model, one, seed),
                                           select_windows(all, only(b, i)), one.agent_mask));
  }
  return {worst <= kBatchTolerance,
          fmt::format("{} alone vs in a batch of {}: differ by {} m (tolerance {})",
                      samples_of(all) ? "the first window (a sampling model)"
                                      : fmt::format("{} windows", which.size()),
                      B, number(worst), number(kBatchTolerance))};
}

Measured determinism(Model& model, const Batch& b, uint64_t seed) {
  const Prediction first = predict(model, b, seed);
  const double same = max_difference(first, predict(model, b, seed), b.agent_mask);
  std::string detail = fmt::format("the same seed twice: differ by {} m", number(same));
  if (!samples_of(first)) return {same == 0.0, detail + " (must be 0)"};
  const Prediction other = predict(model, b, seed + 1);
  const double apart = (first.samples - other.samples).abs().max().item<double>();
  return {same == 0.0 && apart > 0.0,
          detail + fmt::format("; another seed: samples differ by up to {} m (must be > 0)",
                               number(apart))};
}

Measured save_load(const CheckInputs& in, const Batch& b) {
  auto saved = in.build(in.seed);
  if (!saved->module()) return {true, "no parameters"};
  if (!in.checkpoint.empty()) Trainer::load_model(*saved, in.checkpoint);
  std::string tmpl = (fs::temp_directory_path() / "zoo-check-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw Error("zoo check: cannot make a temporary folder");
  const fs::path file = fs::path(tmpl) / "model.pt";
  auto loaded = in.build(in.seed + 1);  // another initialisation
  const Prediction expected = predict(*saved, b, in.seed);
  const double before = max_difference(expected, predict(*loaded, b, in.seed), b.agent_mask);
  double after = kInf;
  try {
    Trainer::save_model(*saved, file);
    Trainer::load_model(*loaded, file);
    after = max_difference(expected, predict(*loaded, b, in.seed), b.agent_mask);
  } catch (...) {
    fs::remove_all(tmpl);
    throw;
  }
  fs::remove_all(tmpl);
  return {after == 0.0,
          fmt::format("a model built with another seed, after loading the saved checkpoint: "
                      "differs by {} m (must be 0; {} m before loading)",
                      number(after), number(before))};
}

Measured edges(Model& model, const std::vector<EdgeScene>& scenes, uint64_t seed) {
  std::vector<std::string> names;
  for (const EdgeScene& e : scenes) {
    const std::string problem = finite_problem(predict(model, e.batch, seed), e.batch);
    if (!problem.empty()) return {false, fmt::format("{}: {}", e.name, problem)};
    names.push_back(e.name);
  }
  return {true,
          fmt::format("{} scenes, every output finite: {}", names.size(), fmt::join(names, ", "))};
}

Measured gradients(const CheckInputs& in, const Batch& b) {
  auto model = in.build(in.seed);
  auto module = model->module();
  if (!model->trainable() || !module) return {true, "no parameters to train"};
  if (!in.checkpoint.empty()) Trainer::load_model(*model, in.checkpoint);
  module->train();
  std::set<std::string> reached, frozen, bad;
  std::vector<std::string> phases;
  for (int64_t epoch : in.epochs) {
    model->begin_epoch(epoch);
    phases.push_back(std::to_string(epoch + 1));
    for (auto& p : module->parameters())
      p.mutable_grad() = torch::Tensor();
    torch::manual_seed(in.seed);
    model->loss(b).at("total").backward();
    for (const auto& item : module->named_parameters()) {
      const at::Tensor& p = item.value();
      if (!p.requires_grad()) {
        frozen.insert(item.key());
        continue;
      }
      const at::Tensor& g = p.grad();
      if (!g.defined()) continue;
      if (!torch::isfinite(g).all().item<bool>()) bad.insert(item.key());
      if (g.abs().max().item<double>() > 0) reached.insert(item.key());
    }
  }
  std::vector<std::string> missed;
  for (const auto& item : module->named_parameters())
    if (item.value().requires_grad() && !reached.count(item.key())) missed.push_back(item.key());
  const std::size_t trainable = module->named_parameters().size() - frozen.size();
  std::string detail = fmt::format(
      "{} of {} trainable tensors got a finite non-zero gradient from the loss of epoch {}",
      trainable - missed.size(), trainable, fmt::join(phases, " and "));
  if (!frozen.empty()) detail += fmt::format(" ({} frozen tensors left out)", frozen.size());
  if (!bad.empty()) detail += fmt::format("; non-finite: {}", *bad.begin());
  if (!missed.empty())
    detail += fmt::format("; none for {}{}", missed.front(),
                          missed.size() > 1 ? fmt::format(" and {} more", missed.size() - 1) : "");
  return {bad.empty() && missed.empty(), detail};
}

Measured prediction(Model& model, const Batch& b, uint64_t seed) {
  const Prediction p = predict(model, b, seed);
  std::string problem = contract_problem(p, b);
  std::vector<std::string> fields;
  for (auto [name, field] : kFields)
    if ((p.*field).defined())
      fields.push_back(fmt::format("{} {}", name, zoo::shape_text((p.*field).sizes().vec())));
  if (problem.empty() && samples_of(p)) {
    const int64_t K = predict(model, b, seed, 5).samples.size(2);
    if (K != 5) problem = fmt::format("PredictOptions::samples = 5 gave K = {}", K);
    fields.push_back("K follows PredictOptions::samples");
  }
  return {problem.empty(), problem.empty() ? fmt::format("{}", fmt::join(fields, ", ")) : problem};
}

}  // namespace

double max_difference(const Prediction& a, const Prediction& b, const at::Tensor& agents) {
  double worst = 0.0;
  for (auto [name, field] : kFields) {
    const at::Tensor &x = a.*field, &y = b.*field;
    if (!x.defined() && !y.defined()) continue;
    if (x.defined() != y.defined() || x.sizes() != y.sizes()) return kInf;
    auto d = (x - y).abs().flatten(2).nan_to_num(kInf, kInf, kInf).amax(-1);  // [B, N]
    auto picked = d.index({agents});
    if (picked.numel()) worst = std::max(worst, picked.max().item<double>());
  }
  return worst;
}

std::vector<Property> run_checks(const CheckInputs& in) {
  auto model = in.build(in.seed);
  if (!in.checkpoint.empty() && model->module()) Trainer::load_model(*model, in.checkpoint);
  const std::map<std::string, std::string> exceptions = model->check_exceptions();
  const Batch& b = in.batch;
  const std::vector<std::pair<std::string, std::function<Measured()>>> checks = {
      {"causality", [&] { return causality(*model, b, in.seed); }},
      {"masked slots", [&] { return masked_slots(*model, b, in.seed); }},
      {"batch size", [&] { return batch_size(*model, b, in.seed); }},
      {"determinism", [&] { return determinism(*model, b, in.seed); }},
      {"save/load", [&] { return save_load(in, b); }},
      {"edge scenes", [&] { return edges(*model, in.edges, in.seed); }},
      {"gradients", [&] { return gradients(in, b); }},
      {"prediction", [&] { return prediction(*model, b, in.seed); }},
  };
  std::vector<Property> out;
  for (const auto& [name, measure] : checks) {
    Measured m;
    try {
      m = measure();
    } catch (const std::exception& e) {
      m = {false, "threw: " + first_line(e.what())};
    }
    Property p{name, m.passed ? Status::kPass : Status::kFail, m.detail};
    if (auto it = exceptions.find(name); it != exceptions.end()) {
      if (!m.passed) p.status = Status::kException;
      p.detail +=
          fmt::format(" [declared exception{}: {}]", m.passed ? ", not needed" : "", it->second);
    }
    out.push_back(std::move(p));
  }
  for (const auto& [name, reason] : exceptions) {
    bool known = false;
    for (const Property& p : out)
      known = known || p.name == name;
    if (!known)
      out.push_back({name, Status::kFail,
                     fmt::format("check_exceptions() names a property zoo check does not have "
                                 "(reason given: {})",
                                 reason)});
  }
  return out;
}

}  // namespace zoo::check
