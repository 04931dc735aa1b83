// The baselines plugin: classic highway predictors to compare against.
#include <zoo/plugin.h>

#include "constant_velocity.h"
#include "vlstm.h"

namespace {

void register_components(zoo::Registries& registries) {
  registries.models.add(
      "cv",
      [](const zoo::Config& config, zoo::Registries&) {
        return std::make_unique<zoo::baselines::ConstantVelocityModel>(config);
      },
      "constant velocity: each agent's recent mean velocity, extrapolated");
  registries.models.add(
      "vlstm",
      [](const zoo::Config& config, zoo::Registries&) {
        return std::make_unique<zoo::baselines::VanillaLstmModel>(config);
      },
      "V-LSTM: LSTM encoder-decoder over each agent's own history (no interaction)");
}

}  // namespace

ZOO_PLUGIN("baselines", "0.1.0", "classic highway baselines (constant velocity, V-LSTM)",
           register_components)
