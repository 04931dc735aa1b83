#include "op_profile.h"

#include <ATen/record_function.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>

#include <zoo/error.h>

namespace zoo::cli {
namespace {

using Clock = std::chrono::steady_clock;

// One op in flight: when it started, the time and FLOPs of its callees, its
// own FLOPs. A product that calls another (autocast's aten::addmm calls the
// CPU one) counts its FLOPs once, in the innermost.
struct Frame : at::ObserverContext {
  Clock::time_point start;
  double child_ns = 0.0;
  double flops = 0.0, child_flops = 0.0;
  std::string shapes;  // "[11520, 64] x [64, 192]" for the op listed by shape, else empty
};

// RecordFunction takes plain function pointers, so what they record lives
// here, for the one OpProfile that may be running.
std::mutex g_mutex;
std::map<std::string, OpStat> g_stats;
bool g_active = false;
std::string g_by_shape;                    // the op listed once per input shapes
thread_local std::vector<Frame*> t_stack;  // the ops in flight on this thread, innermost last

std::string join(const std::vector<int64_t>& shape) {
  std::string out;
  for (int64_t d : shape)
    out += (out.empty() ? "" : ", ") + std::to_string(d);
  return out;
}

std::unique_ptr<at::ObserverContext> on_start(const at::RecordFunction& fn) {
  auto frame = std::make_unique<Frame>();
  std::vector<std::vector<int64_t>> shapes;
  for (const c10::IValue& v : fn.inputs())
    if (v.isTensor()) shapes.push_back(v.toTensor().sizes().vec());
  frame->flops = matmul_flops(fn.name(), shapes);
  if (!g_by_shape.empty() && g_by_shape == fn.name()) {
    for (const auto& shape : shapes)
      frame->shapes += (frame->shapes.empty() ? " [" : " x [") + join(shape) + "]";
  }
  t_stack.push_back(frame.get());
  frame->start = Clock::now();
  return frame;
}

void on_end(const at::RecordFunction& fn, at::ObserverContext* context) {
  auto* frame = static_cast<Frame*>(context);
  const double ns = std::chrono::duration<double, std::nano>(Clock::now() - frame->start).count();
  // Normally the innermost; an op ended out of order takes its callees with it.
  auto at = std::find(t_stack.rbegin(), t_stack.rend(), frame);
  if (at != t_stack.rend()) t_stack.erase(std::next(at).base(), t_stack.end());
  if (!t_stack.empty()) t_stack.back()->child_ns += ns, t_stack.back()->child_flops += frame->flops;
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_active) return;
  OpStat& s = g_stats[fn.name() + frame->shapes];
  s.calls += 1;
  s.self_ms += std::max(0.0, ns - frame->child_ns) * 1e-6;
  s.flops += std::max(0.0, frame->flops - frame->child_flops);
}

// shape[size + i] for a negative i; 0 when the shape is too short.
double dim_from_end(const std::vector<int64_t>& shape, std::size_t i) {
  return shape.size() >= i ? static_cast<double>(shape[shape.size() - i]) : 0.0;
}

}  // namespace

double matmul_flops(const std::string& op, const std::vector<std::vector<int64_t>>& shapes) {
  auto product = [&](std::size_t a, std::size_t b) -> double {  // [.., m, k] x [.., k, n]
    if (shapes.size() <= std::max(a, b)) return 0.0;
    const auto &x = shapes[a], &y = shapes[b];
    double batch = 1.0;
    for (std::size_t i = 0; i + 2 < x.size(); ++i)
      batch *= static_cast<double>(x[i]);
    return 2.0 * batch * dim_from_end(x, 2) * dim_from_end(x, 1) * dim_from_end(y, 1);
  };
  auto vector = [&](std::size_t a) -> double {  // [m, n] x [n]
    if (shapes.size() <= a) return 0.0;
    double n = 2.0;
    for (int64_t s : shapes[a])
      n *= static_cast<double>(s);
    return n;
  };
  // zoo::nn::linear's products on oneDNN (core/src/nn/linear.cpp) and the GRU backward's on a
  // packed weight (core/src/nn/gru_sequence.cpp): a [M, K] x b [K, N].
  if (op == "aten::mm" || op == "aten::bmm" || op == "zoo::onednn_mm" || op == "zoo::packed_mm")
    return product(0, 1);
  // zoo's GRU step on a packed weight (core/src/nn/packed_step.cpp): h [R, H] x W_hh^T [H, 3H].
  // The training node that projects each step (core/src/nn/gru_projected.cpp), inputs x [R, T,
  // I] and w_hh [3H, H]: per step x_t W_ih^T and h W_hh^T; its backward twice that (the input
  // gradients and the weight gradients).
  if ((op == "zoo::gru_projected" || op == "zoo::gru_projected_backward") && shapes.size() >= 2 &&
      shapes[0].size() == 3 && shapes[1].size() == 2) {
    const double R = static_cast<double>(shapes[0][0]), T = static_cast<double>(shapes[0][1]),
                 I = static_cast<double>(shapes[0][2]), H = static_cast<double>(shapes[1][1]);
    const double forward = 6.0 * T * R * H * (I + H);
    return op == "zoo::gru_projected" ? forward : 2.0 * forward;
  }
  if (op == "zoo::gru_packed_step" && !shapes.empty() && shapes[0].size() == 2)
    return 6.0 * static_cast<double>(shapes[0][0]) *
           static_cast<double>(shapes[0][1] * shapes[0][1]);
  if (op == "aten::addmm" || op == "aten::addmm_" || op == "aten::baddbmm" || op == "aten::addbmm")
    return product(1, 2);
  if (op == "aten::mv" || op == "aten::dot") return vector(0);
  if (op == "aten::addmv") return vector(1);
  return 0.0;
}

OpProfile::OpProfile(const std::string& by_shape) {
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_active) throw Error("zoo bench: only one op profile can run at a time");
    g_active = true;
    g_stats.clear();
    g_by_shape = by_shape;
  }
  handle_ = at::addGlobalCallback(
      at::RecordFunctionCallback(on_start, on_end)
          .needsInputs(true)
          .scopes({at::RecordScope::FUNCTION, at::RecordScope::BACKWARD_FUNCTION}));
  running_ = true;
}

OpProfile::~OpProfile() {
  if (running_) stop();
}

std::vector<OpStat> OpProfile::stop() {
  if (running_) at::removeCallback(handle_);
  running_ = false;
  std::lock_guard<std::mutex> lock(g_mutex);
  g_active = false;
  std::vector<OpStat> out;
  for (auto& [name, s] : g_stats) {
    out.push_back(s);
    out.back().name = name;
  }
  std::sort(out.begin(), out.end(),
            [](const OpStat& a, const OpStat& b) { return a.self_ms > b.self_ms; });
  return out;
}

}  // namespace zoo::cli
