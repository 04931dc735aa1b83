#pragma once
// Component: the common base of everything a Registry creates. Its virtual
// destructor is defined in libzoo_core, so the deleter that the registry
// attaches to each object (and that keeps the object's plugin loaded until
// the object is gone) is core code, never code of the plugin being unloaded.
#include <map>
#include <memory>
#include <string>

#include <ATen/core/Tensor.h>

namespace torch {
namespace nn {
class Module;
}
}  // namespace torch

namespace zoo {

// Named loss terms; the trainer optimises "total" and logs every term.
using LossTerms = std::map<std::string, at::Tensor>;

class Component {
 public:
  virtual ~Component();
  // The torch module that owns this component's parameters, or nullptr for
  // a component without parameters.
  virtual std::shared_ptr<torch::nn::Module> module() { return nullptr; }
};

}  // namespace zoo
