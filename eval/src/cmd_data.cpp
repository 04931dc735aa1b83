// zoo data simulate --out DIR [--minutes M] [--lanes L] [--seed S] [--format highd|ngsim]
#include <fmt/format.h>

#include <iostream>

#include <zoo/datasets/synthetic/simulator.h>
#include <zoo/datasets/synthetic/writers.h>

#include "commands.h"

namespace zoo::cli {
namespace {

int simulate(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string out, format = "highd";
  data::synthetic::SimulationOptions options;
  po::options_description desc("options");
  desc.add_options()("out", po::value<std::string>(&out)->required(), "output folder")(
      "minutes", po::value<double>(&options.minutes)->default_value(options.minutes),
      "recorded minutes")("lanes", po::value<int>(&options.lanes)->default_value(options.lanes),
                          "number of lanes")(
      "format", po::value<std::string>(&format)->default_value(format),
      "highd (3 files, 25 Hz) or ngsim (original export, 10 Hz)");
  add_common_options(desc, common);
  po::variables_map vm;
  if (!parse(self, args, desc, {}, vm, common)) return kExitOk;
  if (format != "highd" && format != "ngsim") {
    throw UsageError("--format: expected highd or ngsim, got '" + format + "'");
  }
  apply_runtime(common);
  options.seed = vm["seed"].defaulted() ? options.seed : common.seed;
  options.frame_rate = format == "highd" ? 25.0 : 10.0;
  data::synthetic::validate(options);
  data::synthetic::SimulationStats stats;
  data::Recording recording = data::synthetic::simulate(options, &stats);
  std::filesystem::path dir(out);
  if (format == "highd") {
    data::synthetic::write_highd(recording, dir, 1);
  } else {
    data::synthetic::write_ngsim(recording, dir / "synthetic_ngsim.csv");
  }
  std::cout << fmt::format(
      "{}: {} vehicles, {:.1f} min at {:.0f} Hz, {} lane changes left and {} right ({} layout)\n",
      dir.string(), recording.tracks.size(), options.minutes, options.frame_rate,
      stats.lane_changes_left, stats.lane_changes_right, format);
  return kExitOk;
}

}  // namespace

Command data_simulate_command() {
  return make_command(
      "data simulate", "--out DIR [--minutes M] [--lanes L] [--seed S] [--format highd|ngsim]",
      "simulate the synthetic highway and write it as HighD or NGSIM files", simulate);
}

}  // namespace zoo::cli
