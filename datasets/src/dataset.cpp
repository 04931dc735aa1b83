#include "zoo/datasets/dataset.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <ostream>

#include <zoo/error.h>
#include <zoo/text.h>

#include "zoo/datasets/readers.h"

namespace zoo::data {
namespace fs = std::filesystem;
namespace {

// [dataset.windows] velocity: "backward" (from the history's positions) or
// "recorded" (the reader's own vx, vy), offered only where the reader says
// its recorded velocities are causal (Reader::recorded_velocity_refusal,
// READERS.md): the simulator's state is, HighD's (offline smoothing of the
// whole track) and NGSIM's (a scalar v_Vel of undocumented derivation) are
// not. A reader with causal velocities keeps them by default.
VelocitySource velocity_source(const Config& w, const std::string& format, const Reader& reader) {
  const std::string refusal = reader.recorded_velocity_refusal();
  const std::string v = w.get_string("velocity", refusal.empty() ? "recorded" : "backward");
  if (v == "backward") return VelocitySource::kBackward;
  if (v != "recorded") {
    std::string hint = closest_match(v, {"backward", "recorded"});
    w.fail("velocity", fmt::format("expected backward or recorded, got '{}'{}", v,
                                   hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
  }
  if (!refusal.empty()) {
    w.fail("velocity", fmt::format("'recorded' is not offered for the {} format ({}, not known "
                                   "to be causal; datasets/READERS.md): use 'backward'",
                                   format, refusal));
  }
  return VelocitySource::kRecorded;
}

// [dataset.windows] layout, agents, frame and maneuver, whose defaults are
// the reader's (Reader::default_layout, default_frame; a reader without
// lanes, Reader::has_lanes, labels maneuvers by the turn of the heading).
void layout_of(const Config& w, const Reader& reader, WindowOptions& o) {
  const bool nearest_default = reader.default_layout() == Layout::kNearest;
  o.layout = w.get_choice("layout", {"lanes", "nearest"}, nearest_default ? "nearest" : "lanes") ==
                     "nearest"
                 ? Layout::kNearest
                 : Layout::kLanes;
  const bool world_default = reader.default_frame() == WindowFrame::kWorld;
  o.frame =
      w.get_choice("frame", {"travel", "world"}, world_default ? "world" : "travel") == "world"
          ? WindowFrame::kWorld
          : WindowFrame::kTravel;
  o.maneuver =
      w.get_choice("maneuver", {"lanes", "turn"}, reader.has_lanes() ? "lanes" : "turn") == "turn"
          ? ManeuverRule::kTurn
          : ManeuverRule::kLanes;
  if (o.maneuver == ManeuverRule::kLanes && !reader.has_lanes())
    w.fail("maneuver", "'lanes' needs a dataset with lanes, and this format has none: use 'turn'");
  if (o.layout == Layout::kLanes && !reader.has_lanes())
    w.fail("layout", "'lanes' needs a dataset with lanes, and this format has none: use 'nearest'");
  const int64_t agents =
      w.get_int_at_least("agents", 1, o.layout == Layout::kLanes ? kNumSlots : 12);
  if (agents > kMaxAgents)
    w.fail("agents", fmt::format("expected at most {} agent slots, got {}", kMaxAgents, agents));
  if (o.layout == Layout::kLanes && agents != kNumSlots)
    w.fail("agents", fmt::format("the lanes layout has its {} slots; set layout = \"nearest\" "
                                 "for {} agents",
                                 kNumSlots, agents));
  o.agents = static_cast<int>(agents);
}

// Every key of the [dataset] table but the reader's and those that depend
// on the reader (velocity, layout).
DatasetSpec shape_of(const Config& d) {
  DatasetSpec s;
  s.name = d.get_string("name");
  s.format = d.get_string("format");
  s.frame_rate = d.get_double("frame_rate", 10.0);
  if (!(s.frame_rate > 0))
    d.fail("frame_rate", fmt::format("expected Hz > 0, got {}", s.frame_rate));

  Config w = d.table("windows");
  windows_schema().check(w, "[dataset.windows]");
  road_schema().check(d.table("road"), "[dataset.road]");
  split_schema().check(d.table("split"), "[dataset.split]");
  s.windows.history = static_cast<int>(w.get_int_at_least("history", 1, 30));
  s.windows.future = static_cast<int>(w.get_int_at_least("future", 1, 50));
  s.windows.stride = static_cast<int>(w.get_int_at_least("stride", 1, 10));
  s.windows.behind = w.get_double("behind", 100.0);
  s.windows.ahead = w.get_double("ahead", 150.0);
  s.windows.label_seconds = w.get_double("label_seconds", 4.0);
  if (!(s.windows.behind >= 0)) w.fail("behind", "expected metres >= 0");
  if (!(s.windows.ahead >= 0)) w.fail("ahead", "expected metres >= 0");
  if (!(s.windows.label_seconds > 0)) w.fail("label_seconds", "expected seconds > 0");
  s.windows.protocol = w.get_choice("protocol", {"every-agent", "sgan"}, "every-agent") == "sgan"
                           ? SampleSet::kSgan
                           : SampleSet::kEveryAgent;
  s.windows.radius = w.get_double("radius", 10.0);
  if (!(s.windows.radius > 0)) w.fail("radius", "expected metres > 0");
  s.windows.turn_degrees = w.get_double("turn_degrees", 20.0);
  if (!(s.windows.turn_degrees > 0 && s.windows.turn_degrees < 180))
    w.fail("turn_degrees",
           fmt::format("expected degrees in (0, 180), got {}", s.windows.turn_degrees));
  // [dataset.road]: the road context's shape (road.h); polylines = 0 turns it off.
  Config road = d.table("road");
  s.windows.lane_polylines = static_cast<int>(road.get_int_at_least("polylines", 0, 16));
  s.windows.lane_points = static_cast<int>(road.get_int_at_least("points", 2, 20));
  if (s.windows.lane_polylines > 256)
    road.fail("polylines",
              fmt::format("expected at most 256 polylines, got {}", s.windows.lane_polylines));
  if (s.windows.lane_points > 1000)
    road.fail("points", fmt::format("expected at most 1000 points, got {}", s.windows.lane_points));
  Config sp = d.table("split");
  s.split.by_time = sp.get_choice("by", {"vehicle", "time"}, "vehicle") == "time";
  s.split.test_fraction = sp.get_double("test_fraction", 0.3);
  s.split.val_fraction = sp.get_double("val_fraction", 0.1);
  s.split.seed = static_cast<uint64_t>(sp.get_int("seed", 0));
  for (auto [key, v] : {std::pair{"test_fraction", s.split.test_fraction},
                        std::pair{"val_fraction", s.split.val_fraction}}) {
    if (!(v >= 0 && v < 1)) sp.fail(key, fmt::format("expected a fraction in [0, 1), got {}", v));
  }
  return s;
}

}  // namespace

std::shared_ptr<Reader> make_reader(const Config& d, Registries* registries) {
  Registries builtin;
  if (!registries) {
    register_builtin_readers(builtin);
    registries = &builtin;
  }
  const std::string format = d.get_string("format");
  const Registry<Reader>& readers = registries->readers;
  try {
    readers.entry(format);  // "unknown reader 'x' (did you mean ...? known: ...)"
  } catch (const Error& unknown) {
    d.fail("format", unknown.what());
  }
  return readers.create(format, d, BuildContext{*registries, shape_of(d).window()});
}

DatasetSpec DatasetSpec::from_config(const Config& d) {
  return from_config(d, *make_reader(d));
}

DatasetSpec DatasetSpec::from_config(const Config& d, const Reader& reader) {
  DatasetSpec s = shape_of(d);
  s.windows.velocity = velocity_source(d.table("windows"), s.format, reader);
  layout_of(d.table("windows"), reader, s.windows);
  s.lanes = reader.has_lanes();
  if (!reader.lane_geometry()) s.windows.lane_polylines = 0;  // no road context to draw
  return s;
}

WindowSpec DatasetSpec::window() const {
  WindowSpec w;
  w.history = windows.history, w.future = windows.future, w.frame_rate = frame_rate;
  w.lane_polylines = windows.lane_polylines, w.lane_points = windows.lane_points;
  w.slots = windows.slots(), w.layout = windows.layout, w.frame = windows.frame;
  w.maneuver_rule = windows.maneuver, w.lane_feasible = lanes;
  return w;
}

fs::path default_cache_dir() {
  if (const char* dir = std::getenv("ZOO_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "zoo";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache/zoo";
  return fs::current_path() / ".zoo-cache";
}

DatasetSpec check_dataset_config(const Config& dataset, Registries* registries) {
  return DatasetSpec::from_config(dataset, *make_reader(dataset, registries));
}

OpenedDataset open_dataset(const Config& dataset, const fs::path& cache_dir, std::ostream* log,
                           Registries* registries) {
  const auto start = std::chrono::steady_clock::now();
  OpenedDataset out;
  // Every key is read (and checked) before the cache key is taken from the
  // table and the input files' names, sizes and times.
  std::shared_ptr<Reader> reader = make_reader(dataset, registries);
  out.spec = DatasetSpec::from_config(dataset, *reader);
  out.spec.key = fnv1a_hex(fmt::format("builder {}\n{}\n{}", kWindowBuilderVersion,
                                       dataset.to_toml(), reader->fingerprint()));
  const fs::path file = cache_dir / fmt::format("{}-{}.windows", out.spec.name, out.spec.key);

  std::string why;
  if (auto cached = load_window_set(file, out.spec.key, &why)) {
    out.set = std::move(*cached);
    out.from_cache = true;
  } else {
    if (log)
      *log << fmt::format("dataset {}: building windows ({}: {})\n", out.spec.name, file.string(),
                          why);
    out.set.recordings = reader->read();
    for (std::size_t i = 0; i < out.set.recordings.size(); ++i) {
      auto w = build_windows(out.set.recordings[i], out.spec.windows, out.spec.split,
                             static_cast<int32_t>(i));
      out.set.windows.insert(out.set.windows.end(), w.begin(), w.end());
    }
    // The cache only saves time: a full disk or a read-only cache folder
    // costs the next run a rebuild, not this one its windows.
    try {
      save_window_set(file, out.set, out.spec.key);
    } catch (const Error& e) {
      if (log)
        *log << fmt::format("dataset {}: windows not cached ({})\n", out.spec.name, e.what());
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (log) {
    *log << fmt::format("dataset {}: {} windows {} in {:.2f} s\n", out.spec.name,
                        out.set.windows.size(), out.from_cache ? "from cache" : "built",
                        out.seconds);
  }
  return out;
}

}  // namespace zoo::data
