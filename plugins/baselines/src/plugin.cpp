// The baselines plugin: classic highway predictors to compare against. Each
// model registers itself in its own .cpp (ZOO_REGISTER). What each needs of
// the data is declared where it is built: the lane-slot models (PiP, STDAN,
// WSiP, GaVa, CS-LSTM) refuse the layout "nearest" in one line
// (WindowSpec::require_lane_slots); CV, V-LSTM, S-LSTM (on its metric grid
// there) and GRIP take any layout (README.md, "Layouts").
#include <zoo/plugin.h>

ZOO_PLUGIN("baselines", "0.1.0",
           "highway baselines (CV, V-LSTM, S-LSTM, CS-LSTM, GRIP, PiP, STDAN, WSiP, GaVa)",
           zoo::no_other_components)
