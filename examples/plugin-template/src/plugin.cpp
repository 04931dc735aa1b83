// The plugin's one entry: its manifest and the function that registers its
// components. ZOO_PLUGIN records the zoo ABI and LibTorch versions this was
// built with; zoo refuses the plugin when they differ from its own.
#include <zoo/plugin.h>

#include "linear_motion_model.h"

namespace {

void register_components(zoo::Registries& registries) {
  registries.models.add(
      "template-linear",
      [](const zoo::Config& config, zoo::Registries&) {
        return std::make_unique<zoo_template::LinearMotionModel>(config);
      },
      "template: MLP from the last frames to the future displacement");
}

}  // namespace

ZOO_PLUGIN("template", "0.1.0", "example out-of-tree model plugin", register_components)
