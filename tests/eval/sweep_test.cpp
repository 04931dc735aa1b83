// Sweep expansion (eval/experiment/sweep.cpp) and a swept experiment end to end.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <zoo/json.h>

#include "cli_runner.h"
#include "sweep.h"
#include "test_util.h"

namespace fs = std::filesystem;
using zoo::test::error_of;

namespace {

zoo::cli::Sweep sweep_of(const std::string& text) {
  zoo::Config c = zoo::Config::parse(text, "exp.toml");
  return zoo::cli::read_sweep(c.table("sweep"));
}

std::vector<std::string> labels(const zoo::cli::Sweep& s) {
  std::vector<std::string> out;
  for (const auto& p : s.points)
    out.push_back(p.label);
  return out;
}

}  // namespace

TEST(Sweep, ValueLabelsAreFolderNameParts) {
  using zoo::cli::value_label;
  EXPECT_EQ(value_label("[2, 3, 5]"), "2-3-5");
  EXPECT_EQ(value_label("[2]"), "2");
  EXPECT_EQ(value_label("0.5"), "0.5");
  EXPECT_EQ(value_label("\"posterior\""), "posterior");
  EXPECT_EQ(value_label("'a b'"), "a_b");
  EXPECT_EQ(value_label("true"), "true");
}

TEST(Sweep, OneKeyGivesOneRunPerValue) {
  auto s = sweep_of(
      "[sweep]\nrun = 'rhino'\nkey = 'model.history_encoder.scales'\n"
      "values = [[2], [2, 3], [2, 3, 5]]\n");
  EXPECT_EQ(s.run, "rhino");
  EXPECT_EQ(labels(s), (std::vector<std::string>{"scales=2", "scales=2-3", "scales=2-3-5"}));
  ASSERT_EQ(s.points[1].assignments.size(), 1u);
  EXPECT_EQ(s.points[1].assignments[0].first, "model.history_encoder.scales");
  EXPECT_EQ(s.points[1].assignments[0].second, "[ 2, 3 ]");  // TOML text, as toml++ writes it
}

TEST(Sweep, TiedKeysGetTheSameValueAndLabelsCanBeGiven) {
  auto s = sweep_of(
      "[sweep]\nrun = 'rhino'\nkeys = ['model.dim', 'model.history_encoder.dim']\n"
      "values = [64, 128]\nlabels = ['small', 'paper']\n");
  EXPECT_EQ(labels(s), (std::vector<std::string>{"small", "paper"}));
  ASSERT_EQ(s.points[0].assignments.size(), 2u);
  EXPECT_EQ(s.points[0].assignments[1].first, "model.history_encoder.dim");
  EXPECT_EQ(s.points[0].assignments[1].second, "64");
  EXPECT_EQ(s.points[1].assignments[0].second, "128");
}

TEST(Sweep, GridGivesEveryCombinationLastKeyFastest) {
  auto s = sweep_of(
      "[sweep]\nrun = 'r'\n[sweep.grid]\nmodel.dim = [64, 128]\n"
      "model.samples = [5, 10, 20]\n");
  EXPECT_EQ(labels(s), (std::vector<std::string>{"dim=64+samples=5", "dim=64+samples=10",
                                                 "dim=64+samples=20", "dim=128+samples=5",
                                                 "dim=128+samples=10", "dim=128+samples=20"}));
  EXPECT_EQ(s.points[4].assignments[0].second, "128");
  EXPECT_EQ(s.points[4].assignments[1].second, "10");
  EXPECT_TRUE(sweep_of("[experiment]\nname = 'x'\n").run.empty());  // no [sweep]: no sweep
}

TEST(Sweep, BadSweepTablesAreOneLineErrors) {
  auto error = [](const std::string& text) { return error_of([&] { sweep_of(text); }); };
  EXPECT_EQ(error("[sweep]\nkey = 'model.dim'\nvalues = [1]\n"),
            "exp.toml: sweep.run: missing, expected a string");
  EXPECT_EQ(error("[sweep]\nrun = 'r'\nvalues = [1]\n"),
            "exp.toml: sweep.keys: missing, expected the config keys the sweep sets");
  EXPECT_EQ(error("[sweep]\nrun = 'r'\nkey = 'model.dim'\nvalues = 64\n"),
            "exp.toml: sweep.values: expected an array, got an integer");
  EXPECT_EQ(error("[sweep]\nrun = 'r'\nkey = 'model.dim'\nvalues = []\n"),
            "exp.toml: sweep.values: expected at least one value");
  EXPECT_EQ(error("[sweep]\nrun = 'r'\nkey = 'model.dim'\nvalues = [1, 2]\nlabels = ['a']\n"),
            "exp.toml: sweep.labels: expected 2 labels (one per value), got 1");
  EXPECT_EQ(error("[sweep]\nrun = 'r'\nkey = 'model.dim'\nvalues = [1, 1]\n"),
            "exp.toml: sweep.values: two points are labelled 'dim=1'");
  EXPECT_EQ(error("[sweep]\nrun = 'r'\nkey = 'model.dim'\nvalues = [1]\nlabels = ['a/b']\n"),
            "exp.toml: sweep.labels: expected a label usable in a folder name, got 'a/b'");
  EXPECT_EQ(error("[sweep]\nrun = 'r'\nkey = 'k'\nvalues = [1]\n[sweep.grid]\nk = [1]\n"),
            "exp.toml: sweep.grid: expected either grid or keys + values, got both");
  EXPECT_EQ(error("[sweep]\nrun = 'r'\nkeys = []\nvalues = [1]\n"),
            "exp.toml: sweep.keys: expected at least one config key");
}

// A sweep over constant velocity's `frames` on a small synthetic dataset:
// one run per value, in order, with different numbers; a sweep key that no
// component reads is an unknown key.
TEST(Sweep, SweptExperimentRunsEveryPointAndReportsThemAsColumns) {
  zoo::test::TempDir dir;
  const std::string env = "ZOO_CACHE_DIR=" + (dir.path / "cache").string();
  dir.write("data.toml",
            "[dataset]\nname = 'tiny'\nformat = 'synthetic'\n[dataset.simulation]\nminutes = 1.5\n"
            "[dataset.windows]\nstride = 20\n");
  const std::string head =
      "[experiment]\nname = 'sw'\ndataset = 'data.toml'\nruns = ['cv']\n"
      "[runs.cv]\nmodel = '" ZOO_TEST_SOURCE_DIR "/configs/models/cv.toml'\n";
  fs::path exp = dir.write("sw.toml", head +
                                          "[sweep]\nrun = 'cv'\nkey = 'model.frames'\n"
                                          "values = [1, 5]\n");
  const fs::path out = dir.path / "out";
  auto r = zoo::test::run_zoo("run " + exp.string() + " --out " + out.string() + " --quiet", env);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = zoo::test::slurp(out / "results.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "metric,protocol,horizon,cv-frames=1,cv-frames=5");
  auto rmse = [&](const char* run) {
    zoo::JsonValue m = zoo::parse_json(zoo::test::slurp(out / run / "metrics.json"), run);
    return m.at("rmse", run).at("50", run).number;
  };
  EXPECT_NE(rmse("cv-frames=1"), rmse("cv-frames=5"));
  EXPECT_NE(zoo::test::slurp(out / "cv-frames=5" / "config.toml").find("frames = 5"),
            std::string::npos);

  fs::path typo = dir.write("typo.toml", head +
                                             "[sweep]\nrun = 'cv'\nkey = 'model.frame'\n"
                                             "values = [1, 5]\n");
  auto bad =
      zoo::test::run_zoo("run " + typo.string() + " --out " + out.string() + " --quiet", env);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("model.frame: model 'cv' has no key 'frame' (did you mean 'frames'?"),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.err_lines(), 1) << bad.err;
  fs::path unlisted =
      dir.write("unlisted.toml", head +
                                     "[sweep]\nrun = 'vlstm'\nkey = 'model.frames'\n"
                                     "values = [1]\n");
  auto not_a_run =
      zoo::test::run_zoo("run " + unlisted.string() + " --out " + out.string() + " --quiet", env);
  EXPECT_NE(not_a_run.err.find("sweep.run: expected a run listed in experiment.runs, got 'vlstm'"),
            std::string::npos)
      << not_a_run.err;
}

// The sensitivity experiments that ship: each sweeps the RHINO run over
// the paper's values (quick profile: the same points).
TEST(Sweep, ShippedSensitivityExperimentsSweepThePapersValues) {
  struct Case {
    const char* file;
    std::vector<std::string> labels;
    std::size_t keys;
  };
  const std::vector<Case> cases = {
      {"sensitivity-scales", {"S=1", "S=2", "S=3", "S=4"}, 2},
      {"sensitivity-sizes", {"scales=2-3-5", "scales=2-3-7", "scales=2-5-7"}, 2},
      {"sensitivity-latent-layers", {"latent_layers=1", "latent_layers=2", "latent_layers=3"}, 1},
      {"sensitivity-dim", {"dim=64", "dim=128", "dim=256"}, 3},
      {"sensitivity-samples", {"K=5", "K=10", "K=20", "K=50"}, 2},
  };
  for (const Case& c : cases) {
    for (const char* profile : {"paper", "quick"}) {
      zoo::Config e = zoo::Config::load(std::string(ZOO_TEST_SOURCE_DIR "/configs/experiments/") +
                                        c.file + ".toml");
      e.apply_profile(profile);
      EXPECT_EQ(e.get_string("experiment.name"), c.file);
      auto s = zoo::cli::read_sweep(e.table("sweep"));
      EXPECT_EQ(s.run, "rhino") << c.file;
      EXPECT_EQ(labels(s), c.labels) << c.file;
      const std::size_t keys =
          std::string(c.file) == "sensitivity-samples" && std::string(profile) == "quick" ? 1
                                                                                          : c.keys;
      EXPECT_EQ(s.points.front().assignments.size(), keys) << c.file << " " << profile;
      EXPECT_EQ(e.get_string("runs.rhino.stage_run"), "giraffe") << c.file;
      // Its published file (the paper's table) has a column per point.
      zoo::Config published = zoo::Config::load(e.get_path("experiment.published"));
      std::vector<std::string> columns = published.table("published.columns").keys(), runs;
      for (const std::string& label : c.labels)
        runs.push_back("rhino-" + label);
      std::sort(columns.begin(), columns.end()), std::sort(runs.begin(), runs.end());
      EXPECT_EQ(columns, runs) << c.file;
    }
  }
}

// experiment.seeds: every run once per seed (a stage_run follows its own
// seed), the report shows mean ± std over them, and a second `zoo run`
// trains nothing again (finished runs are skipped, so an interrupted sweep
// resumes where it stopped).
TEST(Sweep, SeedsRepeatEveryRunAndTheReportShowsMeanAndStd) {
  zoo::test::TempDir dir;
  const std::string env = "ZOO_CACHE_DIR=" + (dir.path / "cache").string();
  dir.write("data.toml",
            "[dataset]\nname = 'tiny'\nformat = 'synthetic'\n[dataset.simulation]\nminutes = 1.5\n"
            "[dataset.windows]\nstride = 20\n");
  dir.write("v.toml", "extends = '" ZOO_TEST_SOURCE_DIR
                      "/configs/models/vlstm.toml'\n[model]\nembedding = 8\nencoder_hidden = 8\n"
                      "decoder_hidden = 8\n[train]\nepochs = 1\nmax_windows = 128\n"
                      "batch_size = 32\n[eval]\nbatch_size = 64\n");
  fs::path exp = dir.write(
      "seeds.toml",
      "[experiment]\nname = 'seeds'\ndataset = 'data.toml'\nruns = ['cv', 'v']\nseeds = [0, 1]\n"
      "[runs.cv]\nmodel = '" ZOO_TEST_SOURCE_DIR
      "/configs/models/cv.toml'\n[runs.v]\n"
      "model = 'v.toml'\n[sweep]\nrun = 'v'\nkey = 'model.encoder_hidden'\nvalues = [4, 8]\n");
  const fs::path out = dir.path / "out";
  auto run = [&] {
    return zoo::test::run_zoo("run " + exp.string() + " --out " + out.string() + " --quiet", env);
  };
  auto r = run();
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* d :
       {"cv-seed0", "cv-seed1", "v-encoder_hidden=4-seed0", "v-encoder_hidden=4-seed1",
        "v-encoder_hidden=8-seed0", "v-encoder_hidden=8-seed1"})
    EXPECT_TRUE(fs::exists(out / d / "metrics.json")) << d;
  auto rmse = [&](const std::string& run_name) {
    zoo::JsonValue m = zoo::parse_json(zoo::test::slurp(out / run_name / "metrics.json"), run_name);
    return m.at("rmse", run_name).at("50", run_name).number;
  };
  const double a = rmse("v-encoder_hidden=8-seed0"), b = rmse("v-encoder_hidden=8-seed1");
  EXPECT_NE(a, b);  // the seed changes the trained model
  const std::string csv = zoo::test::slurp(out / "results.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "metric,protocol,horizon,cv,cv std,v-encoder_hidden=4,v-encoder_hidden=4 std,"
            "v-encoder_hidden=8,v-encoder_hidden=8 std");
  const std::string report = zoo::test::slurp(out / "report.md");
  EXPECT_NE(report.find("seeds 0, 1"), std::string::npos) << report;
  const double mean = (a + b) / 2, sd = std::abs(a - b) / std::sqrt(2.0);
  EXPECT_NE(report.find(fmt::format("{:.3f} ± {:.3f}", mean, sd)), std::string::npos) << report;
  EXPECT_NE(report.find(fmt::format("{:.3f} ± 0.000", rmse("cv-seed0"))), std::string::npos);
  const std::string tex = zoo::test::slurp(out / "tables.tex");
  EXPECT_NE(tex.find("Horizon & cv & v-encoder\\_hidden=4 & v-encoder\\_hidden=8 \\\\"),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find(fmt::format("${:.3f} \\pm {:.3f}$", mean, sd)), std::string::npos) << tex;

  const std::string log = zoo::test::slurp(out / "v-encoder_hidden=4-seed1" / "train.log");
  ASSERT_EQ(run().code, 0);
  EXPECT_EQ(zoo::test::slurp(out / "v-encoder_hidden=4-seed1" / "train.log"), log);
  EXPECT_EQ(zoo::test::without_wall_time(zoo::test::slurp(out / "report.md")),
            zoo::test::without_wall_time(report));

  fs::path twice =
      dir.write("twice.toml",
                "[experiment]\nname = 's'\ndataset = 'data.toml'\n"
                "runs = ['cv']\nseeds = [0, 0]\n[runs.cv]\nmodel = '" ZOO_TEST_SOURCE_DIR
                "/configs/models/cv.toml'\n");
  auto bad =
      zoo::test::run_zoo("run " + twice.string() + " --out " + out.string() + " --quiet", env);
  EXPECT_NE(bad.err.find("experiment.seeds: seed 0 is listed twice"), std::string::npos) << bad.err;
}
