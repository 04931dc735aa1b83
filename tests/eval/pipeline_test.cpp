// zoo data simulate, train, eval, run, report and bench end to end on a
// tiny synthetic dataset that the tests configure themselves.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

#include <zoo/json.h>

#include "cli_runner.h"
#include "test_util.h"
#include "tiny_experiment.h"
#include "xml.h"

namespace fs = std::filesystem;
using zoo::test::Result;
using zoo::test::run_zoo;
using zoo::test::slurp;

namespace {

using zoo::test::Tiny;
const std::string kSource = ZOO_TEST_SOURCE_DIR;

}  // namespace

TEST(Pipeline, RunTrainsEvaluatesReportsAndIsRepeatable) {
  Tiny t;
  const fs::path out = t.dir.path / "runs";
  Result r = t.zoo("run " + t.experiment.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f :
       {"report.md", "results.csv", "manifest.json", "cv/metrics.json", "cv/config.toml",
        "vlstm/metrics.json", "vlstm/config.toml", "vlstm/train.log", "vlstm/checkpoint/best.pt",
        "vlstm/checkpoint/last.pt"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const std::string cv = slurp(out / "cv/metrics.json"), vl = slurp(out / "vlstm/metrics.json");
  zoo::JsonValue m = zoo::parse_json(cv, "cv");
  EXPECT_EQ(m.at("model", "cv").string, "cv");
  EXPECT_EQ(m.at("protocol", "cv").string, "point");
  EXPECT_EQ(m.at("split", "cv").string, "test");
  EXPECT_GT(m.at("windows", "cv").number, 10);
  for (const char* h : {"10", "20", "30", "40", "50"}) {
    EXPECT_GT(m.at("rmse", "cv").at(h, "cv").number, 0) << h;
  }
  EXPECT_EQ(slurp(out / "results.csv").substr(0, 28), "metric,protocol,horizon,cv,v");
  EXPECT_NE(r.out.find("| 5.0 s (50) |"), std::string::npos) << r.out;
  // tables.tex: the same numbers as LaTeX, one row per horizon.
  const std::string tex = slurp(out / "tables.tex");
  EXPECT_NE(tex.find("\\begin{tabular}{lrr}\n\\toprule\nHorizon & cv & vlstm \\\\"),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find(fmt::format("5 s & {:.3f} & ", m.at("rmse", "cv").at("50", "cv").number)),
            std::string::npos)
      << tex;
  EXPECT_NE(tex.find("Lateral RMSE (m), point prediction. Dataset tiny, split test"),
            std::string::npos)
      << tex;

  // The figures: well-formed SVG, one series per run, drawn from metrics.json.
  {
    auto plot = zoo::test::parse_xml(slurp(out / "rmse-point.svg"));
    std::map<std::string, std::vector<double>> y;  // run -> pixel y per horizon
    for (const auto* g : plot->all("g")) {
      if (g->attr("class") != "series") continue;
      std::istringstream points(g->all("polyline").at(0)->attr("points"));
      for (std::string xy; points >> xy;)
        y[g->attr("data-name")].push_back(std::stod(xy.substr(xy.find(',') + 1)));
    }
    ASSERT_EQ(y.size(), 2u);
    ASSERT_EQ(y["cv"].size(), 5u);
    ASSERT_EQ(y["vlstm"].size(), 5u);
    zoo::JsonValue v = zoo::parse_json(vl, "vlstm");
    const char* horizons[] = {"10", "20", "30", "40", "50"};
    for (int i = 0; i < 5; ++i) {  // the larger RMSE is higher on the page (smaller y)
      const double c = m.at("rmse", "cv").at(horizons[i], "cv").number;
      const double l = v.at("rmse", "vlstm").at(horizons[i], "vlstm").number;
      EXPECT_EQ(c > l, y["cv"][i] < y["vlstm"][i]) << horizons[i];
      if (i > 0) {
        EXPECT_LT(y["cv"][i], y["cv"][i - 1]);  // CV's error grows with the horizon
      }
    }
    auto bars = zoo::test::parse_xml(slurp(out / "lateral-rmse.svg"));
    std::vector<std::string> titles;
    for (const auto* t : bars->all("title"))
      titles.push_back(t->text);
    ASSERT_EQ(titles.size(), 10u);
    EXPECT_NE(
        std::find(titles.begin(), titles.end(),
                  fmt::format("cv at 5 s: {:.3f}", m.at("rmse_lat", "cv").at("50", "cv").number)),
        titles.end());
    EXPECT_NE(slurp(out / "report.md").find("![rmse-point](rmse-point.svg)"), std::string::npos);
  }

  // Again: the checkpoint is reused and the metrics are the same bytes.
  Result again = t.zoo("run " + t.experiment.string() + " --out " + out.string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(slurp(out / "cv/metrics.json"), cv);
  EXPECT_EQ(slurp(out / "vlstm/metrics.json"), vl);

  // From scratch in a folder of its own, same seed: the same numbers too.
  const fs::path fresh = t.dir.path / "elsewhere" / "fresh";
  ASSERT_EQ(t.zoo("run " + t.experiment.string() + " --out " + fresh.string()).code, 0);
  EXPECT_EQ(slurp(fresh / "vlstm/metrics.json"), vl);
  EXPECT_NE(slurp(fresh / "vlstm/train.log").find("epoch 1 "), std::string::npos);
  // In a sibling of the first folder, the identical run is copied, not trained.
  const fs::path sibling = t.dir.path / "sibling";
  ASSERT_EQ(t.zoo("run " + t.experiment.string() + " --out " + sibling.string() + "/").code, 0);
  EXPECT_EQ(slurp(sibling / "vlstm/metrics.json"), vl);
  const std::string copied = slurp(sibling / "vlstm/train.log");
  EXPECT_NE(copied.find("# checkpoint copied from " + (out / "vlstm").string()), std::string::npos)
      << copied;
  EXPECT_EQ(copied.find("epoch 1 "), std::string::npos) << copied;
  // ... unless its config differs (another seed): then it trains.
  Result seeded = t.zoo("run " + t.experiment.string() + " --out " +
                        (t.dir.path / "seed1").string() + " --set experiment.seed=1");
  ASSERT_EQ(seeded.code, 0) << seeded.err;
  EXPECT_NE(slurp(t.dir.path / "seed1/vlstm/train.log").find("epoch 1 "), std::string::npos);
  // A folder holding another config's checkpoint (seed 1) copies the identical run too.
  ASSERT_EQ(
      t.zoo("run " + t.experiment.string() + " --out " + (t.dir.path / "seed1").string()).code, 0);
  EXPECT_EQ(slurp(t.dir.path / "seed1/vlstm/metrics.json"), vl);
  EXPECT_NE(slurp(t.dir.path / "seed1/vlstm/train.log").find("# checkpoint copied from"),
            std::string::npos);

  // zoo report rebuilds the report from the finished runs alone.
  const std::string report = slurp(out / "report.md");
  const std::string figure = slurp(out / "rmse-point.svg");
  fs::remove(out / "report.md");
  fs::remove(out / "rmse-point.svg");
  fs::remove(out / "results.csv");
  fs::remove(out / "tables.tex");
  Result rebuilt = t.zoo("report " + out.string());
  ASSERT_EQ(rebuilt.code, 0) << rebuilt.err;
  EXPECT_EQ(zoo::test::without_wall_time(zoo::test::slurp(out / "report.md")),
            zoo::test::without_wall_time(report));
  EXPECT_TRUE(fs::exists(out / "results.csv"));
  EXPECT_EQ(slurp(out / "tables.tex"), tex);
  EXPECT_EQ(slurp(out / "rmse-point.svg"), figure);
}

// zoo report on hand-written run folders: the intention table appears when
// a run has it, with the numbers of its metrics.json.
// A checkpoint records the window shape it was trained on (WindowSpec):
// evaluating it on a dataset of another shape is a one-line error, even
// for a model whose parameters would load (V-LSTM's do not depend on F).
TEST(Pipeline, ACheckpointRefusesADatasetOfAnotherWindowShape) {
  Tiny t;
  const fs::path out = t.dir.path / "train";
  Result trained = t.zoo("train " + t.vlstm.string() + " --data " + t.dataset.string() + " --out " +
                         out.string());
  ASSERT_EQ(trained.code, 0) << trained.err;
  std::string text = slurp(t.dataset);
  text.replace(text.find("stride = 20"), 11, "stride = 20\nfuture = 30");
  const fs::path shorter = t.dir.write("tiny-short.toml", text);
  Result r = t.zoo("eval " + t.vlstm.string() + " --data " + shorter.string() + " --checkpoint " +
                   (out / "checkpoint" / "best.pt").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("best.pt: trained on windows of T 30, F 50 at 10 Hz; this dataset's "
                       "windows are T 30, F 30 at 10 Hz"),
            std::string::npos)
      << r.err;
  // The same T, F and N in another layout is another shape too.
  text = slurp(t.dataset);
  text.replace(text.find("stride = 20"), 11, "stride = 20\nlayout = \"nearest\"\nagents = 9");
  const fs::path nearest = t.dir.write("tiny-nearest.toml", text);
  r = t.zoo("eval " + t.vlstm.string() + " --data " + nearest.string() + " --checkpoint " +
            (out / "checkpoint" / "best.pt").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("best.pt: trained on windows of T 30, F 50 at 10 Hz; this dataset's "
                       "windows are T 30, F 50 at 10 Hz, nearest 9 agents, travel frame"),
            std::string::npos)
      << r.err;
  Result same = t.zoo("eval " + t.vlstm.string() + " --data " + t.dataset.string() +
                      " --checkpoint " + (out / "checkpoint" / "best.pt").string());
  EXPECT_EQ(same.code, 0) << same.err;
}

// stage_run hands the trained run to the next through the stage key its
// model's schema declares (Schema::stage): a model without one is refused
// before anything trains.
TEST(Pipeline, StageRunNeedsAModelThatDeclaresAStage) {
  Tiny t;
  const fs::path e = t.dir.write("e.toml", R"([experiment]
name = "no-stage"
dataset = "tiny-data.toml"
runs = ["first", "second"]
[runs.first]
model = "tiny-vlstm.toml"
[runs.second]
model = "tiny-vlstm.toml"
stage_run = "first"
)");
  Result r = t.zoo("run " + e.string() + " --out " + (t.dir.path / "runs").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("run second: stage_run needs a model that declares a stage key "
                       "(zoo::Schema::stage); model 'vlstm' declares none"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(t.dir.path / "runs" / "first" / "checkpoint"));
}

TEST(Pipeline, ReportShowsIntentionAccuracyBesideTheClassShares) {
  zoo::test::TempDir dir;
  dir.write("manifest.json",
            R"({"experiment":"x","profile":"quick","seed":0,"dataset":"d","frame_rate":10,)"
            R"("runs":["cv","giraffe"]})");
  const std::string errors =
      R"("windows":6,"protocol":"point","miss_threshold":2,"rmse":{"50":7.5},)"
      R"("rmse_lat":{"50":1},"rmse_lon":{"50":7},"ade":2,"fde":7.5,"miss_rate":0.5)";
  fs::create_directories(dir.path / "cv");
  fs::create_directories(dir.path / "giraffe");
  dir.write("cv/metrics.json", R"({"model":"cv","dataset":"d","split":"test",)" + errors + "}");
  dir.write("giraffe/metrics.json",
            R"({"model":"giraffe","dataset":"d","split":"test",)"
            R"("model_notes":{"point":"the most probable mode","z":"posterior"},)" +
                errors +
                R"(,"intention":{"windows":6,"accuracy":0.6666666,)"
                R"("share":{"L":0.1666666,"K":0.5,"R":0.3333333},)"
                R"("recall":{"L":1,"K":0.6666666,"R":0.5}}})");
  Result r = run_zoo("report " + dir.path.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string md = slurp(dir.path / "report.md");
  EXPECT_NE(md.find("| accuracy |  | 0.667 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| cv | cv |  |\n| giraffe | giraffe | point: the most probable mode; z: "
                    "posterior |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| share of K |  | 0.500 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| recall of R |  | 0.500 |"), std::string::npos) << md;
  const std::string csv = slurp(dir.path / "results.csv");
  EXPECT_NE(csv.find("intention_accuracy,,,,0.666667"), std::string::npos) << csv;
  EXPECT_NE(csv.find("intention_share_L,,,,0.166667"), std::string::npos) << csv;
}

// stage_run: RHINO trains on the GIRAFFE that the same experiment trained
// first; a stage_run naming a later run is a one-line error.
TEST(Pipeline, StageRunHandsATrainedStageToTheNextRun) {
  Tiny t;
  t.write_stage_models();
  const fs::path out = t.dir.path / "runs";
  Result r = t.zoo("run " + t.write_stage_experiment().string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string config = slurp(out / "rhino/config.toml");
  EXPECT_NE(config.find((out / "giraffe/checkpoint/best.pt").string()), std::string::npos)
      << config;
  EXPECT_NE(config.find("checkpoint_hash"), std::string::npos);
  zoo::JsonValue m = zoo::parse_json(slurp(out / "rhino/metrics.json"), "rhino");
  EXPECT_EQ(m.at("best_of_k", "rhino").at("k", "rhino").number, 3);
  EXPECT_FALSE(m.has("intention"));
  EXPECT_EQ(m.at("model_notes", "rhino").at("latent", "rhino").string, "posterior");
  // Again, from the checkpoints: RHINO's samples are the same bytes (its
  // sampling is seeded before evaluation, trained in this process or not).
  const std::string first = slurp(out / "rhino/metrics.json");
  ASSERT_EQ(t.zoo("run " + t.write_stage_experiment().string() + " --out " + out.string()).code, 0);
  EXPECT_EQ(slurp(out / "rhino/metrics.json"), first);
  EXPECT_NE(r.out.find("| 5.0 s (50) |"), std::string::npos);
  // Moved elsewhere, the runs keep their training hashes: nothing retrains.
  const fs::path moved = t.dir.path / "moved" / "runs";
  fs::create_directories(moved.parent_path());
  fs::rename(out, moved);
  const std::string giraffe_log = slurp(moved / "giraffe/train.log");
  const std::string rhino_log = slurp(moved / "rhino/train.log");
  ASSERT_EQ(t.zoo("run " + t.write_stage_experiment().string() + " --out " + moved.string()).code,
            0);
  EXPECT_EQ(slurp(moved / "giraffe/train.log"), giraffe_log);
  EXPECT_EQ(slurp(moved / "rhino/train.log"), rhino_log);
  EXPECT_EQ(slurp(moved / "rhino/metrics.json"), first);
  fs::rename(moved, out);  // back, and its config.toml files pointed here again
  ASSERT_EQ(t.zoo("run " + t.write_stage_experiment().string() + " --out " + out.string()).code, 0);

  // zoo report --scene: each column's prediction for test windows 0 and 3,
  // and RHINO's hypergraph beside its matrices.
  Result scene = t.zoo("report " + out.string() + " --scene 0 --scene 3");
  ASSERT_EQ(scene.code, 0) << scene.err;
  for (const char* id : {"0", "3"}) {
    auto root = zoo::test::parse_xml(slurp(out / fmt::format("scene-{}.svg", id)));
    std::vector<std::string> points, modes;
    std::size_t sample_lines = 0;
    for (const auto* g : root->all("g")) {
      if (g->attr("class") == "point") points.push_back(g->attr("data-name"));
      if (g->attr("class") == "mode") modes.push_back(g->attr("data-name"));
      if (g->attr("class") == "samples") sample_lines += g->all("polyline").size();
    }
    EXPECT_EQ(points, (std::vector<std::string>{"giraffe", "rhino"})) << id;
    EXPECT_EQ(modes, (std::vector<std::string>{"L", "K", "R"})) << id;
    EXPECT_EQ(sample_lines, 3u) << id;  // model.samples = 3
    auto graph = zoo::test::parse_xml(slurp(out / fmt::format("hypergraph-{}-rhino.svg", id)));
    std::vector<std::size_t> cells;
    for (const auto* g : graph->all("g"))
      if (g->attr("class") == "heatmap") cells.push_back(g->all("rect").size());
    ASSERT_EQ(cells.size(), 2u);
    std::size_t nodes = 1;
    while (nodes * nodes < cells[0])
      ++nodes;
    EXPECT_EQ(nodes * nodes, cells[0]) << "affinity is square";
    EXPECT_EQ(cells[1] % nodes, 0u) << "incidence has a row per node";
    EXPECT_GE(cells[1], nodes) << "every node is in a hyperedge";
  }
  Result far = t.zoo("report " + out.string() + " --scene 99999");
  EXPECT_EQ(far.code, 1);
  EXPECT_EQ(far.err_lines(), 1) << far.err;
  EXPECT_NE(far.err.find("--scene 99999: expected a test window 0 .. "), std::string::npos)
      << far.err;

  // With seeds, each RHINO gets the GIRAFFE of its own seed.
  std::string text = slurp(t.write_stage_experiment());
  text.replace(text.find("\nruns = "), 1, "\nseeds = [0, 1]\n");
  const fs::path seeded = t.dir.write("seeded.toml", text);
  const fs::path seeded_out = t.dir.path / "seeded";
  Result s = t.zoo("run " + seeded.string() + " --out " + seeded_out.string());
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(slurp(seeded_out / "rhino-seed1/config.toml")
                .find((seeded_out / "giraffe-seed1/checkpoint/best.pt").string()),
            std::string::npos);
  EXPECT_NE(slurp(seeded_out / "rhino-seed0/config.toml")
                .find((seeded_out / "giraffe-seed0/checkpoint/best.pt").string()),
            std::string::npos);

  Result wrong = t.zoo("run " + t.write_stage_experiment(R"(["rhino", "giraffe"])").string() +
                       " --out " + (t.dir.path / "wrong").string());
  EXPECT_EQ(wrong.code, 1);
  EXPECT_EQ(wrong.err_lines(), 1) << wrong.err;
  EXPECT_NE(wrong.err.find("runs.rhino.stage_run: expected a run listed before 'rhino', got "
                           "'giraffe'"),
            std::string::npos)
      << wrong.err;
}

TEST(Pipeline, TrainThenEvalJson) {
  Tiny t;
  const fs::path out = t.dir.path / "train";
  Result train = t.zoo("train " + t.vlstm.string() + " --data " + t.dataset.string() + " --out " +
                       out.string());
  ASSERT_EQ(train.code, 0) << train.err;
  EXPECT_TRUE(fs::exists(out / "checkpoint/best.pt"));
  EXPECT_NE(slurp(out / "train.log").find("epoch 1 "), std::string::npos);
  // The run's config.toml reads back as both configs.
  Result check = t.zoo("config check " + (out / "config.toml").string());
  EXPECT_EQ(check.code, 0) << check.err;

  Result eval = t.zoo("eval " + t.vlstm.string() + " --data " + t.dataset.string() +
                      " --checkpoint " + (out / "checkpoint/best.pt").string() + " --json");
  ASSERT_EQ(eval.code, 0) << eval.err;
  zoo::JsonValue m = zoo::parse_json(eval.out, "stdout");
  EXPECT_EQ(m.at("model", "stdout").string, "vlstm");
  EXPECT_EQ(m.at("dataset", "stdout").string, "tiny");
  EXPECT_TRUE(m.at("rmse_lat", "stdout").has("50"));
  EXPECT_TRUE(m.has("ade") && m.has("fde"));

  Result no_checkpoint = t.zoo("eval " + t.vlstm.string() + " --data " + t.dataset.string());
  EXPECT_EQ(no_checkpoint.code, 2);
  EXPECT_NE(no_checkpoint.err.find("--checkpoint FILE is required"), std::string::npos);
  Result wrong = t.zoo("eval " + t.vlstm.string() + " --data " + t.dataset.string() +
                       " --checkpoint " + t.dataset.string());
  EXPECT_EQ(wrong.code, 1);
  EXPECT_EQ(wrong.err_lines(), 1) << wrong.err;
  EXPECT_EQ(t.zoo("eval " + t.vlstm.string() + " --data " + t.dataset.string() + " --split x").code,
            2);

  // Every slot predicted ([eval] target_only = false) scores the same as the
  // target alone; bf16 products score close to fp32 (this barely trained
  // model's RMSE is about 125 m).
  const std::string base = "eval " + t.vlstm.string() + " --data " + t.dataset.string() +
                           " --checkpoint " + (out / "checkpoint/best.pt").string() + " --json";
  Result every = t.zoo(base + " --set eval.target_only=false");
  ASSERT_EQ(every.code, 0) << every.err;
  auto rmse = [](const Result& r) {
    return zoo::parse_json(r.out, "stdout").at("rmse", "stdout").at("50", "stdout").number;
  };
  EXPECT_NEAR(rmse(every), rmse(eval), 1e-6);
  Result bf16 = t.zoo(base + " --precision bf16");
  ASSERT_EQ(bf16.code, 0) << bf16.err;
  EXPECT_NE(rmse(bf16), rmse(eval));                       // the products did run in bf16 ...
  EXPECT_NEAR(rmse(bf16), rmse(eval), 0.01 * rmse(eval));  // ... to within 1 % here
  for (const char* bad : {" --set eval.target_only=3", " --set 'eval.precision=\"fp16\"'"}) {
    Result r = t.zoo(base + bad);
    EXPECT_EQ(r.code, 1) << bad;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
  }
  Result flag = t.zoo(base + " --precision fp16");
  EXPECT_EQ(flag.code, 2);
  EXPECT_NE(
      flag.err.find(
          "--precision: expected \"fp32\", \"bf16\", \"bf16-recurrent\" or \"auto\", got \"fp16\""),
      std::string::npos)
      << flag.err;
}

TEST(Pipeline, BenchJsonHasTheFiguresPerBatchSize) {
  Result r = run_zoo("bench " + kSource +
                     "/configs/models/vlstm.toml --profile quick --batch 1,4 "
                     "--warmup 1 --repeats 2 --json --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  zoo::JsonValue v = zoo::parse_json(r.out, "stdout");
  ASSERT_EQ(v.at("batches", "stdout").array.size(), 2u);
  for (const zoo::JsonValue& b : v.at("batches", "stdout").array) {
    for (const char* phase : {"inference", "train_step"}) {
      const zoo::JsonValue& p = b.at(phase, "stdout");
      EXPECT_GT(p.at("ms_per_batch", "stdout").number, 0) << phase;
      EXPECT_NEAR(p.at("ms_per_window", "stdout").number * b.at("batch", "stdout").number,
                  p.at("ms_per_batch", "stdout").number, 1e-6);
      EXPECT_GT(p.at("windows_per_s", "stdout").number, 0);
    }
  }
  EXPECT_GT(v.at("peak_rss_mb", "stdout").number, 10);
  Result cv = run_zoo("bench " + kSource + "/configs/models/cv.toml --batch 2 --repeats 1 --json");
  ASSERT_EQ(cv.code, 0) << cv.err;
  EXPECT_NE(cv.out.find("\"train_step\":null"), std::string::npos) << cv.out;
  EXPECT_EQ(run_zoo("bench " + kSource + "/configs/models/cv.toml --batch 0").code, 2);
  // One batch of 2 windows of the quick V-LSTM, with `flags`.
  auto vlstm_bench = [&](const std::string& flags) {
    Result r = run_zoo("bench " + kSource +
                       "/configs/models/vlstm.toml --profile quick --batch 2 --warmup 0 "
                       "--repeats 1 --json --threads 1 " +
                       flags);
    EXPECT_EQ(r.code, 0) << r.err;
    return zoo::parse_json(r.out, "stdout");
  };
  // --profile-ops: the ops by self time with their FLOPs; bf16 products.
  zoo::JsonValue pv = vlstm_bench("--profile-ops --precision bf16");
  EXPECT_EQ(pv.at("precision", "stdout").string, "bf16");
  const zoo::JsonValue& prof = pv.at("batches", "stdout").array.at(0).at("profile", "stdout");
  for (const char* phase : {"inference", "train_step"}) {
    const zoo::JsonValue& p = prof.at(phase, "stdout");
    EXPECT_GT(p.at("mflop_per_window", "stdout").number, 0) << phase;
    bool product = false;
    for (const zoo::JsonValue& op : p.at("ops", "stdout").array) {
      const std::string name = op.at("op", "stdout").string;
      if (op.at("mflop", "stdout").number > 0) product = true;
      EXPECT_GE(op.at("calls", "stdout").number, 1) << name;
    }
    EXPECT_TRUE(product) << phase;
  }
  // Without the flags, the config's [eval] and [train] precision.
  zoo::JsonValue fromconfig = vlstm_bench("--set 'eval.precision=\"bf16\"'");
  EXPECT_EQ(fromconfig.at("precision", "stdout").string, "bf16");
  EXPECT_EQ(fromconfig.at("train_precision", "stdout").string, "fp32");
  EXPECT_EQ(run_zoo("bench " + kSource + "/configs/models/cv.toml --top 0").code, 2);
  EXPECT_EQ(run_zoo("bench " + kSource + "/configs/models/cv.toml --precision half").code, 2);
  EXPECT_EQ(run_zoo("bench " + kSource + "/configs/models/cv.toml --batch 1,x").code, 2);
}

TEST(Pipeline, SimulateWritesHighDAndNgsimLayouts) {
  zoo::test::TempDir dir;
  Result highd = run_zoo("data simulate --out " + (dir.path / "h").string() + " --minutes 0.5");
  ASSERT_EQ(highd.code, 0) << highd.err;
  for (const char* f : {"01_tracks.csv", "01_tracksMeta.csv", "01_recordingMeta.csv"}) {
    EXPECT_TRUE(fs::exists(dir.path / "h" / f)) << f;
  }
  Result ngsim = run_zoo("data simulate --out " + (dir.path / "n").string() +
                         " --minutes 0.5 --format ngsim --seed 4");
  ASSERT_EQ(ngsim.code, 0) << ngsim.err;
  EXPECT_EQ(slurp(dir.path / "n/synthetic_ngsim.csv").substr(0, 20), "Vehicle_ID,Frame_ID,");
  EXPECT_EQ(run_zoo("data simulate --out x --format csv").code, 2);
  Result lanes = run_zoo("data simulate --out " + (dir.path / "z").string() + " --lanes 0");
  EXPECT_EQ(lanes.code, 1);
  EXPECT_EQ(lanes.err_lines(), 1) << lanes.err;
  EXPECT_FALSE(fs::exists(dir.path / "z"));
}

TEST(Pipeline, BadExperimentsAreOneLineErrors) {
  Tiny t;
  auto run_with = [&](const std::string& text) {
    fs::path f = t.dir.write("bad.toml", text);
    return t.zoo("run " + f.string() + " --out " + (t.dir.path / "bad-out").string());
  };
  const std::string head = "[experiment]\nname = 'b'\ndataset = 'tiny-data.toml'\n";
  Result typo = run_with(head + "runs = ['cv']\nsede = 1\n[runs.cv]\nmodel = '" + kSource +
                         "/configs/models/cv.toml'\n");
  EXPECT_EQ(typo.code, 1);
  EXPECT_NE(typo.err.find("experiment.sede: [experiment] has no key 'sede' (did you mean 'seed'?"),
            std::string::npos)
      << typo.err;
  Result missing_table = run_with(head + "runs = ['cv', 'gone']\n[runs.cv]\nmodel = '" + kSource +
                                  "/configs/models/cv.toml'\n");
  EXPECT_EQ(missing_table.code, 1);
  EXPECT_NE(missing_table.err.find("'gone' has no [runs.gone] table"), std::string::npos)
      << missing_table.err;
  Result unlisted = run_with(head + "runs = ['cv']\n[runs.cv]\nmodel = '" + kSource +
                             "/configs/models/cv.toml'\n[runs.other]\nmodel = 'x.toml'\n");
  EXPECT_NE(unlisted.err.find("runs.other: a run not listed in experiment.runs"), std::string::npos)
      << unlisted.err;
  Result twice = run_with(head + "runs = ['cv', 'cv']\n[runs.cv]\nmodel = '" + kSource +
                          "/configs/models/cv.toml'\n");
  EXPECT_EQ(twice.code, 1);
  EXPECT_EQ(twice.err_lines(), 1) << twice.err;
  EXPECT_NE(twice.err.find("experiment.runs: 'cv' is listed twice"), std::string::npos)
      << twice.err;
  Result no_data = run_with("[experiment]\nname = 'b'\ndataset = 'none.toml'\nruns = ['cv']\n");
  EXPECT_EQ(no_data.code, 1);
  EXPECT_NE(no_data.err.find("none.toml: cannot open config file"), std::string::npos)
      << no_data.err;
  Result bad_train = run_with(head +
                              "runs = ['v']\n[runs.v]\nmodel = 'tiny-vlstm.toml'\n"
                              "[runs.v.overrides.train]\nepochs = 0\n");
  EXPECT_EQ(bad_train.code, 1);
  EXPECT_NE(bad_train.err.find("train.epochs: expected an integer >= 1, got 0"), std::string::npos)
      << bad_train.err;
  EXPECT_FALSE(fs::exists(t.dir.path / "bad-out" / "v" / "metrics.json"));
  for (const Result& r : {typo, missing_table, unlisted, no_data, bad_train}) {
    EXPECT_EQ(r.err_lines(), 1) << r.err;
  }
  Result report = t.zoo("report " + (t.dir.path / "nothing").string());
  EXPECT_EQ(report.code, 1);
  EXPECT_NE(report.err.find("manifest.json: not found"), std::string::npos) << report.err;
}
