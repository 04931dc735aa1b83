// Labels, feasibility, neighbour selection, windowing, split and collate on
// small hand-made recordings.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <map>
#include <set>

#include <zoo/datasets/collate.h>
#include <zoo/datasets/labels.h>
#include <zoo/datasets/stats.h>
#include <zoo/datasets/window.h>

#include "test_util.h"

using namespace zoo::data;
using zoo::Maneuver;

namespace {

// A straight track at constant speed v from x0, in `lane` (lane_at changes it
// from a frame on), frames [first, first + count).
Track track(int64_t id, int64_t first, int count, double x0, double v, int lane,
            double y_lane_width = 3.6, std::map<int64_t, int> lane_at = {}) {
  Track t;
  t.id = id;
  t.length = 4.5;
  t.width = 1.8;
  int current = lane;
  for (int i = 0; i < count; ++i) {
    int64_t f = first + i;
    if (lane_at.count(f)) current = lane_at[f];
    t.frame.push_back(f);
    t.x.push_back(x0 + v * 0.1 * i);
    t.y.push_back(-y_lane_width * (current + 0.5));
    t.vx.push_back(v);
    t.vy.push_back(0.0);
    t.lane.push_back(current);
  }
  return t;
}

Recording road(std::vector<Track> tracks, int lanes = 3) {
  Recording r;
  r.name = "hand-made";
  r.frame_rate = 10.0;
  r.num_lanes = lanes;
  r.tracks = std::move(tracks);
  return r;
}

WindowOptions small_windows() {
  WindowOptions w;
  w.history = 3;
  w.future = 4;
  w.stride = 1;
  w.label_seconds = 0.3;  // 3 frames at 10 Hz
  return w;
}

}  // namespace

TEST(Labels, ManeuverComparesTheLaneAtTWithTheLaneLater) {
  EXPECT_EQ(maneuver_label(1, 0), Maneuver::kLeft);
  EXPECT_EQ(maneuver_label(2, 0), Maneuver::kLeft);  // two lanes left is still L
  EXPECT_EQ(maneuver_label(1, 2), Maneuver::kRight);
  EXPECT_EQ(maneuver_label(1, 1), Maneuver::kKeep);
  EXPECT_EQ(maneuver_label(-1, 2), Maneuver::kKeep);  // off the main lanes
  EXPECT_EQ(maneuver_label(2, -1), Maneuver::kKeep);
}

TEST(Labels, FeasibilityExcludesLeftInTheLeftmostAndRightInTheRightmostLane) {
  EXPECT_EQ(lane_feasible(0, 3), (std::array<bool, 3>{false, true, true}));
  EXPECT_EQ(lane_feasible(1, 3), (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(lane_feasible(2, 3), (std::array<bool, 3>{true, true, false}));
  EXPECT_EQ(lane_feasible(0, 1), (std::array<bool, 3>{false, true, false}));
  EXPECT_EQ(lane_feasible(-1, 3), (std::array<bool, 3>{false, true, false}));
  EXPECT_EQ(lane_feasible(3, 3), (std::array<bool, 3>{false, true, false}));
}

TEST(Neighbours, NearestPerSlotWithinRangeAndOneLane) {
  std::vector<Track> t = {
      track(1, 0, 10, 0.0, 20, 1),     // 0: target, lane 1
      track(2, 0, 10, 40.0, 20, 1),    // 1: ahead, farther
      track(3, 0, 10, 20.0, 20, 1),    // 2: ahead, nearest -> preceding
      track(4, 0, 10, -30.0, 20, 1),   // 3: following
      track(5, 0, 10, 50.0, 20, 0),    // 4: left-preceding
      track(6, 0, 10, 1.0, 20, 0),     // 5: left-alongside (overlaps 4.5 m lengths)
      track(7, 0, 10, -200.0, 20, 0),  // 6: too far behind
      track(8, 0, 10, 160.0, 20, 2),   // 7: too far ahead
      track(9, 0, 10, -10.0, 20, 2),   // 8: right-following
      track(10, 0, 10, 5.0, 20, 3),    // 9: two lanes away
  };
  Recording r = road(t, 4);
  SceneIndex scene(r);
  auto n = select_neighbours(r, scene, 0, 5, WindowOptions{});
  EXPECT_EQ(n, (std::array<int32_t, 8>{2, 3, 4, 5, -1, -1, -1, 8}));
}

TEST(Neighbours, UsesTheDatasetsOwnIdsWhenGiven) {
  std::vector<Track> t = {track(11, 0, 5, 0.0, 20, 1), track(12, 0, 5, 30.0, 20, 1),
                          track(13, 0, 5, 300.0, 20, 0)};
  t[0].neighbours.assign(5, NeighbourIds{});
  for (auto& ids : t[0].neighbours)
    ids = {12, 0, 13, 0, 0, 0, 0, 99};  // 13 too far, 99 unknown
  Recording r = road(t);
  SceneIndex scene(r);
  EXPECT_EQ(select_neighbours(r, scene, 0, 2, WindowOptions{}),
            (std::array<int32_t, 8>{1, -1, -1, -1, -1, -1, -1, -1}));
  EXPECT_EQ(scene.track_of(13), 2);
  EXPECT_EQ(scene.track_of(99), -1);
}

TEST(Windows, NeedFullHistoryAndFutureAndFollowTheStride) {
  // 10 frames: t may be frames 2..5 (3 history, 4 future).
  Recording r = road({track(1, 0, 10, 0.0, 20, 1)});
  auto w = build_windows(r, small_windows(), SplitOptions{});
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w.front().sample, 2);
  EXPECT_EQ(w.back().sample, 5);

  WindowOptions strided = small_windows();
  strided.stride = 3;  // frames 0, 3, 6, 9 of the track: only 3 qualifies
  auto s = build_windows(r, strided, SplitOptions{});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].sample, 3);

  // A gap at frame 6 removes every window whose span covers it.
  Track gappy = track(2, 0, 10, 0.0, 20, 1);
  for (auto* v : {&gappy.x, &gappy.y, &gappy.vx, &gappy.vy})
    v->erase(v->begin() + 6);
  gappy.frame.erase(gappy.frame.begin() + 6);
  gappy.lane.erase(gappy.lane.begin() + 6);
  EXPECT_TRUE(build_windows(road({gappy}), small_windows(), SplitOptions{}).empty());
}

TEST(Windows, LabelComparesLaneAtTWithLaneAfterLabelSeconds) {
  // Moves from lane 1 to lane 0 (left) at frame 6, to lane 2 never.
  Recording r = road({track(1, 0, 12, 0.0, 20, 1, 3.6, {{6, 0}})});
  auto w = build_windows(r, small_windows(), SplitOptions{});
  std::map<int32_t, Maneuver> by_sample;
  for (const Window& x : w)
    by_sample[x.sample] = x.maneuver;
  EXPECT_EQ(by_sample.at(2), Maneuver::kKeep);  // lane at 5 is still 1
  EXPECT_EQ(by_sample.at(3), Maneuver::kLeft);  // lane at 6 is 0
  EXPECT_EQ(by_sample.at(5), Maneuver::kLeft);
  EXPECT_EQ(by_sample.at(6), Maneuver::kKeep);  // already in lane 0
}

TEST(Windows, SplitByVehicleIsSeededAndKeepsEachVehicleInOneSplit) {
  std::vector<Track> tracks;
  for (int i = 0; i < 400; ++i)
    tracks.push_back(track(i + 1, 0, 12, 10.0 * i, 20, i % 3));
  Recording r = road(tracks);
  SplitOptions split;
  split.seed = 7;
  auto w = build_windows(r, small_windows(), split);
  std::map<int32_t, std::set<Split>> per_vehicle;
  std::map<Split, int> vehicles;
  for (const Window& x : w)
    per_vehicle[x.target].insert(x.split);
  for (auto& [k, s] : per_vehicle) {
    EXPECT_EQ(s.size(), 1u);
    vehicles[*s.begin()]++;
  }
  // 30 % test, 10 % of the rest val: expect about 120 / 28 / 252 of 400.
  EXPECT_NEAR(vehicles[Split::kTest], 120, 30);
  EXPECT_NEAR(vehicles[Split::kVal], 28, 15);
  EXPECT_NEAR(vehicles[Split::kTrain], 252, 30);

  split.seed = 8;
  auto other = build_windows(r, small_windows(), split);
  int differ = 0;
  for (std::size_t i = 0; i < w.size(); ++i)
    differ += w[i].split != other[i].split;
  EXPECT_GT(differ, 0);
  auto again = build_windows(r, small_windows(), SplitOptions{false, 0.3, 0.1, 7});
  for (std::size_t i = 0; i < w.size(); ++i)
    EXPECT_EQ(w[i].split, again[i].split);
}

TEST(Windows, SplitByTimePutsTheLastPartInTest) {
  Recording r = road({track(1, 0, 200, 0.0, 20, 1)});
  SplitOptions split;
  split.by_time = true;
  auto w = build_windows(r, small_windows(), split);
  int64_t last_train = -1, first_test = 1 << 30;
  for (const Window& x : w) {
    if (x.split == Split::kTrain) last_train = std::max<int64_t>(last_train, x.sample);
    if (x.split == Split::kTest) first_test = std::min<int64_t>(first_test, x.sample);
  }
  EXPECT_LT(last_train, first_test);
  EXPECT_NEAR(first_test, 0.7 * 199, 2);
}

TEST(Windows, BadOptionsAreOneLineErrors) {
  Recording r = road({track(1, 0, 10, 0.0, 20, 1)});
  WindowOptions w = small_windows();
  w.stride = 0;
  EXPECT_EQ(zoo::test::error_of([&] { build_windows(r, w, SplitOptions{}); }),
            "window options: stride: expected >= 1 frame, got 0");
  SplitOptions s;
  s.test_fraction = 1.5;
  EXPECT_EQ(zoo::test::error_of([&] { build_windows(r, small_windows(), s); }),
            "window options: test_fraction: expected in [0, 1)");
}

TEST(Collate, TargetCentredTensorsMasksAndLabels) {
  std::vector<Track> t = {
      track(1, 0, 10, 100.0, 20, 1),                 // target
      track(2, 2, 4, 130.0, 10, 1),                  // preceding: appears at frame 2, gone after 5
      track(3, 0, 10, 101.0, 25, 0, 3.6, {{6, 1}}),  // left-alongside, moves right at frame 6
  };
  Recording r = road(t);
  auto windows = build_windows(r, small_windows(), SplitOptions{});
  // The window at t = frame 3.
  std::size_t at3 = 0;
  while (windows[at3].sample != 3)
    ++at3;
  zoo::Batch b = collate({r}, windows, {at3}, small_windows());
  EXPECT_NEAR(b.dt, 0.1, 1e-12);
  // Target: at the origin at t, 2 m per frame before and after.
  EXPECT_FLOAT_EQ(b.history[0][0][2][0].item<float>(), 0.0f);
  EXPECT_FLOAT_EQ(b.history[0][0][0][0].item<float>(), -4.0f);
  EXPECT_FLOAT_EQ(b.future[0][0][3][0].item<float>(), 8.0f);
  EXPECT_FLOAT_EQ(b.history[0][0][2][2].item<float>(), 20.0f);
  // Preceding (slot 1): frames 2..5 exist, so history frame 0 (= frame 1) is
  // masked and future frames 7.. are masked.
  EXPECT_TRUE(b.agent_mask[0][1].item<bool>());
  EXPECT_FALSE(b.history_mask[0][1][0].item<bool>());
  EXPECT_TRUE(b.history_mask[0][1][1].item<bool>());
  EXPECT_TRUE(b.future_mask[0][1][1].item<bool>());   // frame 5
  EXPECT_FALSE(b.future_mask[0][1][2].item<bool>());  // frame 6
  EXPECT_FLOAT_EQ(b.history[0][1][2][0].item<float>(), 130.0f + 1.0f - 100.0f - 6.0f);
  // Left-alongside (slot 4): y relative to the target is one lane to the left,
  // and it changes lane to the right within label_seconds.
  EXPECT_TRUE(b.agent_mask[0][4].item<bool>());
  EXPECT_NEAR(b.history[0][4][2][1].item<float>(), 3.6f, 1e-5);
  EXPECT_EQ(b.maneuver[0][4].item<int64_t>(), static_cast<int64_t>(Maneuver::kRight));
  EXPECT_EQ(b.lane_feasible[0][4][0].item<bool>(), false);  // leftmost lane
  // Empty slots stay empty.
  EXPECT_FALSE(b.agent_mask[0][2].item<bool>());
  EXPECT_FALSE(b.history_mask[0][2].any().item<bool>());
}

TEST(Collate, HistoryVelocitiesAreBackwardDifferencesOfTheHistory) {
  // x = f^2 / 10 (so forward, central and backward differences differ) and
  // a recorded vx of 99 that only VelocitySource::kRecorded reads.
  auto curved = [](Track t) {
    const double x0 = t.x[0], y0 = t.y[0];
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double f = static_cast<double>(t.frame[i]);
      t.x[i] = x0 + f * f / 10.0;
      t.y[i] = y0 + 0.05 * f;
      t.vx[i] = 99.0;
    }
    return t;
  };
  Track gappy = curved(track(2, 0, 12, 130.0, 10, 1));
  for (std::size_t i : {6u, 5u}) {  // frames 5 and 6 missing
    gappy.frame.erase(gappy.frame.begin() + i), gappy.x.erase(gappy.x.begin() + i);
    gappy.y.erase(gappy.y.begin() + i), gappy.vx.erase(gappy.vx.begin() + i);
    gappy.vy.erase(gappy.vy.begin() + i), gappy.lane.erase(gappy.lane.begin() + i);
  }
  Recording r = road({curved(track(1, 0, 12, 100.0, 20, 1)), gappy,
                      curved(track(3, 7, 5, 101.0, 25, 0))});  // left-alongside: appears at t
  WindowOptions w = small_windows();
  w.history = 5;  // t = frame 7: history frames 3..7
  w.future = 2;
  auto windows = build_windows(r, w, SplitOptions{});
  std::size_t at7 = 0;
  while (r.tracks[static_cast<std::size_t>(windows[at7].target)].id != 1 ||
         windows[at7].sample != 7)
    ++at7;
  zoo::Batch b = collate({r}, windows, {at7}, w);
  auto vx = [&](int slot, int f) { return b.history[0][slot][f][2].item<double>(); };
  // Target: the first history frame (3) takes the next difference (3 -> 4),
  // the others the backward one, f -> (f^2 - (f-1)^2) / 10 / 0.1 s.
  EXPECT_NEAR(vx(0, 0), 16.0 - 9.0, 1e-4);
  for (int f = 1; f < 5; ++f) {
    const double frame = 3.0 + f;
    EXPECT_NEAR(vx(0, f), frame * frame - (frame - 1) * (frame - 1), 1e-4) << f;
  }
  EXPECT_NEAR(b.history[0][0][4][3].item<double>(), 0.5, 1e-5);
  // Preceding, frames 5 and 6 missing: frame 7 differs to frame 4 over 0.3 s.
  EXPECT_FALSE(b.history_mask[0][1][2].item<bool>());
  EXPECT_NEAR(vx(1, 4), (49.0 - 16.0) / 3.0, 1e-4);
  // Seen once (at t): no difference to take, vx = vy = 0.
  ASSERT_TRUE(b.agent_mask[0][4].item<bool>());
  EXPECT_EQ(vx(4, 4), 0.0);
  EXPECT_EQ(b.history[0][4][4][3].item<double>(), 0.0);
  // kRecorded: the tracks' own vx.
  w.velocity = VelocitySource::kRecorded;
  zoo::Batch recorded = collate({r}, windows, {at7}, w);
  EXPECT_EQ(recorded.history[0][0][4][2].item<double>(), 99.0);
  EXPECT_EQ(recorded.history[0][4][4][2].item<double>(), 99.0);
}

TEST(Stats, CountsVehiclesWindowsLabelsNeighboursAndLaneChanges) {
  std::vector<Track> t = {track(1, 0, 12, 0.0, 20, 1, 3.6, {{6, 0}}),  // one change left
                          track(2, 0, 12, 30.0, 10, 1),                // preceding it
                          track(3, 5, 3, 500.0, 30, 2)};               // far away, short
  Recording r = road(t);
  WindowSet set;
  set.recordings = {r};
  set.windows = build_windows(r, small_windows(), SplitOptions{false, 0.0, 0.0, 1});
  DatasetStats s = dataset_stats(set);
  EXPECT_EQ(s.vehicles, 3);
  EXPECT_EQ(s.rows, 27);
  EXPECT_EQ(s.frames, 12);
  EXPECT_EQ(s.windows.at("train"), static_cast<int64_t>(set.windows.size()));
  EXPECT_EQ(s.windows.at("test"), 0);
  EXPECT_EQ(s.lane_changes_left, 1);
  EXPECT_EQ(s.lane_changes_right, 0);
  EXPECT_DOUBLE_EQ(s.speed_min, 10.0);
  EXPECT_DOUBLE_EQ(s.speed_max, 30.0);
  // Track 1 has 6 windows (samples 2..7), 3 of them L (lane 0 at frame 6
  // within 3 frames); track 2 has 6, all K. Each window's one neighbour is
  // the other of the two (track 1 changes lane: still within one lane).
  EXPECT_EQ(s.maneuvers[0], 3);
  EXPECT_EQ(s.maneuvers[1], 9);
  EXPECT_EQ(s.neighbour_histogram[1], 12);
  EXPECT_DOUBLE_EQ(s.neighbours_mean, 1.0);
}
