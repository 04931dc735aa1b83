#pragma once
// What `zoo check` measures a model on, shared by the command
// (cmd_check.cpp) and the Python module's zoo.check.
#include <cstdint>
#include <string>

#include <zoo/config.h>
#include <zoo/datasets/dataset.h>
#include <zoo/testing/conformance.h>

namespace zoo::cli {

// Windows of zoo check's properties.
inline constexpr int64_t kCheckWindows = 64;

// The first kCheckWindows windows of the dataset's test split (of its
// training split when it has no test windows).
Batch check_dataset_batch(const data::OpenedDataset& dataset);

// The check's inputs for models that `build` makes from `model_config`
// (its [train] epochs give the epochs of the gradient property), measured
// on `batch` and the edge scenes of `window`'s shape and layout; on cuda
// when `device` is.
check::CheckInputs check_inputs(std::function<std::shared_ptr<Model>(uint64_t)> build,
                                const Config& model_config, Batch batch, const WindowSpec& window,
                                const std::string& checkpoint, uint64_t seed,
                                const std::string& device);

}  // namespace zoo::cli
