#pragma once
// A model's parameters as one in-memory archive, and loaded back (the
// save -> load tests of the model suites).
#include <torch/torch.h>

#include <sstream>
#include <string>

#include <zoo/model.h>

namespace zoo::test {

inline std::string save_state(zoo::Model& model) {
  torch::serialize::OutputArchive archive;
  model.module()->save(archive);
  std::ostringstream out;
  archive.save_to(out);
  return out.str();
}

inline void load_state(zoo::Model& model, const std::string& bytes) {
  torch::serialize::InputArchive archive;
  std::istringstream in(bytes);
  archive.load_from(in);
  model.module()->load(archive);
}

}  // namespace zoo::test
