// The plugin's entry: its manifest and the function that registers the
// model. ZOO_PLUGIN records the zoo ABI and LibTorch versions this was built
// with; zoo refuses the plugin when they differ from its own. Nothing here
// needs editing: the name comes from CMakeLists.txt, the rest from model.cpp.
#include <zoo/plugin.h>
#include <zoo/registry.h>

#include "model.h"

namespace {

void register_components(zoo::Registries& registries) {
  zoo::add_component<zoo_model::LinearMotionModel>(
      registries.models, ZOO_MODEL_NAME, "an out-of-tree model plugin (examples/plugin-template)");
}

}  // namespace

ZOO_PLUGIN(ZOO_MODEL_NAME, "0.1.0", "an out-of-tree model plugin", register_components)
