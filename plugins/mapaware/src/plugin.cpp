// The mapaware plugin: predictors that read the road context (Batch::lanes).
#include <zoo/plugin.h>
#include <zoo/registry.h>

#include "gameformer.h"
#include "multipath.h"

namespace {

void register_components(zoo::Registries& registries) {
  using namespace zoo::mapaware;
  zoo::add_component<GameFormerModel>(
      registries.models, "gameformer",
      "GameFormer: Transformer over agents and lane segments, level-k interactive decoding");
  zoo::add_component<MultiPathModel>(registries.models, "multipath",
                                     "MultiPath++: context-gating encoders of history, agents and "
                                     "lanes, learned anchors, Gaussian mixture, trajectory "
                                     "aggregation");
}

}  // namespace

ZOO_PLUGIN("mapaware", "0.1.0", "road-aware predictors on Batch::lanes (GameFormer, MultiPath++)",
           register_components)
