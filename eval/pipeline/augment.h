#pragma once
// Training-time augmentation ([train] augment): "rotate" turns each training
// window by its own uniform random angle about the window's origin (the
// target's position at t), as GroupNet and AgentFormer train on ETH/UCY.
// Positions, velocities, the ground-truth future and the road context turn
// together, so a window stays causal and self-consistent; masks, labels and
// feasibility are untouched (L / K / R are relative to the target's own
// heading). Validation and test windows are never turned. The angles are a
// pure function of (seed, epoch, batch index), so a resumed or data-parallel
// run turns every window as an uninterrupted single process does.
#include <cstdint>

#include <zoo/batch.h>
#include <zoo/trainer.h>

namespace zoo::cli {

// Turns window b of `batch` by angles[b] radians (counter-clockwise):
// history x, y and vx, vy, future x, y and lanes x, y. angles: [B] float64.
void rotate_windows(Batch& batch, const std::vector<double>& angles);

// The angles of the index-th batch of `epoch`, one per window of a batch of
// `windows`, uniform in [0, 2 pi).
std::vector<double> rotation_angles(uint64_t seed, int64_t epoch, int64_t index, int64_t windows);

// `source` with every batch turned by rotation_angles (source outlives it).
class RotatedSource : public BatchSource {
 public:
  RotatedSource(BatchSource& source, uint64_t seed) : source_(source), seed_(seed) {}
  ~RotatedSource() override;
  int64_t num_batches() const override { return source_.num_batches(); }
  int64_t num_windows() const override { return source_.num_windows(); }
  int64_t batch_windows(int64_t index) const override { return source_.batch_windows(index); }
  Batch batch(int64_t index, int64_t epoch) override;
  Batch batch_part(int64_t index, int64_t epoch, int64_t begin, int64_t end) override;

 private:
  BatchSource& source_;
  uint64_t seed_;
};

}  // namespace zoo::cli
