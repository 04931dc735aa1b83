#pragma once
// FrameStride: a model that runs at a coarser rate than the data. Deo &
// Trivedi (CS-LSTM, S-LSTM) and GRIP sample NGSIM at 5 Hz, every 2nd
// frame of its 10 Hz: the history is read every `stride` frames back from
// the last one, the network predicts ceil(F / stride) coarse future steps,
// and the prediction is interpolated back to the batch's F frames.
#include <cstdint>

#include <ATen/core/Tensor.h>

namespace zoo::baselines {

struct FrameStride {
  int64_t stride = 1;

  // The history frames read, oldest first: ..., T-1-2s, T-1-s, T-1 [T'] int64.
  at::Tensor history_frames(int64_t T, const at::Device& device) const;
  // Coarse future steps the network predicts for F frames: ceil(F / stride).
  int64_t future_steps(int64_t F) const { return (F + stride - 1) / stride; }
  // The future frame of each coarse step that lies within F: (k+1) s - 1 [S'] int64.
  at::Tensor future_frames(int64_t F, const at::Device& device) const;
  // Coarse values [R, S, C] at (k+1) s frames after the last observed one,
  // with the value 0 there (the anchor), linearly interpolated to [R, F, C].
  at::Tensor upsample(const at::Tensor& coarse, int64_t F) const;
};

}  // namespace zoo::baselines
