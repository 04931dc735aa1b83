// experiment.datasets: one experiment on several datasets, each in its own
// folder, and one report with rows dataset x horizon (report_datasets.cpp).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>

#include <zoo/json.h>

#include "cli_runner.h"
#include "test_util.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using zoo::test::kSource;
using zoo::test::Result;
using zoo::test::slurp;

namespace {

struct TwoDatasets : zoo::test::Tiny {
  TwoDatasets() {
    dir.write("tiny-b.toml", R"([dataset]
name = "tiny-b"
format = "synthetic"
[dataset.simulation]
minutes = 1.5
seed = 3
[dataset.windows]
stride = 20
)");
  }
  fs::path two_datasets(const std::string& datasets, const std::string& extra = "") const {
    return dir.write("two.toml", R"([experiment]
name = "two"
datasets = )" + datasets + "\n" + extra +
                                     R"(runs = ["cv", "vlstm"]
[runs.cv]
model = ")" + kSource + R"(/configs/models/cv.toml"
[runs.vlstm]
model = "tiny-vlstm.toml"
)");
  }
};

double rmse(const fs::path& metrics, const std::string& metric, const std::string& h) {
  zoo::JsonValue m = zoo::parse_json(slurp(metrics), metrics.string());
  return m.at(metric, "m").at(h, "m").number;
}

double scalar(const fs::path& metrics, const std::string& key) {
  return zoo::parse_json(slurp(metrics), metrics.string()).at(key, "m").number;
}

}  // namespace

TEST(ExperimentDatasets, OneReportWithRowsDatasetByHorizon) {
  TwoDatasets t;
  const fs::path out = t.dir.path / "runs" / "two";
  Result r = t.zoo("run " + t.two_datasets(R"(["tiny-data.toml", "tiny-b.toml"])").string() +
                   " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* d : {"tiny", "tiny-b"}) {
    EXPECT_TRUE(fs::exists(out / d / "report.md")) << d;
    EXPECT_TRUE(fs::exists(out / d / "rmse-point.svg")) << d;
    EXPECT_TRUE(fs::exists(out / d / "vlstm/checkpoint/best.pt")) << d;
  }
  const std::string md = slurp(out / "report.md");
  EXPECT_EQ(r.out, md);
  EXPECT_NE(md.find("| dataset | horizon | cv | vlstm |"), std::string::npos) << md;
  EXPECT_NE(md.find("- [tiny-b](tiny-b/report.md): split test, "), std::string::npos) << md;
  const std::string csv = slurp(out / "results.csv");
  const std::string tex = slurp(out / "tables.tex");
  for (const char* d : {"tiny", "tiny-b"}) {
    const double cv = rmse(out / d / "cv/metrics.json", "rmse", "50");
    const double vl = rmse(out / d / "vlstm/metrics.json", "rmse", "50");
    EXPECT_NE(md.find(fmt::format("| {} | 5.0 s (50) | {:.3f} | {:.3f} |", d, cv, vl)),
              std::string::npos)
        << d << "\n"
        << md;
    const double lat = rmse(out / d / "vlstm/metrics.json", "rmse_lat", "10");
    const double cv_lat = rmse(out / d / "cv/metrics.json", "rmse_lat", "10");
    EXPECT_NE(csv.find(fmt::format("{},rmse_lat,point,10,{:.6g},{:.6g}\n", d, cv_lat, lat)),
              std::string::npos)
        << csv;
    EXPECT_NE(tex.find(fmt::format("{} & 1 s & {:.3f} & ", d,
                                   rmse(out / d / "cv/metrics.json", "rmse", "10"))),
              std::string::npos)
        << tex;
  }
  // ADE / FDE per dataset and their average over the datasets (the
  // pedestrian literature's table).
  EXPECT_NE(md.find("## ADE / FDE (m), point prediction\n\n| dataset | cv | vlstm |"),
            std::string::npos)
      << md;
  double ade = 0, fde = 0;
  for (const char* d : {"tiny", "tiny-b"}) {
    const fs::path cv = out / d / "cv/metrics.json", vl = out / d / "vlstm/metrics.json";
    EXPECT_NE(
        md.find(fmt::format("| {} | {:.3f} / {:.3f} | {:.3f} / {:.3f} |", d, scalar(cv, "ade"),
                            scalar(cv, "fde"), scalar(vl, "ade"), scalar(vl, "fde"))),
        std::string::npos)
        << d << "\n"
        << md;
    ade += scalar(cv, "ade") / 2, fde += scalar(cv, "fde") / 2;
  }
  EXPECT_NE(md.find(fmt::format("| average | {:.3f} / {:.3f} |", ade, fde)), std::string::npos)
      << md;

  // The two datasets give different numbers (each run saw its own data).
  EXPECT_NE(slurp(out / "tiny/cv/metrics.json"), slurp(out / "tiny-b/cv/metrics.json"));

  // zoo report rebuilds all of it.
  fs::remove(out / "report.md");
  fs::remove(out / "tiny-b/report.md");
  Result again = t.zoo("report " + out.string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(zoo::test::without_wall_time(zoo::test::slurp(out / "report.md")),
            zoo::test::without_wall_time(md));
  EXPECT_TRUE(fs::exists(out / "tiny-b/report.md"));
}

// --nproc 2: each dataset's child starts its two ranks; the same report
// (CV's numbers identical; V-LSTM's trained by two ranks, within rounding).
TEST(ExperimentDatasets, EachDatasetTrainsWithTheRanksOfNproc) {
  TwoDatasets t;
  const fs::path experiment = t.two_datasets(R"(["tiny-data.toml", "tiny-b.toml"])");
  const fs::path one = t.dir.path / "one", two = t.dir.path / "two";
  Result a = t.zoo("run " + experiment.string() + " --out " + one.string());
  ASSERT_EQ(a.code, 0) << a.err;
  Result b = t.zoo("run " + experiment.string() + " --out " + two.string() + " --nproc 2");
  ASSERT_EQ(b.code, 0) << b.err;
  for (const char* d : {"tiny", "tiny-b"}) {
    EXPECT_NE(slurp(two / d / "vlstm" / "train.log").find(", 2 data-parallel ranks"),
              std::string::npos)
        << d;
    EXPECT_EQ(rmse(two / d / "cv/metrics.json", "rmse", "50"),
              rmse(one / d / "cv/metrics.json", "rmse", "50"));
    const double v1 = rmse(one / d / "vlstm/metrics.json", "rmse", "50");
    EXPECT_NEAR(rmse(two / d / "vlstm/metrics.json", "rmse", "50"), v1, 1e-3 * v1) << d;
  }
  EXPECT_TRUE(fs::exists(two / "report.md"));
}

TEST(ExperimentDatasets, BadDatasetListsAreOneLineErrors) {
  TwoDatasets t;
  const fs::path out = t.dir.path / "bad";
  struct Case {
    std::string datasets, extra, message;
  };
  for (const Case& c : std::vector<Case>{
           {R"(["tiny-data.toml"])", "dataset = \"tiny-data.toml\"\n",
            "experiment.datasets: expected either dataset or datasets, got both"},
           {"[]", "", "experiment.datasets: expected at least one dataset config"},
           {R"(["tiny-data.toml", "tiny-data.toml"])", "",
            "dataset name 'tiny' is used by another of experiment.datasets"},
           {R"(["nowhere.toml"])", "", "nowhere.toml"},
       }) {
    Result r =
        t.zoo("run " + t.two_datasets(c.datasets, c.extra).string() + " --out " + out.string());
    EXPECT_EQ(r.code, 1) << c.datasets;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  Result index = t.zoo("run " + t.experiment.string() + " --dataset-index 0");
  EXPECT_EQ(index.code, 2);
  EXPECT_NE(index.err.find("--dataset-index: the experiment has no experiment.datasets"),
            std::string::npos)
      << index.err;
  Result range =
      t.zoo("run " + t.two_datasets(R"(["tiny-data.toml"])").string() + " --dataset-index 3");
  EXPECT_EQ(range.code, 2);
  EXPECT_NE(range.err.find("--dataset-index: expected 0 .. 0, got 3"), std::string::npos)
      << range.err;
  // The shipped comparison on every dataset reads, in both profiles (two datasets).
  for (const char* profile : {"quick", "paper"}) {
    Result shipped = t.zoo("run " + kSource +
                           "/configs/experiments/comparison-datasets.toml --dataset-index 2 "
                           "--profile " +
                           profile);
    EXPECT_EQ(shipped.code, 2) << profile;
    EXPECT_NE(shipped.err.find("--dataset-index: expected 0 .. 1, got 2"), std::string::npos)
        << shipped.err;
  }
}
