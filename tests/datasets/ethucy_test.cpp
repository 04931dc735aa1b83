// The ETH/UCY reader (ethucy.h), its [dataset] keys, and the layout
// "nearest" with its window frames, sample sets and turn labels
// (window.h, labels.h, collate.h).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <fstream>

#include <zoo/datasets/collate.h>
#include <zoo/datasets/dataset.h>
#include <zoo/datasets/ethucy.h>
#include <zoo/datasets/labels.h>

#include "test_util.h"

using namespace zoo::data;
using zoo::test::error_of;
using zoo::test::TempDir;

namespace {

std::filesystem::path write(const TempDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir.path / name) << text;
  return dir.path / name;
}

// `peds` pedestrians walking from frame id 780 on for `frames` steps of 10:
// ped p at (p + 0.5 s, 2 p), moving +x at 1 m a step; "frame ped x y" rows
// in frame order.
std::string walkers(int peds, int frames) {
  std::string text;
  for (int f = 0; f < frames; ++f)
    for (int p = 1; p <= peds; ++p)
      text += std::to_string(780 + 10 * f) + "\t" + std::to_string(p) + ".0\t" +
              std::to_string(p + 1.0 * f) + "\t" + std::to_string(2.0 * p) + "\n";
  return text;
}

WindowOptions pedestrian_windows() {
  WindowOptions w;
  w.history = 8, w.future = 12, w.stride = 1, w.lane_polylines = 0;
  w.layout = zoo::Layout::kNearest, w.agents = 4, w.frame = zoo::WindowFrame::kWorld;
  w.maneuver = zoo::ManeuverRule::kTurn, w.label_seconds = 4.8;
  return w;
}

}  // namespace

TEST(EthUcy, ReadsTracksInFrameStepsWithTheFilesSplit) {
  TempDir dir;
  auto a = write(dir, "scene_a.txt", walkers(2, 3));
  auto b = write(dir, "scene_b.txt", "20\t7\t1.5\t-2\n0\t7\t1.0\t-1\n");  // rows in any order
  const auto r = read_ethucy({{a, 0}, {b, 2}}, {});
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].name, "scene_a");
  EXPECT_EQ(r[0].split, 0);
  EXPECT_EQ(r[1].split, 2);
  EXPECT_EQ(r[0].num_lanes, 0);
  EXPECT_DOUBLE_EQ(r[0].frame_rate, 2.5);
  ASSERT_EQ(r[0].tracks.size(), 2u);
  const Track& t = r[0].tracks[1];
  EXPECT_EQ(t.id, 2);
  EXPECT_EQ(t.frame, (std::vector<int64_t>{78, 79, 80}));  // frame id 780 = 78 steps of 10
  EXPECT_EQ(t.x, (std::vector<double>{2, 3, 4}));
  EXPECT_EQ(t.y, (std::vector<double>{4, 4, 4}));
  EXPECT_EQ(t.lane, (std::vector<int>{-1, -1, -1}));
  ASSERT_EQ(r[1].tracks.size(), 1u);
  EXPECT_EQ(r[1].tracks[0].frame, (std::vector<int64_t>{0, 2}));  // a gap stays a gap
  EXPECT_EQ(r[1].tracks[0].x, (std::vector<double>{1.0, 1.5}));
}

TEST(EthUcy, EveryBadRowIsOneLineNamingTheFileAndTheRow) {
  TempDir dir;
  auto bad = [&](const std::string& text) {
    auto f = write(dir, "bad.txt", text);
    return error_of([&] { read_ethucy({{f, 0}}, {}); });
  };
  const std::string f = (dir.path / "bad.txt").string();
  EXPECT_EQ(bad("0\t1\t2.0\n"),
            f + ":1: expected 4 fields (frame ped x y, '\\t'-separated), got 3");
  EXPECT_EQ(bad("0\t1\t2.0\tabc\n"), f + ":1: column 'y': expected a number, got 'abc'");
  EXPECT_EQ(bad("0\t1\tnan\t1\n"), f + ":1: column 'x': expected a finite number, got 'nan'");
  EXPECT_EQ(bad("0\t1\t1\t1\n10\t1\t1\t1\n0\t1\t2\t2\n"),
            f + ":3: column 'ped': pedestrian 1 appears twice in frame 0 (first at line 1)");
  EXPECT_EQ(bad("780\t1\t1\t1\n785\t2\t1\t1\n"),
            f + ":2: column 'frame': frame id 785 is off the scene's step of 10 (its first frame "
                "id is 780)");
  EXPECT_EQ(bad("-10\t1\t1\t1\n"), f + ":1: column 'frame': expected a frame id >= 0, got -10");
  EXPECT_EQ(bad("0\t-1\t1\t1\n"), f + ":1: column 'ped': expected a pedestrian id >= 0, got -1");
  EXPECT_EQ(bad("0\t1.5\t1\t1\n"), f + ":1: column 'ped': expected an integer, got '1.5'");
  EXPECT_EQ(bad("0 1 1 1\n"), f + ":1: expected 4 fields (frame ped x y, '\\t'-separated), got 1");
  EXPECT_EQ(bad(""), f + ": no rows (expected frame ped x y)");
}

TEST(EthUcy, EveryKeyHasItsCheck) {
  TempDir dir, cache;
  write(dir, "a.txt", walkers(3, 25));
  write(dir, "b.txt", walkers(3, 25));
  auto config = [&](const std::string& dataset, const std::string& windows = "") {
    return zoo::Config::parse("[dataset]\nname = 'p'\nformat = 'ethucy'\n" + dataset +
                                  "\n[dataset.windows]\nhistory = 8\nfuture = 12\nstride = 1\n" +
                                  windows,
                              (dir.path / "p.toml").string());
  };
  const std::string a = "'" + (dir.path / "a.txt").string() + "'";
  const std::string b = "'" + (dir.path / "b.txt").string() + "'";
  const std::string files = "frame_rate = 2.5\ntrain = [" + a + "]\ntest = [" + b + "]\n";
  auto bad = [&](const std::string& dataset, const std::string& windows = "") {
    return error_of(
        [&] { open_dataset(config(dataset, windows).table("dataset"), cache.path, nullptr); });
  };
  const std::string p = (dir.path / "p.toml").string() + ": dataset.";
  EXPECT_EQ(bad("train = [" + a + "]\n"),
            p + "frame_rate: expected the annotation rate (the benchmark's files: 2.5 Hz, one "
                "step of 10 frame ids every 0.4 s)");
  EXPECT_EQ(bad("frame_rate = 2.5\ntest = [" + b + "]\n").rfind(p + "train: ", 0), 0u);
  EXPECT_EQ(
      bad("frame_rate = 2.5\ntrain = [" + a + "]\nval = [" + a + "]\n").rfind(p + "val: '", 0), 0u);
  EXPECT_NE(
      bad("frame_rate = 2.5\ntrain = [" + a + "]\nval = [" + a + "]\n").find("is named twice"),
      std::string::npos);
  EXPECT_EQ(bad("frame_rate = 2.5\ntrain = ['" + (dir.path / "c.txt").string() + "']\n")
                .rfind(p + "train: '", 0),
            0u);
  EXPECT_EQ(bad(files + "frame_step = 0\n"), p + "frame_step: expected an integer >= 1, got 0");
  EXPECT_EQ(bad(files + "[dataset.split]\nseed = 3\n"),
            p + "split: the ethucy format splits by file (its train, val and test lists): leave "
                "[dataset.split] out");
  EXPECT_EQ(bad(files, "layout = 'lanes'\n"),
            p + "windows.layout: 'lanes' needs a dataset with lanes, and this format has none: "
                "use 'nearest'");
  EXPECT_EQ(bad(files, "layout = 'grid'\n"),
            p + "windows.layout: expected 'lanes' or 'nearest', got 'grid'");
  EXPECT_EQ(bad(files, "maneuver = 'lanes'\n"),
            p + "windows.maneuver: 'lanes' needs a dataset with lanes, and this format has none: "
                "use 'turn'");
  EXPECT_EQ(bad(files, "frame = 'image'\n"),
            p + "windows.frame: expected 'travel' or 'world', got 'image'");
  EXPECT_EQ(bad(files, "protocol = 'all'\n"),
            p + "windows.protocol: expected 'every-agent' or 'sgan', got 'all'");
  EXPECT_EQ(bad(files, "agents = 0\n"), p + "windows.agents: expected an integer >= 1, got 0");
  EXPECT_EQ(bad(files, "agents = 33\n"),
            p + "windows.agents: expected an integer from 1 to 32, got 33");
  EXPECT_EQ(bad(files, "radius = 0.0\n"), p + "windows.radius: expected metres > 0");
  EXPECT_EQ(bad(files, "turn_degrees = 180.0\n"),
            p + "windows.turn_degrees: expected degrees in (0, 180), got 180");
  EXPECT_EQ(bad(files, "velocity = 'recorded'\n")
                .rfind(p + "windows.velocity: 'recorded' is not offered", 0),
            0u);
  // The reader's defaults: nearest, world, turn; the spec says so.
  OpenedDataset d = open_dataset(config(files).table("dataset"), cache.path, nullptr);
  const zoo::WindowSpec w = d.spec.window();
  EXPECT_EQ(w.layout, zoo::Layout::kNearest);
  EXPECT_EQ(w.frame, zoo::WindowFrame::kWorld);
  EXPECT_EQ(w.maneuver_rule, zoo::ManeuverRule::kTurn);
  EXPECT_EQ(w.slots, 12);
  EXPECT_FALSE(w.lane_feasible);
  EXPECT_FALSE(w.road());
  EXPECT_EQ(w.describe(), "T 8, F 12 at 2.5 Hz, nearest 12 agents, world frame");
  // The lanes layout refuses more than its nine slots.
  zoo::Config highway = zoo::Config::parse(
      "[dataset]\nname = 'h'\nformat = 'synthetic'\n[dataset.windows]\nagents = 12\n", "h.toml");
  EXPECT_EQ(error_of([&] { DatasetSpec::from_config(highway.table("dataset")); }),
            "h.toml: dataset.windows.agents: the lanes layout has its 9 slots; set layout = "
            "\"nearest\" for 12 agents");
}

TEST(EthUcy, WindowsTakeTheFilesSplitAndEveryAgentWithAllFrames) {
  TempDir dir;
  auto a = write(dir, "a.txt", walkers(3, 22));  // 22 frames: t = 7 .. 9 have 12 after
  const auto r = read_ethucy({{a, 1}}, {});
  const auto w = build_windows(r[0], pedestrian_windows(), SplitOptions{});
  ASSERT_EQ(w.size(), 9u);  // 3 pedestrians x 3 frames
  for (const Window& x : w)
    EXPECT_EQ(x.split, Split::kVal);
  // Nearest first: ped 1 at t has ped 2 at 2.24 m, ped 3 at 4.47 m.
  EXPECT_EQ(w[0].neighbours[0], 1);
  EXPECT_EQ(w[0].neighbours[1], 2);
  EXPECT_EQ(w[0].neighbours[2], -1);
  WindowOptions near = pedestrian_windows();
  near.radius = 3.0;  // ped 3 is 4.47 m away
  EXPECT_EQ(build_windows(r[0], near, SplitOptions{})[0].neighbours[1], -1);
  near.agents = 2;
  EXPECT_EQ(build_windows(r[0], near, SplitOptions{})[0].neighbours[1], -1);
}

TEST(EthUcy, SganKeepsTheFramesWithAtLeastTwoTargets) {
  TempDir dir;
  // ped 1 has all 20 frames once (t = 7); ped 2 joins for frames 0 .. 19 too;
  // ped 3 only from frame 5 on: it is a target at t = 12 .. 13, alone there.
  std::string text;
  for (int f = 0; f < 26; ++f) {
    if (f < 20) text += std::to_string(10 * f) + "\t1\t" + std::to_string(f) + "\t0\n";
    if (f < 20) text += std::to_string(10 * f) + "\t2\t" + std::to_string(f) + "\t1\n";
    if (f >= 5) text += std::to_string(10 * f) + "\t3\t" + std::to_string(f) + "\t2\n";
  }
  const auto r = read_ethucy({{write(dir, "s.txt", text), 2}}, {});
  WindowOptions o = pedestrian_windows();
  EXPECT_EQ(build_windows(r[0], o, SplitOptions{}).size(), 4u);  // peds 1, 2 at t 7; 3 at 12, 13
  o.protocol = SampleSet::kSgan;
  const auto sgan = build_windows(r[0], o, SplitOptions{});
  ASSERT_EQ(sgan.size(), 2u);
  EXPECT_EQ(r[0].tracks[static_cast<std::size_t>(sgan[0].target)].id, 1);
  EXPECT_EQ(r[0].tracks[static_cast<std::size_t>(sgan[1].target)].id, 2);
}

TEST(EthUcy, WorldFrameTranslatesAndTravelFrameTurnsToTheHeading) {
  TempDir dir;
  // One pedestrian walking along +y at 1 m a step, from (5, -3).
  std::string text;
  for (int f = 0; f < 20; ++f)
    text += std::to_string(10 * f) + "\t1\t5\t" + std::to_string(-3.0 + f) + "\n";
  const auto r = read_ethucy({{write(dir, "w.txt", text), 2}}, {});
  WindowOptions o = pedestrian_windows();
  const auto w = build_windows(r[0], o, SplitOptions{});
  ASSERT_EQ(w.size(), 1u);
  const zoo::Batch world = collate(r, w, {0}, o);
  EXPECT_EQ(world.agents(), 4);
  EXPECT_FLOAT_EQ(world.history[0][0][6][0].item<float>(), 0.0f);   // x kept
  EXPECT_FLOAT_EQ(world.history[0][0][6][1].item<float>(), -1.0f);  // one step before t
  EXPECT_FLOAT_EQ(world.history[0][0][7][3].item<float>(), 2.5f);   // vy: 1 m per 0.4 s
  EXPECT_FLOAT_EQ(world.future[0][0][11][1].item<float>(), 12.0f);
  EXPECT_TRUE(world.lane_feasible.all().item<bool>());  // no lanes: every behaviour feasible
  o.frame = zoo::WindowFrame::kTravel;
  const zoo::Batch travel = collate(r, w, {0}, o);
  EXPECT_NEAR(travel.future[0][0][11][0].item<float>(), 12.0f, 1e-5);  // along the heading
  EXPECT_NEAR(travel.future[0][0][11][1].item<float>(), 0.0f, 1e-5);
  EXPECT_NEAR(travel.history[0][0][7][2].item<float>(), 2.5f, 1e-5);
  EXPECT_NEAR(travel.history[0][0][7][3].item<float>(), 0.0f, 1e-5);
  ASSERT_TRUE(travel.scene.defined());
  EXPECT_EQ(travel.scene[0].item<int64_t>(), 7);  // recording 0, frame t = 7
}

TEST(TurnLabel, EachCase) {
  // Heading +x; the future's direction decides.
  EXPECT_EQ(turn_label(1, 0, 5, 0, 20), zoo::Maneuver::kKeep);
  EXPECT_EQ(turn_label(1, 0, 5, 1, 20), zoo::Maneuver::kKeep);  // 11.3 degrees
  EXPECT_EQ(turn_label(1, 0, 5, 3, 20), zoo::Maneuver::kLeft);  // 31 degrees counter-clockwise
  EXPECT_EQ(turn_label(1, 0, 5, -3, 20), zoo::Maneuver::kRight);
  EXPECT_EQ(turn_label(1, 0, -5, 0.1, 20), zoo::Maneuver::kLeft);     // turning back, by the left
  EXPECT_EQ(turn_label(0, 1, -3, 5, 20), zoo::Maneuver::kLeft);       // rotation-invariant
  EXPECT_EQ(turn_label(1, 0, 5, 3, 40), zoo::Maneuver::kKeep);        // the threshold is a key
  EXPECT_EQ(turn_label(0.01, 0, 0, 5, 20), zoo::Maneuver::kKeep);     // no heading: standing
  EXPECT_EQ(turn_label(1, 0, 0.05, 0.05, 20), zoo::Maneuver::kKeep);  // no displacement
  // track_heading looks back past steps under kTurnMinStep, within the window.
  Track t;
  t.frame = {0, 1, 2, 3};
  t.x = {0, 0, 1, 1.01};
  t.y = {0, 0, 0, 0};
  EXPECT_EQ(track_heading(t, 3, 0), (std::pair<double, double>{1.01, 0.0}));
  EXPECT_EQ(track_heading(t, 1, 0), (std::pair<double, double>{0.0, 0.0}));
  EXPECT_EQ(track_heading(t, 3, 3), (std::pair<double, double>{0.0, 0.0}));
}
