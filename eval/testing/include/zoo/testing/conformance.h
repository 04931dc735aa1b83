#pragma once
// The conformance check every model plugin passes (DESIGN §8; `zoo check`):
// eight properties of the SDK's contract, each measured on a batch of
// windows (hand-built or real) and on edge scenes.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <zoo/batch.h>
#include <zoo/model.h>

#include "zoo/testing/scenes.h"

namespace zoo::check {

struct Property {
  enum class Status { kPass, kFail, kException };
  std::string name;  // "causality", "masked slots", ...
  Status status = Status::kPass;
  std::string detail;  // what was measured, with the number
};

struct CheckInputs {
  // A fresh model with torch seeded by `seed` (its own initialisation).
  std::function<std::shared_ptr<Model>(uint64_t seed)> build;
  std::filesystem::path checkpoint;  // loaded into each model built; empty: as initialised
  Batch batch;                       // the windows most properties are measured on
  std::vector<EdgeScene> edges;
  std::vector<int64_t> epochs;  // the training epochs whose loss the gradient check takes
  uint64_t seed = 0;
};

// Tolerances: masked slots 1e-5 m, batch size 1e-4 m (float32 GEMM blocking
// differs with the batch size); causality, determinism and the save/load
// round trip must be exact.
inline constexpr double kMaskedTolerance = 1e-5;
inline constexpr double kBatchTolerance = 1e-4;

// Every property, in the order of DESIGN §8; a property the model declares
// in Model::check_exceptions() and fails is an exception, not a failure.
std::vector<Property> run_checks(const CheckInputs& inputs);

// The largest absolute difference between the fields two predictions fill,
// over the agents where `agents` [B, N] is true; +inf when one fills a
// field the other does not, their shapes differ, or a value is NaN.
double max_difference(const Prediction& a, const Prediction& b, const at::Tensor& agents);

}  // namespace zoo::check
