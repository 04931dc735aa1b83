// experiment.published: published figures beside the report's columns
// (eval/report/published.cpp), end to end through `zoo run` and `zoo report`
// on the tiny synthetic dataset with constant velocity only (no training).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>

#include <zoo/json.h>

#include "cli_runner.h"
#include "test_util.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using zoo::test::Result;
using zoo::test::run_zoo;
using zoo::test::slurp;

namespace {

const std::string kSource = ZOO_TEST_SOURCE_DIR;

struct PublishedFixture : zoo::test::Tiny {
  // An experiment of CV and CV-again (a second column of the same model).
  fs::path experiment(const std::string& published_file) const {
    return dir.write("exp.toml", R"([experiment]
name = "published"
dataset = "tiny-data.toml"
runs = ["cv", "cv2"]
published = ")" + published_file + R"("
[runs.cv]
model = ")" + kSource + R"(/configs/models/cv.toml"
[runs.cv2]
model = ")" + kSource + R"(/configs/models/cv.toml"
)");
  }
  Result run(const fs::path& experiment, const fs::path& out) const {
    return zoo("run " + experiment.string() + " --out " + out.string());
  }
};

const char* kGood = R"toml([published]
dataset = "the paper's data"
metric = "rmse"
protocol = "point"
horizons = [1, 2.5, 5]
[published.columns.cv]
label = "CV (paper)"
source = "A paper, Table 9"
values = [0.5, 2.0, 6.0]
[published.columns.absent]
label = "Not run here"
source = "Another paper"
values = [1, 2, 3]
)toml";

}  // namespace

TEST(Published, FiguresSitBesideTheirColumnWithTheDifference) {
  PublishedFixture f;
  f.dir.write("paper.toml", kGood);
  const fs::path out = f.dir.path / "runs";
  Result r = f.run(f.experiment("paper.toml"), out);
  ASSERT_EQ(r.code, 0) << r.err;
  zoo::JsonValue m = zoo::parse_json(slurp(out / "cv/metrics.json"), "cv");
  const double at1 = m.at("rmse", "cv").at("10", "cv").number;
  const double at5 = m.at("rmse", "cv").at("50", "cv").number;
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("| horizon | cv | CV (paper) published | Δ |\n"), std::string::npos) << md;
  EXPECT_NE(md.find(fmt::format("| 1 s | {:.3f} | 0.50 | {:+.2f} |", at1, at1 - 0.5)),
            std::string::npos)
      << md;
  EXPECT_NE(md.find(fmt::format("| 5 s | {:.3f} | 6.00 | {:+.2f} |", at5, at5 - 6.0)),
            std::string::npos)
      << md;
  // 2.5 s is no horizon of ours: the published value with an empty cell beside it.
  EXPECT_NE(md.find("| 2.5 s |  | 2.00 |  |"), std::string::npos) << md;
  EXPECT_NE(md.find("- cv: CV (paper) (A paper, Table 9)"), std::string::npos) << md;
  EXPECT_EQ(md.find("Not run here"), std::string::npos) << "a column the experiment lacks";
  const std::string csv = slurp(out / "results.csv");
  EXPECT_NE(csv.find("published_rmse,point,10,0.5,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(fmt::format("difference_rmse,point,50,{:.6g},\n", at5 - 6.0)),
            std::string::npos)
      << csv;
  const std::string tex = slurp(out / "tables.tex");
  EXPECT_NE(tex.find(" & \\multicolumn{1}{c}{zoo} & \\multicolumn{1}{c}{published} \\\\"),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find(fmt::format("5 s & {:.3f} & 6.00 \\\\", at5)), std::string::npos) << tex;

  // zoo report rebuilds them from the manifest alone, with the file gone.
  fs::remove(f.dir.path / "paper.toml");
  fs::remove(out / "report.md");
  Result again = run_zoo("report " + out.string() + " --quiet");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(zoo::test::without_wall_time(zoo::test::slurp(out / "report.md")),
            zoo::test::without_wall_time(md));
  EXPECT_EQ(slurp(out / "tables.tex"), tex);
}

TEST(Published, LateralMetricAndAColumnsOwnProtocol) {
  PublishedFixture f;
  f.dir.write("lateral.toml", R"toml([published]
dataset = "d"
metric = "rmse_lat"
protocol = "point"
horizons = [1, 5]
[published.columns.cv]
label = "CV (paper)"
source = "s"
values = [0.1, 0.9]
[published.columns.cv2]
label = "CV sampled"
source = "s"
protocol = "best-of-K"
values = [0.2, 0.8]
)toml");
  const fs::path out = f.dir.path / "runs";
  Result r = f.run(f.experiment("lateral.toml"), out);
  ASSERT_EQ(r.code, 0) << r.err;
  zoo::JsonValue m = zoo::parse_json(slurp(out / "cv/metrics.json"), "cv");
  const double lat5 = m.at("rmse_lat", "cv").at("50", "cv").number;
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("lateral RMSE (m), point prediction"), std::string::npos) << md;
  // cv2's column names its protocol; CV has no best-of-K figures, so its cell is empty.
  EXPECT_NE(md.find("| horizon | cv | CV (paper) published | Δ | cv2 (best-of-K) | CV sampled "
                    "published | Δ |"),
            std::string::npos)
      << md;
  EXPECT_NE(
      md.find(fmt::format("| 5 s | {:.3f} | 0.90 | {:+.2f} |  | 0.80 |  |", lat5, lat5 - 0.9)),
      std::string::npos)
      << md;
  const std::string csv = slurp(out / "results.csv");
  EXPECT_NE(csv.find("published_rmse_lat,point,50,0.9,\n"), std::string::npos) << csv;
  // (no best-of-K horizons of ours: the row names the published horizon)
  EXPECT_NE(csv.find("published_rmse_lat,best-of-K,5s,,0.8\n"), std::string::npos) << csv;
  EXPECT_NE(slurp(out / "tables.tex").find("\\caption{lateral RMSE (m), point prediction"),
            std::string::npos);
  // zoo report rebuilds the same from the manifest.
  fs::remove(out / "report.md");
  ASSERT_EQ(run_zoo("report " + out.string() + " --quiet").code, 0);
  EXPECT_EQ(zoo::test::without_wall_time(zoo::test::slurp(out / "report.md")),
            zoo::test::without_wall_time(md));
}

TEST(Published, BadFilesAreOneLineErrorsNamingTheKey) {
  PublishedFixture f;
  struct Case {
    std::string text, message;
  };
  const std::string head = "[published]\ndataset = \"d\"\nhorizons = [1, 2]\n";
  const std::string column = "[published.columns.cv]\nlabel = \"CV\"\nsource = \"s\"\n";
  const std::vector<Case> cases = {
      {"[other]\nx = 1\n", "published: expected a [published] table"},
      {head + "metric = \"ade\"\n" + column + "values = [1, 2]\n", "published.metric"},
      {head + "protocol = \"best\"\n" + column + "values = [1, 2]\n", "published.protocol"},
      {"[published]\ndataset = \"d\"\nhorizons = [2, 1]\n" + column + "values = [1, 2]\n",
       "published.horizons: expected increasing horizons > 0"},
      {head + column + "values = [1, 2, 3]\n",
       "published.columns.cv.values: expected 2 values (one per horizon), got 3"},
      {head + column + "values = [1, -2]\n",
       "published.columns.cv.values: expected finite values >= 0, got -2"},
      {head + column + "values = [1, \"x\"]\n", "published.columns.cv.values"},
      {head + column + "values = [1, 2]\ncolour = \"red\"\n", "published.columns.cv.colour"},
      {head + column + "values = [1, 2]\nprotocol = \"best\"\n", "published.columns.cv.protocol"},
      {head, "published.columns: expected a table per report column"},
      {"[published]\nhorizons = [1]\n" + column + "values = [1]\n", "published.dataset"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string name = fmt::format("bad{}.toml", i);
    f.dir.write(name, cases[i].text);
    Result r = f.run(f.experiment(name), f.dir.path / "out");
    EXPECT_EQ(r.code, 1) << cases[i].text;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(cases[i].message), std::string::npos) << r.err;
  }
  Result missing = f.run(f.experiment("nowhere.toml"), f.dir.path / "out");
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(missing.err_lines(), 1) << missing.err;
  EXPECT_NE(missing.err.find("nowhere.toml"), std::string::npos) << missing.err;
}

// Every shipped file of published figures reads (configs/paper/*.toml).
TEST(Published, EveryShippedFileReads) {
  PublishedFixture f;
  int files = 0;
  for (const auto& e : fs::directory_iterator(kSource + "/configs/paper")) {
    if (e.path().extension() != ".toml") continue;
    // Per-scene figures (ethucy-*) are another format: published_scenes_test.cpp.
    if (slurp(e.path()).find("[published_scenes]") != std::string::npos) continue;
    Result r =
        f.run(f.experiment(e.path().string()), f.dir.path / ("runs-" + std::to_string(files)));
    EXPECT_EQ(r.code, 0) << e.path() << ": " << r.err;
    ++files;
  }
  EXPECT_GE(files, 11);
}

// The shipped file reads, and every column it names is a model zoo has.
TEST(Published, ShippedBaselineFiguresMatchTheComparisonRuns) {
  PublishedFixture f;
  const fs::path out = f.dir.path / "runs";
  Result r = f.run(f.experiment(kSource + "/configs/paper/ngsim-baselines.toml"), out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(out / "report.md").find("| 5 s | "), std::string::npos);
  EXPECT_NE(slurp(out / "report.md").find(" | 6.68 | "), std::string::npos);
  const std::string comparison = slurp(kSource + "/configs/experiments/comparison.toml");
  for (const char* column : {"cv", "vlstm", "slstm", "cslstm", "grip"})
    EXPECT_NE(comparison.find(fmt::format("[runs.{}]", column)), std::string::npos) << column;
  EXPECT_NE(comparison.find("published = \"../paper/wu-comparison-ngsim.toml\""),
            std::string::npos);
}
