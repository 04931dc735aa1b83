// Dataset configs, the window cache and the loader.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <fstream>
#include <set>

#include <zoo/datasets/dataset.h>
#include <zoo/datasets/loader.h>
#include <zoo/datasets/window_cache.h>

#include "test_util.h"

using namespace zoo::data;
using zoo::test::error_of;

namespace {

const char* kSmall = R"(
[dataset]
name = "tiny"
format = "synthetic"
[dataset.simulation]
minutes = 1.5
lanes = 3
[dataset.windows]
)";

zoo::Config small(const std::string& extra = "") {
  return zoo::Config::parse(std::string(kSmall) + extra, "tiny.toml");
}

}  // namespace

TEST(Dataset, BuildsOnceThenLoadsFromTheCache) {
  zoo::test::TempDir cache;
  zoo::Config c = small();
  OpenedDataset first = open_dataset(c.table("dataset"), cache.path, nullptr);
  EXPECT_FALSE(first.from_cache);
  ASSERT_GT(first.set.windows.size(), 100u);
  EXPECT_NO_THROW(c.check_unused());

  OpenedDataset second = open_dataset(small().table("dataset"), cache.path, nullptr);
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(second.spec.key, first.spec.key);
  ASSERT_EQ(second.set.windows.size(), first.set.windows.size());
  for (std::size_t i = 0; i < first.set.windows.size(); i += 37) {
    EXPECT_EQ(second.set.windows[i].target, first.set.windows[i].target);
    EXPECT_EQ(second.set.windows[i].neighbours, first.set.windows[i].neighbours);
    EXPECT_EQ(second.set.windows[i].split, first.set.windows[i].split);
  }
  const Track& a = first.set.recordings[0].tracks[3];
  const Track& b = second.set.recordings[0].tracks[3];
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.lane, b.lane);

  // A changed config is another key: rebuilt, not loaded.
  OpenedDataset changed = open_dataset(small("stride = 5\n").table("dataset"), cache.path, nullptr);
  // (the default stride is 10 frames)
  EXPECT_FALSE(changed.from_cache);
  EXPECT_NE(changed.spec.key, first.spec.key);
  EXPECT_GT(changed.set.windows.size(), first.set.windows.size());
}

TEST(Dataset, DamagedOrForeignCacheIsRebuilt) {
  zoo::test::TempDir cache;
  OpenedDataset first = open_dataset(small().table("dataset"), cache.path, nullptr);
  std::filesystem::path file;
  for (const auto& e : std::filesystem::directory_iterator(cache.path))
    file = e.path();
  ASSERT_FALSE(file.empty());
  std::string why;
  EXPECT_FALSE(load_window_set(file, "another key", &why));
  EXPECT_EQ(why, "made from another dataset config or builder version");
  // Truncate the file: the next open rebuilds it (and leaves no temporary file).
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  EXPECT_FALSE(load_window_set(file, first.spec.key, &why));
  EXPECT_EQ(why, "truncated (damaged: no checksum)");
  OpenedDataset again = open_dataset(small().table("dataset"), cache.path, nullptr);
  EXPECT_FALSE(again.from_cache);
  EXPECT_EQ(again.set.windows.size(), first.set.windows.size());
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(cache.path))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  // One flipped bit anywhere: the checksum names it, the set is not used.
  std::string bytes = zoo::test::read_file(file);
  for (std::size_t at : {std::size_t{9}, bytes.size() / 2, bytes.size() - 30}) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    EXPECT_FALSE(parse_window_set(flipped, first.spec.key, &why)) << at;
    EXPECT_EQ(why, "damaged (its checksum does not match)") << at;
  }
  ASSERT_TRUE(parse_window_set(bytes, first.spec.key, &why)) << why;
  // A well-formed file whose windows index a track that is not there.
  zoo::data::WindowSet broken = *parse_window_set(bytes, first.spec.key);
  ASSERT_FALSE(broken.windows.empty());
  broken.windows.front().target = 1 << 30;
  save_window_set(file, broken, first.spec.key);
  EXPECT_FALSE(load_window_set(file, first.spec.key, &why));
  EXPECT_EQ(why, "inconsistent: a window of a track that is not there");
  std::ofstream(file) << "garbage";
  EXPECT_FALSE(load_window_set(file, first.spec.key, &why));
  EXPECT_EQ(why, "not a zoo window cache of this version");
}

TEST(Dataset, EveryKeyHasItsCheck) {
  zoo::test::TempDir cache;
  auto bad = [&](const std::string& extra) {
    return error_of([&] { open_dataset(small(extra).table("dataset"), cache.path, nullptr); });
  };
  EXPECT_EQ(bad("history = 0\n"),
            "tiny.toml: dataset.windows.history: expected an integer >= 1, got 0");
  EXPECT_EQ(bad("future = -3\n"),
            "tiny.toml: dataset.windows.future: expected an integer >= 1, got -3");
  EXPECT_EQ(bad("behind = -1.0\n"), "tiny.toml: dataset.windows.behind: expected metres >= 0");
  EXPECT_EQ(bad("ahead = -1.0\n"), "tiny.toml: dataset.windows.ahead: expected metres >= 0");
  EXPECT_EQ(bad("label_seconds = 0.0\n"),
            "tiny.toml: dataset.windows.label_seconds: expected seconds > 0");
  EXPECT_EQ(bad("[dataset.road]\npolylines = -1\n"),
            "tiny.toml: dataset.road.polylines: expected an integer >= 0, got -1");
  EXPECT_EQ(bad("[dataset.road]\npoints = 1\n"),
            "tiny.toml: dataset.road.points: expected an integer >= 2, got 1");
  EXPECT_EQ(bad("[dataset.road]\npolylines = 100000\n"),
            "tiny.toml: dataset.road.polylines: expected an integer from 0 to 256, got 100000");
  EXPECT_EQ(bad("[dataset.road]\npoints = 5000\n"),
            "tiny.toml: dataset.road.points: expected an integer from 2 to 1000, got 5000");
  EXPECT_EQ(bad("[dataset.road]\npoints = 'many'\n").rfind("tiny.toml: dataset.road.points: ", 0),
            0u);
  EXPECT_EQ(bad("[dataset.split]\nby = 'lane'\n"),
            "tiny.toml: dataset.split.by: expected 'vehicle' or 'time', got 'lane'");
  EXPECT_EQ(bad("[dataset.split]\ntest_fraction = 1.0\n"),
            "tiny.toml: dataset.split.test_fraction: expected a fraction in [0, 1), got 1");
  EXPECT_EQ(bad("[dataset.split]\nval_fraction = -0.1\n"),
            "tiny.toml: dataset.split.val_fraction: expected a fraction in [0, 1), got -0.1");
  zoo::Config no_lanes = zoo::Config::parse(
      std::string(kSmall).replace(std::string(kSmall).find("lanes = 3"), 9, "lanes = 0"),
      "tiny.toml");
  std::string lanes =
      error_of([&] { open_dataset(no_lanes.table("dataset"), cache.path, nullptr); });
  EXPECT_EQ(lanes.rfind("tiny.toml: dataset.simulation: ", 0), 0u) << lanes;
  EXPECT_NE(lanes.find("lanes"), std::string::npos) << lanes;

  auto with_format = [&](const std::string& format) {
    zoo::Config c =
        zoo::Config::parse("[dataset]\nname = 'x'\nformat = '" + format + "'\n", "f.toml");
    return error_of([&] { open_dataset(c.table("dataset"), cache.path, nullptr); });
  };
  EXPECT_EQ(with_format("synthtic"),
            "f.toml: dataset.format: unknown reader 'synthtic' (did you mean 'synthetic'? known: "
            "ethucy, highd, ngsim, synthetic)");
  zoo::Config no_name = zoo::Config::parse("[dataset]\nformat = 'synthetic'\n", "n.toml");
  EXPECT_EQ(error_of([&] { open_dataset(no_name.table("dataset"), cache.path, nullptr); }),
            "n.toml: dataset.name: missing, expected a string");
  EXPECT_EQ(bad("velocity = 'forward'\n"),
            "tiny.toml: dataset.windows.velocity: expected backward or recorded, got 'forward'");
  EXPECT_EQ(bad("velocity = 'recordd'\n"),
            "tiny.toml: dataset.windows.velocity: expected backward or recorded, got 'recordd' "
            "(did you mean 'recorded'?)");
  // The readers check that their files exist: any existing file will do here.
  const std::string files = "files = ['" ZOO_TEST_SOURCE_DIR "/tests/datasets/dataset_test.cpp']\n";
  for (const char* format : {"ngsim", "highd"}) {
    zoo::Config c = zoo::Config::parse(std::string("[dataset]\nname = 'x'\nformat = '") + format +
                                           "'\n" + files +
                                           "[dataset.windows]\n"
                                           "velocity = 'recorded'\n",
                                       "v.toml");
    const std::string e = error_of([&] { DatasetSpec::from_config(c.table("dataset")); });
    EXPECT_EQ(e.rfind(std::string("v.toml: dataset.windows.velocity: 'recorded' is not offered "
                                  "for the ") +
                          format + " format (",
                      0),
              0u)
        << e;
    EXPECT_NE(e.find("not known to be causal"), std::string::npos) << e;
    c = zoo::Config::parse(
        std::string("[dataset]\nname = 'x'\nformat = '") + format + "'\n" + files, "v.toml");
    EXPECT_EQ(DatasetSpec::from_config(c.table("dataset")).windows.velocity,
              VelocitySource::kBackward);
  }
  EXPECT_EQ(DatasetSpec::from_config(small().table("dataset")).windows.velocity,
            VelocitySource::kRecorded);  // the simulator's state
  EXPECT_EQ(
      DatasetSpec::from_config(small("velocity = 'backward'\n").table("dataset")).windows.velocity,
      VelocitySource::kBackward);
  zoo::Config typo = small("strid = 3\n");
  EXPECT_EQ(error_of([&] { open_dataset(typo.table("dataset"), cache.path, nullptr); })
                .rfind("tiny.toml: dataset.windows.strid: [dataset.windows] has no key 'strid' "
                       "(did you mean 'stride'? its keys: history, future, stride,",
                       0),
            0u);
}

TEST(Loader, BatchesCoverTheSplitShuffledBySeedAndEpoch) {
  zoo::test::TempDir cache;
  OpenedDataset d = open_dataset(small().table("dataset"), cache.path, nullptr);
  auto train = split_indices(d.set, Split::kTrain, 0, 0);
  auto test = split_indices(d.set, Split::kTest, 0, 0);
  ASSERT_FALSE(train.empty());
  ASSERT_FALSE(test.empty());
  for (std::size_t i : test)
    EXPECT_EQ(d.set.windows[i].split, Split::kTest);

  LoaderOptions o;
  o.batch_size = 16;
  o.seed = 3;
  WindowLoader loader(d.set, train, d.spec.windows, o);
  EXPECT_EQ(loader.num_batches(), (static_cast<int64_t>(train.size()) + 15) / 16);
  int64_t seen = 0;
  for (int64_t b = 0; b < loader.num_batches(); ++b) {
    zoo::Batch batch = loader.batch(b, 0);
    seen += batch.batch_size();
    EXPECT_TRUE(batch.agent_mask.select(1, 0).all().item<bool>());  // every target present
  }
  EXPECT_EQ(seen, static_cast<int64_t>(train.size()));
  zoo::Batch e0 = loader.batch(0, 0), e1 = loader.batch(0, 1), again = loader.batch(0, 0);
  EXPECT_TRUE(torch::equal(e0.history, again.history));  // same seed and epoch
  EXPECT_FALSE(torch::equal(e0.history, e1.history));    // another epoch, another order
  EXPECT_DOUBLE_EQ(e0.dt, 0.1);
  // Any epoch number orders the windows, -1 (the loader's "none yet") too.
  WindowLoader fresh(d.set, train, d.spec.windows, o);
  zoo::Batch minus = fresh.batch(0, -1);
  EXPECT_EQ(minus.batch_size(), 16);
  EXPECT_TRUE(torch::equal(minus.history, loader.batch(0, -1).history));

  auto capped = split_indices(d.set, Split::kTrain, 25, 1);
  EXPECT_EQ(capped.size(), 25u);
  EXPECT_TRUE(std::is_sorted(capped.begin(), capped.end()));
  EXPECT_NE(capped, split_indices(d.set, Split::kTrain, 25, 2));  // a seeded subset
  EXPECT_EQ(capped, split_indices(d.set, Split::kTrain, 25, 1));
}

TEST(Dataset, AReaderErrorLeavesNothingInTheCache) {
  zoo::test::TempDir dir;
  auto csv =
      dir.write("bad.csv",
                "Vehicle_ID,Frame_ID,Total_Frames,Global_Time,local_x(m),local_y(m),v_Vel(m)\n"
                "1,1,2,1000,1.0,2.0,10\n1,2,2,1100,abc,3.0,10\n");
  zoo::Config c = zoo::Config::parse(
      "[dataset]\nname = 'bad'\nformat = 'ngsim'\nfiles = ['" + csv.string() + "']\n", "bad.toml");
  const auto cache = dir.path / "cache";
  EXPECT_EQ(error_of([&] { open_dataset(c.table("dataset"), cache, nullptr); }),
            csv.string() + ":3: column 'local_x(m)': expected a number, got 'abc'");
  EXPECT_TRUE(!std::filesystem::exists(cache) || std::filesystem::is_empty(cache));
  zoo::Config missing = zoo::Config::parse(
      "[dataset]\nname = 'm'\nformat = 'ngsim'\nfiles = ['nope.csv']\n", "m.toml", dir.path);
  std::string e = error_of([&] { open_dataset(missing.table("dataset"), cache, nullptr); });
  EXPECT_EQ(
      e.rfind("m.toml: dataset.files: '" + (dir.path / "nope.csv").string() + "' does not exist",
              0),
      0u)
      << e;
  zoo::Config rate =
      zoo::Config::parse("[dataset]\nname = 'r'\nformat = 'ngsim'\nframe_rate = 25.0\nfiles = ['" +
                             csv.string() + "']\n",
                         "r.toml");
  EXPECT_EQ(
      error_of([&] { open_dataset(rate.table("dataset"), cache, nullptr); }),
      "r.toml: dataset.frame_rate: NGSIM is recorded at 10 Hz and read as is; expected 10, got 25");
  zoo::Config aux =
      zoo::Config::parse("[dataset]\nname = 'a'\nformat = 'ngsim'\nauxiliary = 'keep'\nfiles = ['" +
                             csv.string() + "']\n",
                         "a.toml");
  EXPECT_EQ(error_of([&] { open_dataset(aux.table("dataset"), cache, nullptr); }),
            "a.toml: dataset.auxiliary: expected 'drop' or 'clip', got 'keep'");
  auto ngsim_key = [&](const std::string& line) {
    zoo::Config k = zoo::Config::parse(
        "[dataset]\nname = 'k'\nformat = 'ngsim'\n" + line + "\nfiles = ['" + csv.string() + "']\n",
        "k.toml");
    return error_of([&] { open_dataset(k.table("dataset"), cache, nullptr); });
  };
  EXPECT_EQ(ngsim_key("lane_width = 0.0"),
            "k.toml: dataset.lane_width: expected metres > 0, got 0");
  EXPECT_EQ(ngsim_key("main_lanes = 0"),
            "k.toml: dataset.main_lanes: expected an integer >= 1, got 0");
  EXPECT_NE(ngsim_key("location = 'i-80'").find("location"), std::string::npos);
  zoo::Config seg = zoo::Config::parse(
      "[dataset]\nname = 's'\nformat = 'highd'\nsegment = [5.0, 1.0]\nfiles = ['" + csv.string() +
          "']\n",
      "s.toml");
  EXPECT_EQ(error_of([&] { open_dataset(seg.table("dataset"), cache, nullptr); }),
            "s.toml: dataset.segment: expected [min_x, max_x] in metres with min_x < max_x");
}
