#include "augment.h"

#include <torch/torch.h>

#include <cmath>
#include <random>
#include <vector>

namespace zoo::cli {
namespace {

// Rotates the (x, y) pairs in channels [c, c + 2) of t ([B, ...]) by
// (cos, sin) of shape [B]; t is changed in place.
void rotate_pairs(at::Tensor& t, const at::Tensor& cos, const at::Tensor& sin, int64_t c) {
  std::vector<int64_t> shape(t.dim() - 1, 1);
  shape[0] = t.size(0);
  const at::Tensor co = cos.view(shape), si = sin.view(shape);  // [B, 1, ..., 1]
  const at::Tensor x = t.select(-1, c).clone(), y = t.select(-1, c + 1).clone();
  t.select(-1, c).copy_(co * x - si * y);
  t.select(-1, c + 1).copy_(si * x + co * y);
}

}  // namespace

void rotate_windows(Batch& batch, const std::vector<double>& angles) {
  const at::Tensor a = torch::tensor(angles, torch::kFloat64).to(batch.history.device());
  const at::Tensor cos = a.cos().to(torch::kFloat32), sin = a.sin().to(torch::kFloat32);  // [B]
  rotate_pairs(batch.history, cos, sin, 0);                           // [B, N, T, 4]: x, y
  rotate_pairs(batch.history, cos, sin, 2);                           //               vx, vy
  rotate_pairs(batch.future, cos, sin, 0);                            // [B, N, F, 2]
  if (batch.lanes.defined()) rotate_pairs(batch.lanes, cos, sin, 0);  // [B, L, P, 2]
}

std::vector<double> rotation_angles(uint64_t seed, int64_t epoch, int64_t index, int64_t windows) {
  // One stream per (seed, epoch, batch): resumable and the same on every rank.
  std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32),
                    static_cast<uint32_t>(epoch), static_cast<uint32_t>(index), 0x726f74u};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> turn(0.0, 2.0 * M_PI);
  std::vector<double> angles(static_cast<size_t>(windows));
  for (double& angle : angles)
    angle = turn(rng);
  return angles;
}

RotatedSource::~RotatedSource() = default;

Batch RotatedSource::batch(int64_t index, int64_t epoch) {
  Batch b = source_.batch(index, epoch);
  rotate_windows(b, rotation_angles(seed_, epoch, index, b.batch_size()));
  return b;
}

Batch RotatedSource::batch_part(int64_t index, int64_t epoch, int64_t begin, int64_t end) {
  Batch b = source_.batch_part(index, epoch, begin, end);
  const std::vector<double> all = rotation_angles(seed_, epoch, index, end);
  rotate_windows(b, std::vector<double>(all.begin() + begin, all.end()));
  return b;
}

}  // namespace zoo::cli
