// The paired bootstrap of RMSE differences (eval/report/bootstrap.h) on
// window errors made here: identical runs, a run worse on every window, a
// difference that is chance, determinism, and bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bootstrap.h"
#include "test_util.h"

using zoo::cli::paired_bootstrap;
using zoo::cli::WindowErrorTable;
using zoo::test::error_of;

namespace {

// n windows, horizons {10, 20}, squared errors from `value(window, j)`.
template <typename F>
WindowErrorTable table(int n, F value) {
  WindowErrorTable t;
  t.horizons = {10, 20};
  for (int w = 0; w < n; ++w) {
    t.windows.push_back(100 + w);
    for (int j = 0; j < 2; ++j)
      t.squared["point"].push_back(value(w, j));
  }
  return t;
}

}  // namespace

TEST(Bootstrap, IdenticalRunsDifferByExactlyZero) {
  std::mt19937 rng(1);
  std::vector<double> e(400);
  for (double& x : e)
    x = std::uniform_real_distribution<double>(0, 4)(rng);
  auto a = table(200, [&](int w, int j) { return e[2 * w + j]; });
  for (const auto& d : paired_bootstrap(a, a, "point", {})) {
    EXPECT_EQ(d.windows, 200);
    EXPECT_EQ(d.difference, 0.0);
    EXPECT_EQ(d.low, 0.0);
    EXPECT_EQ(d.high, 0.0);
    EXPECT_FALSE(d.excludes_zero());
  }
}

TEST(Bootstrap, ARunWorseOnEveryWindowIsAClearDifference) {
  std::mt19937 rng(2);
  std::vector<double> e(600);
  for (double& x : e)
    x = std::uniform_real_distribution<double>(0.5, 2)(rng);
  auto good = table(300, [&](int w, int j) { return e[2 * w + j]; });
  auto bad = table(300, [&](int w, int j) { return 1.21 * e[2 * w + j]; });  // 10 % worse
  const auto d = paired_bootstrap(good, bad, "point", {});
  ASSERT_EQ(d.size(), 2u);
  for (const auto& x : d) {
    EXPECT_LT(x.difference, 0);  // the first is better
    EXPECT_TRUE(x.excludes_zero());
    EXPECT_LT(x.low, x.difference);
    EXPECT_GT(x.high, x.difference);
  }
  // Swapped: the negative, and the interval mirrored.
  const auto r = paired_bootstrap(bad, good, "point", {});
  EXPECT_NEAR(r[0].difference, -d[0].difference, 1e-12);
  EXPECT_NEAR(r[0].low, -d[0].high, 1e-12);
}

// Two runs whose errors are independent draws of one distribution: the
// true difference is 0, and the 95 % interval covers it in about 95 of
// 100 trials (between 85 and 100 here, a loose bound so chance cannot fail it).
TEST(Bootstrap, TheIntervalCoversAZeroDifferenceAtAbout95Percent) {
  int covered = 0;
  for (int trial = 0; trial < 100; ++trial) {
    std::mt19937 rng(1000 + trial);
    std::exponential_distribution<double> draw(1.0);
    std::vector<double> ea(300), eb(300);
    for (int i = 0; i < 300; ++i)
      ea[i] = draw(rng), eb[i] = draw(rng);
    auto a = table(150, [&](int w, int j) { return ea[2 * w + j]; });
    auto b = table(150, [&](int w, int j) { return eb[2 * w + j]; });
    zoo::cli::BootstrapOptions o;
    o.resamples = 400, o.seed = static_cast<uint64_t>(trial);
    covered += !paired_bootstrap(a, b, "point", o)[0].excludes_zero();
  }
  EXPECT_GE(covered, 85);
  EXPECT_LE(covered, 100);
}

TEST(Bootstrap, SeededAndPairedByWindowId) {
  auto a = table(50, [](int w, int j) { return 1.0 + w % 7 + j; });
  auto b = table(50, [](int w, int j) { return 1.5 + w % 5 + j; });
  zoo::cli::BootstrapOptions o;
  const auto x = paired_bootstrap(a, b, "point", o), y = paired_bootstrap(a, b, "point", o);
  EXPECT_EQ(x[1].low, y[1].low);
  o.seed = 9;
  EXPECT_NE(paired_bootstrap(a, b, "point", o)[1].low, x[1].low);
  // b's rows in another order: paired by id, the same numbers.
  WindowErrorTable shuffled = b;
  std::reverse(shuffled.windows.begin(), shuffled.windows.end());
  std::vector<double>& v = shuffled.squared["point"];
  for (std::size_t w = 0; w < 25; ++w)
    for (std::size_t j = 0; j < 2; ++j)
      std::swap(v[2 * w + j], v[2 * (49 - w) + j]);
  EXPECT_NEAR(paired_bootstrap(a, shuffled, "point", {})[0].difference, x[0].difference, 1e-12);
  // A window observed by one run only is left out at that horizon.
  WindowErrorTable gap = a;
  gap.squared["point"][0] = std::nan("");
  EXPECT_EQ(paired_bootstrap(gap, b, "point", {})[0].windows, 49);
  EXPECT_EQ(paired_bootstrap(gap, b, "point", {})[1].windows, 50);
  // Other windows, another protocol: errors.
  WindowErrorTable other = b;
  other.windows[3] = 9999;
  EXPECT_EQ(error_of([&] { paired_bootstrap(a, other, "point", {}); }),
            "paired bootstrap: window 103 is scored by one run only");
  EXPECT_EQ(
      error_of([&] { paired_bootstrap(a, table(49, [](int, int) { return 1.0; }), "point", {}); }),
      "paired bootstrap: the runs were scored on 50 and 49 windows");
  EXPECT_EQ(error_of([&] { paired_bootstrap(a, b, "best-of-K", {}); }),
            "paired bootstrap: protocol best-of-K is missing from one of the runs");
}

TEST(Bootstrap, UniformBelowCoversTheRange) {
  EXPECT_EQ(zoo::cli::uniform_below(0, 10), 0u);
  EXPECT_EQ(zoo::cli::uniform_below(~uint64_t{0}, 10), 9u);
  EXPECT_EQ(zoo::cli::uniform_below(uint64_t{1} << 63, 10), 5u);
}

TEST(Bootstrap, WindowErrorFilesReadBackAndBadOnesAreOneLineErrors) {
  zoo::test::TempDir dir;
  const auto good = dir.write("good.csv",
                              "# comment\nwindow,protocol,10,20\n7,point,1.5,\n8,point,0.25,4\n"
                              "7,best-of-K,1,2\n8,best-of-K,0,1\n");
  const WindowErrorTable t = zoo::cli::read_window_errors(good);
  EXPECT_EQ(t.windows, (std::vector<int64_t>{7, 8}));
  EXPECT_EQ(t.horizons, (std::vector<int>{10, 20}));
  EXPECT_EQ(t.squared.at("point")[0], 1.5);
  EXPECT_TRUE(std::isnan(t.squared.at("point")[1]));
  EXPECT_EQ(t.squared.at("best-of-K")[3], 1.0);
  auto bad = [&](const std::string& body) {
    return error_of([&] { zoo::cli::read_window_errors(dir.write("bad.csv", body)); });
  };
  const std::string f = (dir.path / "bad.csv").string();
  EXPECT_EQ(bad(""), f + ": no header (an empty file?)");
  EXPECT_EQ(bad("id,protocol,10\n"),
            f + ":1: expected the header window,protocol,<horizon frames>");
  EXPECT_EQ(bad("window,protocol,ten\n"), f + ":1: expected a horizon frame >= 1, got 'ten'");
  EXPECT_EQ(bad("window,protocol,10\n1,point\n"), f + ":2: expected 3 cells, got 2");
  EXPECT_EQ(bad("window,protocol,10\n-1,point,1\n"), f + ":2: expected a window id >= 0, got '-1'");
  EXPECT_EQ(bad("window,protocol,10\n1,point,-2\n"),
            f + ":2: expected an error >= 0 or an empty cell, got '-2'");
  EXPECT_EQ(bad("window,protocol,10\n1,point,2x\n"),
            f + ":2: expected an error >= 0 or an empty cell, got '2x'");
  EXPECT_EQ(bad("window,protocol,10\n1,point,1\n2,best-of-K,1\n"),
            f + ":3: protocol best-of-K: window 2 is not the point rows' window 1");
  EXPECT_EQ(bad("window,protocol,10\n1,point,1\n2,point,1\n1,best-of-K,1\n"),
            f + ": protocol best-of-K has 1 rows, point has 2");
  // This version's files end with each window's ADE and FDE.
  const WindowErrorTable d = zoo::cli::read_window_errors(dir.write(
      "ade.csv", "window,protocol,10,20,ade,fde\n7,point,1.5,,0.5,\n8,point,0.25,4,0.75,2\n"));
  EXPECT_EQ(d.horizons, (std::vector<int>{10, 20}));
  EXPECT_EQ(d.squared.at("point").size(), 4u);
  EXPECT_EQ(d.ade.at("point"), (std::vector<double>{0.5, 0.75}));
  EXPECT_TRUE(std::isnan(d.fde.at("point")[0]));
  EXPECT_EQ(d.fde.at("point")[1], 2.0);
  EXPECT_EQ(bad("window,protocol,10,ade,fde\n1,point,1,2\n"), f + ":2: expected 5 cells, got 4");
  EXPECT_EQ(error_of([&] { zoo::cli::read_window_errors(dir.path / "none.csv"); }),
            (dir.path / "none.csv").string() + ": cannot open (no window errors for this run)");
}

// The ADE / FDE difference averaged over datasets: each dataset's mean
// difference, their mean, and an interval from resampling each dataset.
TEST(Bootstrap, MeanDifferencesAverageOverDatasets) {
  auto with_ade = [](int n, auto ade) {
    WindowErrorTable t = table(n, [](int, int) { return 1.0; });
    for (int w = 0; w < n; ++w) {
      t.ade["point"].push_back(ade(w));
      t.fde["point"].push_back(2 * ade(w));
    }
    return t;
  };
  const auto a1 = with_ade(40, [](int w) { return 1.0 + 0.01 * w; });
  const auto b1 = with_ade(40, [](int w) { return 1.1 + 0.01 * w; });  // a better by 0.1
  const auto a2 = with_ade(10, [](int w) { return 0.5 + 0.1 * w; });
  const auto b2 = with_ade(10, [](int w) { return 0.8 + 0.1 * w; });  // a better by 0.3
  const zoo::cli::BootstrapOptions options{200, 3, 0.95};
  const auto d = zoo::cli::paired_bootstrap_mean({{&a1, &b1}, {&a2, &b2}}, "point", "ade", options);
  EXPECT_EQ(d.windows, 50);
  EXPECT_NEAR(d.difference, -0.2, 1e-12);  // the datasets' mean, not the windows' (-0.14)
  EXPECT_NEAR(d.low, -0.2, 1e-9);          // every resample: the same constant differences
  EXPECT_NEAR(d.high, -0.2, 1e-9);
  EXPECT_TRUE(d.excludes_zero());
  EXPECT_NEAR(zoo::cli::paired_bootstrap_mean({{&a1, &b1}}, "point", "fde", options).difference,
              -0.2, 1e-12);
  // Noise around zero: an interval that covers 0 and is not empty.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.2);
  std::vector<double> x(200), y(200);
  for (auto& v : x)
    v = 1 + noise(rng);
  for (auto& v : y)
    v = 1 + noise(rng);
  const auto ax = with_ade(200, [&](int w) { return x[static_cast<std::size_t>(w)]; });
  const auto bx = with_ade(200, [&](int w) { return y[static_cast<std::size_t>(w)]; });
  const auto chance = zoo::cli::paired_bootstrap_mean({{&ax, &bx}}, "point", "ade", options);
  EXPECT_LT(chance.low, chance.high);
  EXPECT_LE(chance.low, chance.difference);
  EXPECT_GE(chance.high, chance.difference);
  // Without the ADE column (an older file), or on other windows: one line.
  WindowErrorTable old = table(40, [](int, int) { return 1.0; });
  EXPECT_NE(error_of([&] {
              zoo::cli::paired_bootstrap_mean({{&a1, &old}}, "point", "ade", options);
            }).find("ade under point is missing"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              zoo::cli::paired_bootstrap_mean({{&a1, &a2}}, "point", "ade", options);
            }).find("scored on 40 and 10 windows"),
            std::string::npos);
}
