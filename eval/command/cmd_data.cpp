// zoo data simulate --out DIR [--minutes M] [--lanes L] [--seed S] [--format highd|ngsim]
#include <fmt/format.h>

#include <iostream>

#include <zoo/datasets/synthetic/simulator.h>
#include <zoo/datasets/synthetic/writers.h>

#include <zoo/datasets/stats.h>
#include <zoo/json.h>

#include "commands.h"
#include "pipeline.h"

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

int stats(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string file;
  bool json = false;
  po::options_description desc("options");
  desc.add_options()("dataset", po::value<std::string>(&file)->required(), "dataset config")(
      "json", po::bool_switch(&json), "print one JSON object on stdout");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("dataset", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  apply_runtime(common);
  Session session(common);
  Config config = session.load_config(file, common);
  for (const char* k : {"model", "train", "eval"})
    config.mark_used(k);
  data::OpenedDataset dataset = open_dataset(config, common, session.registries);
  config.check_unused();
  const data::DatasetStats s =
      data::dataset_stats(dataset.set, dataset.spec.windows, dataset.spec.split);
  const data::WindowOptions& o = dataset.spec.windows;
  if (json) {
    JsonWriter w;
    w.begin_object()
        .key("dataset")
        .value(dataset.spec.name)
        .key("format")
        .value(dataset.spec.format);
    w.key("frame_rate").value(dataset.spec.frame_rate).key("recordings").value(s.recordings);
    w.key("layout").value(layout_name(o.layout)).key("agents").value(o.slots());
    w.key("frame").value(frame_name(o.frame)).key("protocol").value(sample_set_name(o.protocol));
    w.key("maneuver").value(maneuver_rule_name(o.maneuver));
    w.key("vehicles")
        .value(s.vehicles)
        .key("tracks")
        .value(s.tracks)
        .key("rows")
        .value(s.rows)
        .key("frames")
        .value(s.frames);
    w.key("windows").begin_object();
    int64_t total = 0;
    for (const auto& [split, n] : s.windows)
      w.key(split).value(n), total += n;
    w.key("total").value(total).end_object();
    w.key("maneuvers").begin_object();
    for (int m = 0; m < kNumManeuvers; ++m) {
      w.key(kManeuverNames[static_cast<std::size_t>(m)])
          .value(s.maneuvers[static_cast<std::size_t>(m)]);
    }
    w.end_object().key("maneuvers_by_split").begin_object();
    for (const auto& [split, counts] : s.maneuvers_by_split) {
      w.key(split).begin_object();
      for (int m = 0; m < kNumManeuvers; ++m) {
        w.key(kManeuverNames[static_cast<std::size_t>(m)])
            .value(counts[static_cast<std::size_t>(m)]);
      }
      w.end_object();
    }
    w.end_object()
        .key("neighbours_mean")
        .value(s.neighbours_mean)
        .key("neighbours_histogram")
        .begin_array();
    for (int64_t n : s.neighbour_histogram)
      w.value(n);
    w.end_array().key("lane_changes").begin_object().key("left").value(s.lane_changes_left);
    w.key("right").value(s.lane_changes_right).end_object();
    w.key("speed")
        .begin_object()
        .key("min")
        .value(s.speed_min)
        .key("max")
        .value(s.speed_max)
        .end_object();
    w.key("road");
    if (s.lane_polylines == 0) {
      w.null();
    } else {
      w.begin_object().key("polylines").value(s.lane_polylines);
      w.key("points").value(s.lane_points);
      w.key("behind_m").value(dataset.spec.windows.behind);
      w.key("ahead_m").value(dataset.spec.windows.ahead);
      w.key("polylines_per_window").begin_object().key("min").value(s.polylines_min);
      w.key("mean").value(s.polylines_mean).key("max").value(s.polylines_max);
      w.key("by_type").begin_object();
      for (int k = 0; k < kNumLaneTypes; ++k)
        w.key(std::string(kLaneTypeNames[static_cast<std::size_t>(k)]))
            .value(s.polylines_by_type[static_cast<std::size_t>(k)]);
      w.end_object().end_object().end_object();
    }
    w.key("sample_sets").begin_object();
    for (const auto& p : s.sample_sets) {
      w.key(p.protocol).begin_object().key("agents_mean").value(p.agents_mean);
      for (const auto& [what, counts] : {std::pair{"scenes", &p.scenes}, {"targets", &p.targets}}) {
        w.key(what).begin_object();
        for (const auto& [split, n] : *counts)
          w.key(split).value(n);
        w.end_object();
      }
      w.end_object();
    }
    w.end_object();
    w.key("cache")
        .value(dataset.from_cache ? "hit" : "built")
        .key("seconds")
        .value(dataset.seconds);
    w.end_object();
    std::cout << w.str() << "\n";
    return kExitOk;
  }
  int64_t total = 0;
  for (const auto& [split, n] : s.windows)
    total += n;
  std::cout << fmt::format(
      "dataset {} ({}, {:g} Hz): {} recording(s), {} {} ({} tracks), {} rows, {} frames\n",
      dataset.spec.name, dataset.spec.format, dataset.spec.frame_rate, s.recordings, s.vehicles,
      dataset.spec.lanes ? "vehicles" : "agents", s.tracks, s.rows, s.frames);
  std::cout << fmt::format(
      "windows: {} (train {}, val {}, test {}); layout {} ({} agents), {} "
      "frame, sample set {}, maneuvers by {}\n",
      total, s.windows.at("train"), s.windows.at("val"), s.windows.at("test"),
      layout_name(o.layout), o.slots(), frame_name(o.frame), sample_set_name(o.protocol),
      maneuver_rule_name(o.maneuver));
  auto pct = [total](int64_t n) {
    return total ? 100.0 * static_cast<double>(n) / static_cast<double>(total) : 0.0;
  };
  std::cout << fmt::format("maneuvers: L {} ({:.1f} %), K {} ({:.1f} %), R {} ({:.1f} %)\n",
                           s.maneuvers[0], pct(s.maneuvers[0]), s.maneuvers[1], pct(s.maneuvers[1]),
                           s.maneuvers[2], pct(s.maneuvers[2]));
  std::cout << fmt::format("neighbours per window: mean {:.2f}; histogram 0..{}:",
                           s.neighbours_mean, s.neighbour_histogram.size() - 1);
  for (int64_t n : s.neighbour_histogram)
    std::cout << " " << n;
  std::cout << "\n";
  if (dataset.spec.lanes)
    std::cout << fmt::format("lane changes: {} left, {} right; ", s.lane_changes_left,
                             s.lane_changes_right);
  std::cout << fmt::format("speed {:.1f} to {:.1f} m/s\n", s.speed_min, s.speed_max);
  for (const auto& p : s.sample_sets) {
    std::cout << fmt::format(
        "sample set {}: scenes train {} / val {} / test {}, targets train {} / val {} / test {}, "
        "{:.2f} agents per window\n",
        p.protocol, p.scenes.at("train"), p.scenes.at("val"), p.scenes.at("test"),
        p.targets.at("train"), p.targets.at("val"), p.targets.at("test"), p.agents_mean);
  }
  if (s.lane_polylines == 0) {
    std::cout << "road context: none\n";
  } else {
    std::cout << fmt::format(
        "road context: {} to {} lane polylines per window (mean {:.2f}: {:.2f} centre lines, "
        "{:.2f} markings, {:.2f} road edges), up to {} of {} points over {:g} m behind to {:g} m "
        "ahead\n",
        s.polylines_min, s.polylines_max, s.polylines_mean, s.polylines_by_type[0],
        s.polylines_by_type[1], s.polylines_by_type[2], s.lane_polylines, s.lane_points,
        dataset.spec.windows.behind, dataset.spec.windows.ahead);
  }
  return kExitOk;
}

}  // namespace

Command data_stats_command() {
  return make_command("data stats", "DATASET.toml [--json]",
                      "vehicles, windows per split, L/K/R, neighbours, lane changes, speeds",
                      stats);
}

Command data_simulate_command() {
  return make_command(
      "data simulate", "--out DIR [--minutes M] [--lanes L] [--seed S] [--format highd|ngsim]",
      "simulate the synthetic highway and write it as HighD or NGSIM files", simulate);
}

}  // namespace zoo::cli
