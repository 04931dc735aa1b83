// The baselines plugin: classic highway predictors to compare against.
// What each model needs of the data is declared where it is built: the
// lane-slot models (PiP, STDAN, WSiP, GaVa, CS-LSTM) refuse the layout
// "nearest" in one line (WindowSpec::require_lane_slots); CV, V-LSTM,
// S-LSTM (on its metric grid there) and GRIP take any layout (README.md,
// "Layouts").
#include <zoo/plugin.h>
#include <zoo/registry.h>

#include "constant_velocity.h"
#include "gava.h"
#include "grip.h"
#include "pip.h"
#include "social_lstm.h"
#include "stdan.h"
#include "vlstm.h"
#include "wsip.h"

namespace {

void register_components(zoo::Registries& registries) {
  using namespace zoo::baselines;
  using zoo::add_component;
  auto& models = registries.models;
  add_component<ConstantVelocityModel>(
      models, "cv", "constant velocity: each agent's recent mean velocity, extrapolated");
  add_component<VanillaLstmModel>(
      models, "vlstm",
      "V-LSTM: LSTM encoder-decoder over each agent's own history (no interaction)");
  add_component<SLstmModel>(models, "slstm",
                            "S-LSTM: LSTM encoders, fully connected social pooling over a 13 x 3 "
                            "lane grid (or Alahi et al.'s metric grid), LSTM decoder");
  add_component<CsLstmModel>(
      models, "cslstm",
      "CS-LSTM: convolutional social pooling, 3 x 2 maneuver-based Gaussian decoder");
  add_component<GripModel>(
      models, "grip",
      "GRIP: graph convolution over the window's agents, GRU seq2seq for every agent");
  add_component<PipModel>(
      models, "pip",
      "PiP: planning coupling with a neighbour's plan, target fusion, maneuver-based decoder");
  add_component<StdanModel>(
      models, "stdan",
      "STDAN: spatial and temporal multi-head attention, gated fusion, intention-based decoder");
  add_component<WsipModel>(
      models, "wsip",
      "WSiP: vehicles as waves, local and global wave-superposition pooling, maneuver decoder");
  add_component<GavaModel>(
      models, "gava",
      "GaVa: speed-adaptive visual-sector attention over the neighbours, maneuver decoder");
}

}  // namespace

ZOO_PLUGIN("baselines", "0.1.0",
           "highway baselines (CV, V-LSTM, S-LSTM, CS-LSTM, GRIP, PiP, STDAN, WSiP, GaVa)",
           register_components)
