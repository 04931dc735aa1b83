#pragma once
// Where a model's time goes, per op kind (zoo bench --profile-ops). A scope
// that, while alive, times every ATen op and autograd node run on any thread
// through LibTorch's RecordFunction callbacks and counts the floating-point
// operations of the matrix products (the ops that reach BLAS / oneDNN).
// Self time: an op's time minus the ops it called (aten::linear's time is
// mostly its aten::addmm's). Torch-free header.
#include <cstdint>
#include <string>
#include <vector>

namespace zoo::cli {

struct OpStat {
  std::string name;      // "aten::addmm", "MmBackward0", "zoo::gru_cell", ...
  int64_t calls = 0;     // over the profiled runs
  double self_ms = 0.0;  // time in the op itself, not in the ops it called
  double flops = 0.0;    // matrix products only: 2 m k n per product
};

// Only one OpProfile at a time (the callbacks are process-wide).
class OpProfile {
 public:
  // Starts recording. The op named `by_shape` ("aten::mm") is listed once
  // per set of input shapes: "aten::mm [11520, 64] x [64, 192]".
  explicit OpProfile(const std::string& by_shape = "");
  ~OpProfile();  // stops (if stop() was not called)
  OpProfile(const OpProfile&) = delete;
  OpProfile& operator=(const OpProfile&) = delete;
  // Stops recording; the ops by self time, largest first.
  std::vector<OpStat> stop();

 private:
  uint64_t handle_ = 0;
  bool running_ = false;
};

// The FLOPs of one product given its input shapes (outer vector: the op's
// tensor inputs in order), or 0 for an op that is not a matrix product.
// aten::mm / aten::addmm / aten::bmm / aten::baddbmm / aten::addbmm /
// aten::mv / aten::addmv / aten::dot.
double matmul_flops(const std::string& op, const std::vector<std::vector<int64_t>>& shapes);

}  // namespace zoo::cli
