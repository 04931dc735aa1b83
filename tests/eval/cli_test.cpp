// The `zoo` command end to end: exit codes, one-line errors, JSON output.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <sstream>

#include <zoo/json.h>

#include "cli_runner.h"
#include "test_util.h"

using zoo::test::Result;
using zoo::test::run_zoo;

namespace {

const std::string kSource = ZOO_TEST_SOURCE_DIR;

}  // namespace

TEST(Cli, HelpAndUsageErrors) {
  Result help = run_zoo("--help");
  EXPECT_EQ(help.code, 0);
  for (const char* sub : {"plugins", "config check", "demo"}) {
    EXPECT_NE(help.out.find(sub), std::string::npos) << sub;
  }
  EXPECT_EQ(run_zoo("").code, 2);

  Result unknown = run_zoo("plugns");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("unknown subcommand 'plugns' (did you mean 'plugins'?)"),
            std::string::npos)
      << unknown.err;

  Result flag = run_zoo("plugins --frobnicate");
  EXPECT_EQ(flag.code, 2);
  EXPECT_NE(flag.err.find("usage: zoo plugins"), std::string::npos) << flag.err;

  Result sub_help = run_zoo("config check --help");
  EXPECT_EQ(sub_help.code, 0);
  EXPECT_NE(sub_help.out.find("--set"), std::string::npos);

  EXPECT_EQ(run_zoo("config check").code, 2);  // FILE is required
  EXPECT_EQ(run_zoo("plugins --threads many").code, 2);
  EXPECT_EQ(run_zoo("plugins --device tpu").code, 2);
}

TEST(Cli, PluginsJsonListsTheConstantVelocityModel) {
  Result r = run_zoo("plugins --json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.front(), '{');
  EXPECT_NE(r.out.find(R"("name":"baselines")"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(R"({"kind":"model","name":"cv")"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(Cli, PluginPathFromTheEnvironment) {
  Result r = run_zoo("plugins", "ZOO_PLUGIN_PATH=" ZOO_TEST_FIXTURES "/fixture_good");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("fixture-offset"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cv"), std::string::npos) << r.out;
}

// ZOO_CPU_FEATURES / ZOO_KERNELS (zoo/cpu.h): a value zoo does not know
// stops any command with one line naming the variable; a known one runs.
TEST(Cli, CpuVariablesAreCheckedAtStartUp) {
  for (const char* env : {"ZOO_CPU_FEATURES=avx3", "ZOO_KERNELS=mkl"}) {
    Result r = run_zoo("plugins", env);
    EXPECT_EQ(r.code, 1) << env;
    EXPECT_EQ(r.err_lines(), 1) << r.err;
    const std::string name(env, std::string(env).find('='));
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  Result ok = run_zoo("plugins", "ZOO_CPU_FEATURES=avx2");
  EXPECT_EQ(ok.code, 0) << ok.err;
}

TEST(Cli, LoadingANonPluginLibraryIsOneLine) {
  Result r = run_zoo("plugins --plugin-dir /usr/lib/x86_64-linux-gnu/libz.so.1");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("libz.so.1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'zoo_plugin'"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());

  Result missing = run_zoo("plugins --plugin-dir /nonexistent/dir");
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(missing.err, "plugin path /nonexistent/dir: no such file or folder\n");
}

// A key of GIRAFFE's graph builder (RHINO's [model.history_graph]) is
// checked against the builder's own schema, naming the builder; `zoo config
// schema` prints what each component declares, and `zoo plugins --json`
// carries the same declarations.
TEST(Cli, ComponentTablesAreCheckedAgainstTheirSchemas) {
  Result r = run_zoo("config check " + kSource +
                     "/configs/models/rhino.toml --set model.history_graph.graph_radus=50");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
  EXPECT_NE(r.err.find("model.history_graph.graph_radus: graph builder 'giraffe_agent_graph' has "
                       "no key 'graph_radus' (did you mean 'graph_radius'?"),
            std::string::npos)
      << r.err;
  // GIRAFFE's encoder keys are not the graph builder's.
  Result e = run_zoo("config check " + kSource +
                     "/configs/models/rhino.toml --set model.history_graph.hidden=8");
  EXPECT_NE(e.err.find("graph builder 'giraffe_agent_graph' has no key 'hidden'"),
            std::string::npos)
      << e.err;

  Result schema = run_zoo("config schema giraffe_dgcn --markdown");
  ASSERT_EQ(schema.code, 0) << schema.err;
  EXPECT_EQ(schema.out.rfind("| key | type | default | allowed | help |\n", 0), 0u) << schema.out;
  EXPECT_NE(schema.out.find("| `hidden` | integer | `128` | 1 to 4096 |"), std::string::npos);
  Result text = run_zoo("config schema rhino");
  EXPECT_NE(text.out.find("stage"), std::string::npos) << text.out;
  Result undeclared = run_zoo("config schema nosuch");
  EXPECT_EQ(undeclared.code, 1);
  EXPECT_NE(undeclared.err.find("no table or component named 'nosuch'"), std::string::npos);
  Result json = run_zoo("plugins --json");
  const zoo::JsonValue v = zoo::parse_json(json.out, "plugins");
  int with_schema = 0;
  for (const zoo::JsonValue& p : v.at("plugins", "p").array)
    for (const zoo::JsonValue& c : p.at("components", "p").array)
      with_schema += !c.at("schema", "p").array.empty();
  EXPECT_GE(with_schema, 10);  // every shipped model and GIRAFFE's and RHINO's parts
}

TEST(Cli, ConfigCheckReportsAMisspeltKeyWithTheSuggestion) {
  zoo::test::TempDir dir;
  auto file = dir.write("cv.toml", "[model]\nname = 'cv'\nframse = 3\n");
  Result r = run_zoo("config check " + file.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, file.string() +
                       ": model.framse: model 'cv' has no key 'framse' (did you mean 'frames'? its "
                       "keys: frames)\n");

  auto typo = dir.write("typo.toml", "[model]\nname = 'cvv'\n");
  Result t = run_zoo("config check " + typo.string());
  EXPECT_EQ(t.code, 1);
  EXPECT_EQ(t.err.rfind(
                typo.string() + ": model.name: unknown model 'cvv' (did you mean 'cv'? known: ", 0),
            0u)
      << t.err;
  EXPECT_EQ(t.err.back(), '\n');

  auto no_model = dir.write("empty.toml", "x = 1\n");
  Result e = run_zoo("config check " + no_model.string());
  EXPECT_EQ(e.code, 1);
  EXPECT_EQ(e.err_lines(), 1) << e.err;
}

TEST(Cli, ConfigCheckPrintsTheResolvedConfig) {
  Result r =
      run_zoo("config check " + kSource + "/configs/models/cv.toml --set model.frames=4 --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("frames = 4"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;

  Result bad =
      run_zoo("config check " + kSource + "/configs/models/cv.toml --set model.frames=[1,");
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(bad.err_lines(), 1) << bad.err;

  Result profile = run_zoo("config check " + kSource + "/configs/models/cv.toml --profile nope");
  EXPECT_EQ(profile.code, 1);
  EXPECT_NE(profile.err.find("profile 'nope' not found"), std::string::npos) << profile.err;
}

TEST(Cli, EveryShippedConfigPassesConfigCheck) {
  int checked = 0;
  for (const char* folder : {"/configs/models", "/configs/datasets"}) {
    for (const auto& e : std::filesystem::directory_iterator(kSource + folder)) {
      if (e.path().extension() != ".toml") continue;
      for (const char* profile : {"", " --profile quick"}) {
        std::string cmd = "config check " + e.path().string() + " --quiet";
        bool has_quick = zoo::test::slurp(e.path()).find("[profile.quick") != std::string::npos;
        if (*profile && !has_quick) continue;
        Result r = run_zoo(cmd + profile);
        // ngsim.toml and highd.toml name downloads this machine may not have.
        if (r.err.find("does not exist (see the README") != std::string::npos) continue;
        EXPECT_EQ(r.code, 0) << e.path() << profile << ": " << r.err;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 4);
}

TEST(Cli, DataStatsOnTheShippedUs101Sample) {
  zoo::test::TempDir cache;
  Result r = run_zoo("data stats " + kSource + "/configs/datasets/ngsim-us101-sample.toml --json",
                     "ZOO_CACHE_DIR=" + cache.path.string());
  ASSERT_EQ(r.code, 0) << r.err;
  zoo::JsonValue v = zoo::parse_json(r.out, "stdout");
  EXPECT_EQ(v.at("vehicles", "stdout").number, 213);  // the sample's vehicle count
  const zoo::JsonValue& w = v.at("windows", "stdout");
  EXPECT_EQ(
      w.at("train", "stdout").number + w.at("val", "stdout").number + w.at("test", "stdout").number,
      w.at("total", "stdout").number);
  // About 30 % of the windows are test windows (the split is by vehicle).
  EXPECT_NEAR(w.at("test", "stdout").number / w.at("total", "stdout").number, 0.3, 0.08);
  const zoo::JsonValue& m = v.at("maneuvers", "stdout");
  EXPECT_GT(m.at("L", "stdout").number, 0);
  EXPECT_GT(m.at("R", "stdout").number, 0);
  EXPECT_GT(v.at("neighbours_mean", "stdout").number, 1.0);
  // Road context: US-101's five main lanes, 11 lines in every window.
  const zoo::JsonValue& road = v.at("road", "stdout");
  EXPECT_EQ(road.at("polylines", "stdout").number, 16);
  EXPECT_EQ(road.at("points", "stdout").number, 20);
  const zoo::JsonValue& per = road.at("polylines_per_window", "stdout");
  EXPECT_EQ(per.at("min", "stdout").number, 11);
  EXPECT_EQ(per.at("max", "stdout").number, 11);
  EXPECT_EQ(per.at("by_type", "stdout").at("centre line", "stdout").number, 5);
  Result text = run_zoo("data stats " + kSource + "/configs/datasets/ngsim-us101-sample.toml",
                        "ZOO_CACHE_DIR=" + cache.path.string());
  EXPECT_NE(text.out.find("213 vehicles"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("road context: 11 to 11 lane polylines per window"), std::string::npos)
      << text.out;
}

TEST(Cli, DemoPredictsTheHandMadeScene) {
  Result r = run_zoo("demo " + kSource + "/configs/models/cv.toml --threads 1");
  EXPECT_EQ(r.code, 0) << r.err;
  // The demo target brakes at 0.5 m/s^2, so constant velocity is off by
  // a t^2 / 2 = 0.25 m at 1 s and 6.25 m at 5 s.
  EXPECT_NE(r.out.find("0.250"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("6.250"), std::string::npos) << r.out;
}

TEST(Cli, CudaOnACpuOnlyBuildIsOneLine) {
  Result r = run_zoo("plugins --device cuda");
  if (r.code == 0) GTEST_SKIP() << "this LibTorch has CUDA";
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err_lines(), 1) << r.err;
}
