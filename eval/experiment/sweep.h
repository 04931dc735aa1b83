#pragma once
// Sweeps: an experiment's [sweep] table turns one of its runs into one run
// per value (or per combination of values) of some config keys.
//
//   [sweep]
//   run = "rhino"                                   # the run it varies
//   keys = ["model.history_encoder.scales",         # set together (one key:
//           "model.future_encoder.scales"]          #   key = "...")
//   values = [[2], [2, 3], [2, 3, 5], [2, 3, 5, 7]]
//   labels = ["S=1", "S=2", "S=3", "S=4"]           # optional
//
//   [sweep.grid]                                    # or: every combination
//   model.dim = [64, 128]                           #   (dotted keys, unquoted)
//   model.samples = [5, 20]
//
// Each point becomes the run "<run>-<label>"; the default label is
// "<last part of the first key>=<value>" (e.g. "scales=2-3-5").
#include <string>
#include <utility>
#include <vector>

#include <zoo/config.h>

namespace zoo::cli {

struct SweepPoint {
  std::string label;
  // Config keys (from the model config's root) and the TOML value each gets.
  std::vector<std::pair<std::string, std::string>> assignments;
};

struct Sweep {
  std::string run;  // the experiment's run it varies; "" = no sweep
  std::vector<SweepPoint> points;
};

// Reads `sweep` (the experiment's [sweep] table; empty: no sweep). Bad
// values are one-line errors naming the key.
Sweep read_sweep(const Config& sweep);

// A value's text as a run-name part: "[2, 3, 5]" -> "2-3-5", "'a b'" -> "a_b".
std::string value_label(const std::string& toml_text);

}  // namespace zoo::cli
