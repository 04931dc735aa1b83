#include "zoo/datasets/sources.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include <zoo/error.h>

#include "zoo/datasets/highd.h"
#include "zoo/datasets/ngsim.h"
#include "zoo/datasets/synthetic_source.h"

namespace zoo::data {
namespace fs = std::filesystem;
namespace {

// dataset.files: each entry must exist; relative entries resolve against
// the config that names them. Folders count by their files' sizes and times.
std::vector<fs::path> input_files(const Config& d, std::string* fingerprint) {
  std::vector<fs::path> files = d.get_path_list("files");
  if (files.empty()) d.fail("files", "expected at least one file or folder");
  for (const fs::path& f : files) {
    std::error_code ec;
    if (!fs::exists(f, ec)) {
      d.fail("files", fmt::format("'{}' does not exist (see the README for where the downloaded "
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

}  // namespace

RecordingSource recording_source(const Config& d, const std::string& format, double frame_rate) {
  RecordingSource source;
  if (format == "synthetic") {
    Config sim = d.table("simulation");
    check_synthetic_config(sim);
    source.build = [sim, frame_rate] { return simulate_recordings(sim, frame_rate); };
    return source;
  }
  if (format == "ngsim") {
    if (frame_rate != 10.0) {
      d.fail("frame_rate",
             fmt::format("NGSIM is recorded at 10 Hz and read as is; expected 10, got {}",
                         frame_rate));
    }
    NgsimOptions o;
    o.lane_width = d.get_double("lane_width", o.lane_width);
    o.main_lanes = static_cast<int>(d.get_int_at_least("main_lanes", 1, o.main_lanes));
    o.auxiliary = d.get_choice("auxiliary", {"drop", "clip"});  // default "drop"
    o.location = d.get_string("location", o.location);
    std::tie(o.min_x, o.max_x) = segment(d);
    if (!(o.lane_width > 0))
      d.fail("lane_width", fmt::format("expected metres > 0, got {}", o.lane_width));
    std::vector<fs::path> files = input_files(d, &source.fingerprint);
    source.build = [files, o] { return read_ngsim(files, o); };
    return source;
  }
  HighdOptions o;
  o.frame_rate = frame_rate;
  std::tie(o.min_x, o.max_x) = segment(d);
  if (frame_rate > 25.0)
    d.fail("frame_rate",
           fmt::format("HighD is recorded at 25 Hz; expected at most 25, got {}", frame_rate));
  std::vector<fs::path> files = input_files(d, &source.fingerprint);
  source.build = [files, o] { return read_highd(files, o); };
  return source;
}

}  // namespace zoo::data
