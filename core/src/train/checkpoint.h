#pragma once
// Checkpoint files (DESIGN §8): the model, the optimizer and the training
// state, a checksum trailer, written atomically; read back with one line
// naming the file for anything that is not a zoo checkpoint of this config.
#include <filesystem>
#include <string>

#include "zoo/model.h"
#include "zoo/train_loop.h"

namespace torch::optim {
class Optimizer;
}

namespace zoo {

// Writes `file`: `model`, `optimizer` and `state`, with `hash`.
void save_checkpoint(const std::filesystem::path& file, Model& model,
                     torch::optim::Optimizer& optimizer, const TrainState& state,
                     const std::string& hash);

// The training state of `last` (resume): the model's and optimizer's
// parameters loaded, the bookkeeping and the random generator restored.
TrainState resume_from(const std::filesystem::path& last, Model& model,
                       torch::optim::Optimizer& optimizer, const std::string& config_hash);

}  // namespace zoo
