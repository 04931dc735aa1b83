#pragma once
// The synthetic format of a dataset config: [dataset.simulation] -> the
// simulator's options -> recordings at the dataset's frame rate.
#include <vector>

#include <zoo/config.h>

#include "zoo/datasets/recording.h"

namespace zoo::data {

// Reads every [dataset.simulation] key and checks the options; throws a
// one-line "FILE: dataset.simulation.KEY: ..." error.
void check_synthetic_config(const Config& simulation);

// One simulated recording at `frame_rate` Hz.
std::vector<Recording> simulate_recordings(const Config& simulation, double frame_rate);

}  // namespace zoo::data
