// Early stopping, learning curves, window errors and the intervals table end
// to end: a tiny experiment (CV and a V-LSTM) with experiment.intervals.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <zoo/json.h>

#include "bootstrap.h"
#include "tiny_experiment.h"
#include "xml.h"

namespace fs = std::filesystem;
using zoo::test::slurp;

namespace {

// The Tiny experiment with a V-LSTM that early-stops (no epoch can beat
// the first by min_delta) and an intervals table.
struct Compared : zoo::test::Tiny {
  fs::path file;
  Compared() {
    dir.write("tiny-vlstm-es.toml",
              "extends = 'tiny-vlstm.toml'\n[train]\nepochs = 4\n"
              "patience = 1\nmin_delta = 1e9\n");
    file = dir.write("compared.toml", R"([experiment]
name = "compared"
dataset = "tiny-data.toml"
runs = ["cv", "vlstm"]
[experiment.intervals]
baselines = ["cv"]
resamples = 200
[experiment.intervals.against]
vlstm = ["cv"]
[runs.cv]
model = ")" + zoo::test::kSource + R"(/configs/models/cv.toml"
[runs.vlstm]
model = "tiny-vlstm-es.toml"
)");
  }
};

double at(const zoo::JsonValue& v, std::initializer_list<std::string> keys) {
  const zoo::JsonValue* x = &v;
  for (const std::string& k : keys)
    x = &x->at(k, "metrics.json");
  return x->as_number("metrics.json");
}

}  // namespace

TEST(Intervals, EarlyStoppingCurvesWindowErrorsAndPairedDifferences) {
  Compared t;
  const fs::path out = t.dir.path / "runs";
  zoo::test::Result r = t.zoo("run " + t.file.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;

  // Early stopping: epoch 1 is the best, epoch 2 has no improvement, stop.
  const zoo::JsonValue vl = zoo::parse_json(slurp(out / "vlstm/metrics.json"), "vlstm");
  const zoo::JsonValue& training = vl.at("training", "vlstm");
  EXPECT_EQ(at(vl, {"training", "epochs"}), 2);
  EXPECT_EQ(at(vl, {"training", "max_epochs"}), 4);
  EXPECT_EQ(at(vl, {"training", "best_epoch"}), 1);
  EXPECT_TRUE(training.at("stopped_early", "vlstm").boolean);
  ASSERT_EQ(training.at("curve", "vlstm").array.size(), 2u);
  EXPECT_GT(training.at("curve", "vlstm").array[1].at("val", "vlstm").number, 0);
  const zoo::JsonValue cv = zoo::parse_json(slurp(out / "cv/metrics.json"), "cv");
  EXPECT_FALSE(cv.has("training"));  // nothing to train
  const std::string log = slurp(out / "vlstm/train.log");
  EXPECT_NE(log.find("# early stop after epoch 2: 1 epochs without an improvement"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("# trained: 2 of at most 4 epochs (early stop, patience 1), best epoch 1"),
            std::string::npos)
      << log;

  // Window errors beside metrics.json reproduce its RMSE.
  const zoo::cli::WindowErrorTable ev =
      zoo::cli::read_window_errors(out / "vlstm/window_errors.csv");
  const zoo::cli::WindowErrorTable ec = zoo::cli::read_window_errors(out / "cv/window_errors.csv");
  EXPECT_EQ(ev.windows, ec.windows);
  EXPECT_EQ(static_cast<double>(ev.windows.size()), at(vl, {"windows"}));
  for (std::size_t j = 0; j < ev.horizons.size(); ++j) {
    double sum = 0, n = 0;
    for (std::size_t w = 0; w < ev.windows.size(); ++w)
      if (double v = ev.squared.at("point")[w * ev.horizons.size() + j]; !std::isnan(v))
        sum += v, ++n;
    EXPECT_NEAR(std::sqrt(sum / n), at(vl, {"rmse", std::to_string(ev.horizons[j])}), 1e-6);
  }

  // intervals.csv: the pair's difference is the difference of the RMSEs.
  const std::string csv = slurp(out / "intervals.csv");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "a,b,protocol,horizon,windows,difference,low,high,excludes_zero");
  int rows = 0;
  while (std::getline(lines, line)) {
    std::vector<std::string> c;
    std::stringstream cells(line);
    for (std::string x; std::getline(cells, x, ',');)
      c.push_back(x);
    ASSERT_EQ(c.size(), 9u) << line;
    EXPECT_EQ(c[0] + "," + c[1] + "," + c[2], "cv,vlstm,point");
    const double expected = at(cv, {"rmse", c[3]}) - at(vl, {"rmse", c[3]});
    EXPECT_NEAR(std::stod(c[5]), expected, 1e-5) << line;
    EXPECT_LE(std::stod(c[6]), std::stod(c[5]));
    EXPECT_GE(std::stod(c[7]), std::stod(c[5]));
    EXPECT_EQ(c[8], (std::stod(c[6]) > 0 || std::stod(c[7]) < 0) ? "1" : "0");
    ++rows;
  }
  EXPECT_EQ(rows, 5);

  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("## Intervals: paired differences of RMSE (m)"), std::string::npos) << md;
  EXPECT_NE(md.find("200 resamples of the windows, seed 0"), std::string::npos);
  EXPECT_NE(md.find("| vlstm − cv (the best baseline) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| vlstm − cv |"), std::string::npos) << md;
  EXPECT_NE(md.find(fmt::format("{:+.3f} [", at(vl, {"rmse", "50"}) - at(cv, {"rmse", "50"}))),
            std::string::npos)
      << md;
  EXPECT_NE(
      md.find("| vlstm | 2 of at most 4 | 1 | early stopping | 1, 1e+09 | yes (early stopping) |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("## Smoothness of the target's paths (lateral)"), std::string::npos);

  // The learning curves: a panel for the V-LSTM, training and validation lines.
  auto svg = zoo::test::parse_xml(slurp(out / "learning-curves.svg"));
  int panels = 0;
  for (const auto* g : svg->all("g"))
    if (g->attr("class") == "panel") {
      ++panels;
      EXPECT_EQ(g->attr("data-name"), "vlstm");
      EXPECT_EQ(g->all("polyline").size(), 2u);
    }
  EXPECT_EQ(panels, 1);

  // Again: the stopped run counts as finished, nothing trains, same results.
  const std::string metrics = slurp(out / "vlstm/metrics.json");
  ASSERT_EQ(t.zoo("run " + t.file.string() + " --out " + out.string()).code, 0);
  EXPECT_EQ(slurp(out / "vlstm/metrics.json"), metrics);
  const std::string log2 = slurp(out / "vlstm/train.log");
  EXPECT_EQ(log2.find("epoch 1 ", log.size()), std::string::npos) << log2;
  // zoo report rebuilds the same report and intervals.
  fs::remove(out / "report.md"), fs::remove(out / "intervals.csv");
  ASSERT_EQ(t.zoo("report " + out.string()).code, 0);
  EXPECT_EQ(zoo::test::without_wall_time(zoo::test::slurp(out / "report.md")),
            zoo::test::without_wall_time(md));
  EXPECT_EQ(slurp(out / "intervals.csv"), csv);
}

TEST(Intervals, BadIntervalsKeysAreOneLineErrors) {
  Compared t;
  auto bad = [&](const std::string& set) {
    zoo::test::Result r = t.zoo("run " + t.file.string() + " --out " +
                                (t.dir.path / "bad").string() + " --set '" + set + "'");
    EXPECT_EQ(r.code, 1) << set;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    return r.err;
  };
  EXPECT_NE(bad("experiment.intervals.baselines=[\"nope\"]")
                .find("experiment.intervals.baselines: expected a column of the experiment (cv, "
                      "vlstm), got 'nope'"),
            std::string::npos);
  EXPECT_NE(bad("experiment.intervals.resamples=5")
                .find("experiment.intervals.resamples: expected an integer >= 10, got 5"),
            std::string::npos);
  EXPECT_NE(bad("experiment.intervals.against.vlstm=[\"vlstm\"]").find("'vlstm' against itself"),
            std::string::npos);
  EXPECT_NE(bad("experiment.intervals.against.nope=[\"cv\"]")
                .find("experiment.intervals.against.nope: expected a column"),
            std::string::npos);
  EXPECT_NE(bad("experiment.intervals.colour=1").find("colour"), std::string::npos);
}
