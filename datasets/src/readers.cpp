// The built-in readers (ngsim, highd, synthetic) and the reader lookup.
#include "zoo/datasets/readers.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include <zoo/error.h>

#include "zoo/datasets/dataset.h"
#include "zoo/datasets/ethucy.h"
#include "zoo/datasets/highd.h"
#include "zoo/datasets/ngsim.h"
#include "zoo/datasets/synthetic_source.h"

namespace zoo::data {
namespace fs = std::filesystem;
namespace {

// dataset.files (or another list `key`): each entry must exist; relative
// entries resolve against the config that names them. Folders count by
// their files' sizes and times.
std::vector<fs::path> input_files(const Config& d, std::string* fingerprint,
                                  const std::string& key = "files", bool required = true) {
  std::vector<fs::path> files;
  if (required || d.has(key)) files = d.get_path_list(key);
  if (files.empty() && required) d.fail(key, "expected at least one file or folder");
  for (const fs::path& f : files) {
    std::error_code ec;
    if (!fs::exists(f, ec)) {
      d.fail(key, fmt::format("'{}' does not exist (see the README for where the downloaded "
                              "files go)",
                              f.string()));
    }
    std::vector<fs::path> members{f};
    if (fs::is_directory(f, ec)) {
      members.clear();
      for (const auto& e : fs::directory_iterator(f, ec))
        members.push_back(e.path());
      std::sort(members.begin(), members.end());
    }
    for (const fs::path& m : members) {
      if (!fs::is_regular_file(m, ec)) continue;
      auto time = fs::last_write_time(m, ec).time_since_epoch().count();
      *fingerprint += fmt::format("{} {} {}\n", m.string(), fs::file_size(m, ec), time);
    }
  }
  return files;
}

// dataset.segment = [min_x, max_x]: the straight stretch to keep (m).
std::pair<double, double> segment(const Config& d) {
  std::vector<double> s = d.get_double_list("segment", {});
  if (s.empty())
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  if (s.size() != 2 || !(s[0] < s[1])) {
    d.fail("segment", "expected [min_x, max_x] in metres with min_x < max_x");
  }
  return {s[0], s[1]};
}

// "synthetic": the simulated highway of [dataset.simulation]. Its recorded
// velocities are the simulator's state at each frame: causal.
class SyntheticReader : public Reader {
 public:
  static Schema schema() {
    return dataset_schema().table(
        "simulation", "[dataset.simulation]: the simulated highway (datasets/synthetic/README.md)");
  }
  explicit SyntheticReader(const Config& d)
      : simulation_(d.table("simulation")), frame_rate_(d.get_double("frame_rate", 10.0)) {
    check_synthetic_config(simulation_);
  }
  std::vector<Recording> read() override { return simulate_recordings(simulation_, frame_rate_); }
  std::string recorded_velocity_refusal() const override { return {}; }
  bool lane_geometry() const override { return true; }  // the simulator's own lanes

 private:
  Config simulation_;
  double frame_rate_;
};

// "ngsim": the NGSIM trajectory exports (datasets/READERS.md).
class NgsimReader : public Reader {
 public:
  static Schema schema() {
    return dataset_schema()
        .paths("files", "the trajectory CSV files or folders (required)")
        .number("lane_width", 3.6576, "> 0: metres per lane (NGSIM's 12 ft)")
        .integer("main_lanes", 5, 1, 64, "main lanes; lanes beyond them are auxiliary")
        .choice("auxiliary", {"drop", "clip"}, "drop",
                "rows on auxiliary lanes: dropped, or kept outside the lane slots")
        .text("location", "", "keep one Location (us-101, i-80; \"\": every one)")
        .numbers("segment", "[min_x, max_x]: a straight stretch in metres (default: the road)");
  }
  explicit NgsimReader(const Config& d) {
    const double frame_rate = d.get_double("frame_rate", 10.0);
    if (frame_rate != 10.0) {
      d.fail("frame_rate",
             fmt::format("NGSIM is recorded at 10 Hz and read as is; expected 10, got {}",
                         frame_rate));
    }
    o_.lane_width = d.get_double("lane_width", o_.lane_width);
    o_.main_lanes = static_cast<int>(d.get_int_at_least("main_lanes", 1, o_.main_lanes));
    o_.auxiliary = d.get_choice("auxiliary", {"drop", "clip"}, "drop");
    o_.location = d.get_string("location", o_.location);
    std::tie(o_.min_x, o_.max_x) = segment(d);
    if (!(o_.lane_width > 0))
      d.fail("lane_width", fmt::format("expected metres > 0, got {}", o_.lane_width));
    files_ = input_files(d, &fingerprint_);
  }
  std::vector<Recording> read() override { return read_ngsim(files_, o_); }
  std::string fingerprint() const override { return fingerprint_; }
  std::string recorded_velocity_refusal() const override {
    return "NGSIM's v_Vel is a scalar speed of undocumented derivation";
  }
  // Straight lanes of lane_width from the road's left edge (Local_X = 0):
  // US-101 and I-80 are straight over the recorded segment (READERS.md).
  bool lane_geometry() const override { return true; }

 private:
  NgsimOptions o_;
  std::vector<fs::path> files_;
  std::string fingerprint_;
};

// "highd": the HighD recordings, resampled causally to frame_rate.
class HighdReader : public Reader {
 public:
  static Schema schema() {
    return dataset_schema()
        .paths("files", "recording folders or NN_tracks.csv files (required)")
        .numbers("segment", "[min_x, max_x]: a stretch in metres (default: the road)");
  }
  explicit HighdReader(const Config& d) {
    o_.frame_rate = d.get_double("frame_rate", 10.0);
    std::tie(o_.min_x, o_.max_x) = segment(d);
    if (o_.frame_rate > 25.0)
      d.fail("frame_rate",
             fmt::format("HighD is recorded at 25 Hz; expected at most 25, got {}", o_.frame_rate));
    files_ = input_files(d, &fingerprint_);
  }
  std::vector<Recording> read() override { return read_highd(files_, o_); }
  std::string fingerprint() const override { return fingerprint_; }
  std::string recorded_velocity_refusal() const override {
    return "HighD's xVelocity/yVelocity come from an offline smoothing of the whole track";
  }
  bool lane_geometry() const override { return true; }  // upper/lowerLaneMarkings

 private:
  HighdOptions o_;
  std::vector<fs::path> files_;
  std::string fingerprint_;
};

// "ethucy": the ETH/UCY pedestrian files; each list (train, val, test)
// fixes the split of its files' windows (the leave-one-scene-out folds).
class EthUcyReader : public Reader {
 public:
  static Schema schema() {
    return dataset_schema()
        .paths("train", "the training split's files (required)")
        .paths("val", "the validation split's files")
        .paths("test", "the test split's files")
        .integer("frame_step", 10, 1, 1000, "frame ids per annotation step");
  }
  explicit EthUcyReader(const Config& d) {
    if (!d.has("frame_rate"))
      d.fail("frame_rate",
             "expected the annotation rate (the benchmark's files: 2.5 Hz, one step "
             "of 10 frame ids every 0.4 s)");
    o_.frame_rate = d.get_double("frame_rate");
    if (d.has("split"))
      d.fail("split",
             "the ethucy format splits by file (its train, val and test lists): leave "
             "[dataset.split] out");
    o_.frame_step = d.get_int_at_least("frame_step", 1, o_.frame_step);
    std::vector<std::string> seen;
    for (auto [key, split] : {std::pair{"train", 0}, {"val", 1}, {"test", 2}}) {
      for (const fs::path& f : input_files(d, &fingerprint_, key, split == 0)) {
        if (fs::is_directory(f))
          d.fail(key, fmt::format("'{}': expected a file, got a folder", f.string()));
        const std::string canonical = fs::weakly_canonical(f).string();
        if (std::find(seen.begin(), seen.end(), canonical) != seen.end())
          d.fail(key, fmt::format("'{}' is named twice (a file belongs to one split)", f.string()));
        seen.push_back(canonical);
        files_.push_back({f, split});
      }
    }
  }
  std::vector<Recording> read() override { return read_ethucy(files_, o_); }
  std::string fingerprint() const override { return fingerprint_; }
  std::string recorded_velocity_refusal() const override {
    return "ETH/UCY's files hold positions only";
  }
  bool has_lanes() const override { return false; }
  Layout default_layout() const override { return Layout::kNearest; }
  WindowFrame default_frame() const override { return WindowFrame::kWorld; }

 private:
  EthUcyOptions o_;
  std::vector<EthUcyFile> files_;
  std::string fingerprint_;
};

}  // namespace

void register_builtin_readers(Registries& registries) {
  add_component<NgsimReader>(registries.readers, "ngsim",
                             "NGSIM US-101 / I-80 trajectory exports (files, lane_width, "
                             "main_lanes, auxiliary, segment, location)");
  add_component<HighdReader>(registries.readers, "highd",
                             "HighD recordings, resampled causally to frame_rate (files, segment)");
  add_component<EthUcyReader>(registries.readers, "ethucy",
                              "ETH/UCY pedestrians, frame ped x y in metres (train, val, test, "
                              "frame_step); layout \"nearest\", world frame");
  add_component<SyntheticReader>(
      registries.readers, "synthetic",
      "the simulated highway of [dataset.simulation] (IDM and MOBIL drivers)");
}

}  // namespace zoo::data
