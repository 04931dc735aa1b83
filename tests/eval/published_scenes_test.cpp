// Published per-scene figures (eval/report/published_scenes.h): the reader's
// bad input, one line naming the file and key, and the shipped ETH/UCY files.
#include "published_scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <zoo/error.h>

#include "cli_runner.h"
#include "test_util.h"
#include "tiny_experiment.h"

namespace fs = std::filesystem;
using zoo::test::kSource;

namespace {

const std::string kHead = R"([published_scenes]
benchmark = "two scenes"
protocol = "best-of-K"
samples = 20
datasets = ["a", "b"]
rows = ["m"]
)";
const std::string kRow = R"([published_scenes.row.m]
label = "M"
source = "A paper, Table 1"
best_of = "per-agent"
sample_set = "every-agent"
ade = [0.2, 0.4]
fde = [0.5, 0.7]
average = [0.30, 0.60]
)";

// The error of reading `text`, or "" when it reads.
std::string error_of(const std::string& text) {
  zoo::test::TempDir dir;
  const fs::path file = dir.write("scenes.toml", text);
  try {
    zoo::cli::read_published_scenes(file);
  } catch (const zoo::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("scenes.toml"), std::string::npos) << what;  // the file is named
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;           // in one line
    return what;
  }
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST(PublishedScenes, AGoodFileReadsWithItsConventions) {
  EXPECT_EQ(error_of(kHead + kRow), "");
  zoo::test::TempDir dir;
  const auto p = zoo::cli::read_published_scenes(dir.write("s.toml", kHead + kRow));
  ASSERT_EQ(p.rows.size(), 1u);
  EXPECT_EQ(p.samples, 20);
  auto at_b = zoo::cli::published_at(p, p.rows[0], "b");
  ASSERT_TRUE(at_b.has_value());
  EXPECT_DOUBLE_EQ(at_b->first, 0.4);
  EXPECT_DOUBLE_EQ(at_b->second, 0.7);
  EXPECT_FALSE(zoo::cli::published_at(p, p.rows[0], "c").has_value());
  const std::string text = zoo::cli::published_conventions(p, p.rows[0]);
  EXPECT_NE(text.find("best of 20, minimum per agent"), std::string::npos) << text;
  EXPECT_NE(text.find("source: A paper, Table 1"), std::string::npos) << text;
}

TEST(PublishedScenes, BadInputIsOneLineNamingTheKey) {
  const std::string row = kHead + kRow;
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {"[other]\nx = 1\n", "expected a [published_scenes] table"},
      {replace(row, "ade = [0.2, 0.4]", "ade = [0.2]"), "row.m.ade: expected 2 values"},
      {replace(row, "fde = [0.5, 0.7]", "fde = [0.5, -0.7]"), "expected finite values >= 0"},
      // A printed average that is not the scenes' mean: a miscopy.
      {replace(row, "average = [0.30, 0.60]", "average = [0.30, 0.66]"),
       "the FDE average 0.66 is not the mean of the scenes (0.6000)"},
      {replace(row, "average = [0.30, 0.60]", "average = [0.30]"), "expected [ADE, FDE]"},
      {replace(row, "best_of = \"per-agent\"\n", ""), "best_of"},
      {replace(row, "best_of = \"per-agent\"", "best_of = \"joint\""), "best_of"},
      {replace(row, "sample_set = \"every-agent\"", "sample_set = \"some\""), "sample_set"},
      {replace(row, "protocol = \"best-of-K\"", "protocol = \"mean\""), "protocol"},
      {replace(row, "samples = 20", "samples = 1"), "samples"},
      {replace(row, "datasets = [\"a\", \"b\"]", "datasets = [\"a\", \"a\"]"),
       "'a' is listed twice"},
      {replace(row, "rows = [\"m\"]", "rows = [\"m\", \"n\"]"), "row.n"},
      {replace(row, "rows = [\"m\"]", "rows = []"), "rows: expected at least one row"},
      {row + "[published_scenes.row.x]\nlabel = \"X\"\n", "a row not listed"},
      {replace(row, "label = \"M\"", "label = \"M\"\ncolour = \"red\""), "colour"},
  };
  for (const Case& c : cases) {
    const std::string what = error_of(c.text);
    EXPECT_NE(what.find(c.expected), std::string::npos)
        << "expected '" << c.expected << "' in: " << what;
  }
}

// An experiment that names per-scene figures needs several datasets, and
// the figures must name at least one of them.
TEST(PublishedScenes, AnExperimentRefusesThemWithoutItsDatasets) {
  zoo::test::Tiny t;
  t.dir.write("scenes.toml", kHead + kRow);
  const std::string cv = kSource + "/configs/models/cv.toml";
  t.dir.write("one.toml",
              "[experiment]\nname = \"one\"\ndataset = \"tiny-data.toml\"\n"
              "published_scenes = [\"scenes.toml\"]\nruns = [\"cv\"]\n[runs.cv]\n"
              "model = \"" +
                  cv + "\"\n");
  auto one =
      t.zoo("run " + (t.dir.path / "one.toml").string() + " --out " + (t.dir.path / "o1").string());
  EXPECT_EQ(one.code, 1);
  EXPECT_NE(one.err.find("experiment.published_scenes: expected experiment.datasets too"),
            std::string::npos)
      << one.err;
  t.dir.write("two.toml",
              "[experiment]\nname = \"two\"\ndatasets = [\"tiny-data.toml\"]\n"
              "published_scenes = [\"scenes.toml\"]\nruns = [\"cv\"]\n[runs.cv]\n"
              "model = \"" +
                  cv + "\"\n");
  auto two =
      t.zoo("run " + (t.dir.path / "two.toml").string() + " --out " + (t.dir.path / "o2").string());
  EXPECT_EQ(two.code, 1);
  EXPECT_NE(two.err.find("published_scenes.datasets: expected names of experiment.datasets "
                         "(tiny), got a, b"),
            std::string::npos)
      << two.err;
}

// The shipped files read, name the five folds of the shipped experiment
// and print averages that are their scenes' means (the reader checks).
TEST(PublishedScenes, TheShippedEthUcyFilesRead) {
  for (const char* name : {"ethucy-deterministic.toml", "ethucy-best-of-20.toml"}) {
    const auto p = zoo::cli::read_published_scenes(kSource + "/configs/paper/" + name);
    EXPECT_EQ(p.datasets, (std::vector<std::string>{"ethucy-eth", "ethucy-hotel", "ethucy-univ",
                                                    "ethucy-zara1", "ethucy-zara2"}))
        << name;
    EXPECT_GE(p.rows.size(), 4u) << name;
  }
}

// Beside a report on two datasets: a row's value per dataset it names, and
// its printed average only when it averages over the same datasets as ours.
TEST(PublishedScenes, ThePrintedAverageStandsOnlyBesideOursOverTheSameDatasets) {
  zoo::test::Tiny t;
  t.dir.write("tiny-b.toml",
              "[dataset]\nname = \"tiny-b\"\nformat = \"synthetic\"\n"
              "[dataset.simulation]\nminutes = 1.5\nseed = 3\n"
              "[dataset.windows]\nstride = 20\n");
  auto scenes = [&](const std::string& file, const std::string& datasets) {
    t.dir.write(file, "[published_scenes]\nbenchmark = \"b\"\nprotocol = \"point\"\ndatasets = " +
                          datasets + "\nrows = [\"m\"]\n[published_scenes.row.m]\nlabel = \"M " +
                          file +
                          "\"\nsource = \"s\"\nsample_set = \"unstated\"\n"
                          "ade = [0.25, 0.75]\nfde = [1.0, 2.0]\naverage = [0.5, 1.5]\n");
  };
  scenes("same.toml", "[\"tiny\", \"tiny-b\"]");
  scenes("other.toml", "[\"tiny\", \"elsewhere\"]");
  t.dir.write("two.toml",
              "[experiment]\nname = \"two\"\ndatasets = [\"tiny-data.toml\", "
              "\"tiny-b.toml\"]\npublished_scenes = [\"same.toml\", \"other.toml\"]\n"
              "runs = [\"cv\"]\n[runs.cv]\nmodel = \"" +
                  kSource + "/configs/models/cv.toml\"\n");
  const fs::path out = t.dir.path / "runs";
  auto r = t.zoo("run " + (t.dir.path / "two.toml").string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string md = zoo::test::slurp(out / "report.md");
  EXPECT_NE(md.find("| dataset | cv | M same.toml (published) | M other.toml (published) |"),
            std::string::npos)
      << md;
  const auto row = [&](const std::string& name) {
    const auto at = md.find("| " + name + " |");
    return at == std::string::npos ? std::string() : md.substr(at, md.find('\n', at) - at);
  };
  EXPECT_NE(row("tiny").find("| 0.25 / 1.00 | 0.25 / 1.00 |"), std::string::npos) << row("tiny");
  EXPECT_NE(row("tiny-b").find("| 0.75 / 2.00 | |"), std::string::npos) << row("tiny-b");
  EXPECT_NE(row("average").find("| 0.50 / 1.50 | |"), std::string::npos) << row("average");
  EXPECT_NE(md.find("- M same.toml: deterministic (one prediction); sample set: not stated"),
            std::string::npos);
}
