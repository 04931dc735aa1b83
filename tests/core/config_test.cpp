#include <gtest/gtest.h>

#include <zoo/config.h>

#include "test_util.h"

using zoo::Config;
using zoo::test::error_of;
using zoo::test::TempDir;

TEST(Config, TypedGettersReadValuesAndDefaults) {
  Config c = Config::parse(R"(
[model]
name = "rhino"
dim = 128
lr = 1e-3
decay = 1
multimodal = true
scales = [2, 3, 5]
weights = [0.5, 1]
parts = ["a", "b"]
)",
                           "m.toml");
  Config m = c.table("model");
  EXPECT_EQ(m.get_string("name"), "rhino");
  EXPECT_EQ(m.get_int("dim"), 128);
  EXPECT_DOUBLE_EQ(m.get_double("lr"), 1e-3);
  EXPECT_DOUBLE_EQ(m.get_double("decay"), 1.0);  // an integer reads as a number
  EXPECT_TRUE(m.get_bool("multimodal"));
  EXPECT_EQ(m.get_int_list("scales"), (std::vector<int64_t>{2, 3, 5}));
  EXPECT_EQ(m.get_double_list("weights"), (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(m.get_string_list("parts"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(m.get_int("samples", 20), 20);
  EXPECT_EQ(m.get_string("missing", "x"), "x");
  EXPECT_EQ(m.prefix(), "model");
  EXPECT_EQ(m.keys().size(), 8u);
  EXPECT_TRUE(c.unused_keys().empty());
}

TEST(Config, WrongTypesNameTheFileTheDottedKeyAndWhatWasExpected) {
  Config c =
      Config::parse("[model.encoder]\nscales = \"2,3\"\ndim = 1.5\nmix = [1, 2.5]\nflag = 1\n",
                    "configs/models/x.toml");
  Config e = c.table("model.encoder");
  EXPECT_EQ(error_of([&] { e.get_int_list("scales"); }),
            "configs/models/x.toml: model.encoder.scales: expected an array of integers, got a "
            "string");
  EXPECT_EQ(error_of([&] { e.get_int("dim"); }),
            "configs/models/x.toml: model.encoder.dim: expected an integer, got a float");
  EXPECT_EQ(error_of([&] { e.get_int_list("mix"); }),
            "configs/models/x.toml: model.encoder.mix: expected an array of integers, got a float "
            "at index 1");
  EXPECT_EQ(error_of([&] { e.get_bool("flag"); }),
            "configs/models/x.toml: model.encoder.flag: expected a boolean, got an integer");
  EXPECT_EQ(error_of([&] { e.get_string("name"); }),
            "configs/models/x.toml: model.encoder.name: missing, expected a string");
  EXPECT_EQ(error_of([&] { c.table("model.encoder.dim"); }),
            "configs/models/x.toml: model.encoder.dim: expected a table, got a float");
  EXPECT_EQ(error_of([&] { e.fail("dim", "expected a positive integer, got -1"); }),
            "configs/models/x.toml: model.encoder.dim: expected a positive integer, got -1");
}

TEST(Config, CheckedGettersFailWithTheRangeExpected) {
  Config c = Config::parse("[m]\nn = 0\nk = 3\nx = -0.5\ny = 2\nw = -1.0\nb = 'cheb'\n", "x.toml");
  Config m = c.table("m");
  EXPECT_EQ(m.get_int_at_least("k", 1), 3);
  EXPECT_EQ(m.get_int_at_least("absent", 1, 7), 7);
  EXPECT_EQ(error_of([&] { m.get_int_at_least("n", 1); }),
            "x.toml: m.n: expected an integer >= 1, got 0");
  EXPECT_EQ(error_of([&] { m.get_int_at_least("k", 4, 9); }),
            "x.toml: m.k: expected an integer >= 4, got 3");
  EXPECT_DOUBLE_EQ(m.get_positive("y"), 2.0);  // an integer reads as a number
  EXPECT_EQ(error_of([&] { m.get_positive("x"); }), "x.toml: m.x: expected a number > 0, got -0.5");
  EXPECT_EQ(error_of([&] { m.get_positive("n", 1.0); }),
            "x.toml: m.n: expected a number > 0, got 0");
  EXPECT_DOUBLE_EQ(m.get_non_negative("absent_w", 0.0), 0.0);
  EXPECT_EQ(error_of([&] { m.get_non_negative("w", 1.0); }),
            "x.toml: m.w: expected a number >= 0, got -1");
  EXPECT_EQ(m.get_choice("absent_b", {"diffusion", "chebyshev"}, "chebyshev"), "chebyshev");
  // Without a fallback a choice is required: the first listed is no default.
  EXPECT_NE(error_of([&] {
              m.get_choice("absent_b", {"diffusion", "chebyshev"});
            }).find("m.absent_b"),
            std::string::npos);
  EXPECT_EQ(error_of([&] {
              m.get_choice("b", {"diffusion", "chebyshev"});
            }),
            "x.toml: m.b: expected 'diffusion' or 'chebyshev', got 'cheb'");
  EXPECT_EQ(error_of([&] {
              m.get_choice("b", {"a", "b", "c"});
            }),
            "x.toml: m.b: expected one of 'a', 'b', 'c', got 'cheb'");
}

TEST(Config, UnknownKeysAreErrorsWithTheClosestKnownKey) {
  Config c = Config::parse("[model]\nname = 'cv'\nframse = 3\n", "cv.toml");
  Config m = c.table("model");
  m.get_string("name");
  m.get_int("frames", 1);
  EXPECT_EQ(c.unused_keys(), std::vector<std::string>{"model.framse"});
  EXPECT_EQ(error_of([&] { c.check_unused(); }),
            "cv.toml: model.framse: unknown key (did you mean 'model.frames'?)");

  Config far = Config::parse("[model]\nname = 'cv'\ncompletely_different = 1\n", "cv.toml");
  far.table("model").get_string("name");
  EXPECT_EQ(error_of([&] { far.check_unused(); }),
            "cv.toml: model.completely_different: unknown key");

  Config marked = Config::parse("[model.extra]\na = 1\n", "cv.toml");
  marked.mark_used("model.extra");
  EXPECT_NO_THROW(marked.check_unused());
}

TEST(Config, ParseErrorsNameFileLineAndColumn) {
  std::string e = error_of([] { Config::parse("[model]\nname = \n", "bad.toml"); });
  EXPECT_EQ(e.rfind("bad.toml:2:", 0), 0u) << e;
  TempDir dir;
  EXPECT_EQ(error_of([&] { Config::load(dir.path / "none.toml"); }),
            (dir.path / "none.toml").string() + ": cannot open config file");
}

TEST(Config, ExtendsMergesTheBaseAndResolvesPathsAgainstTheirFile) {
  TempDir dir;
  dir.write("base/base.toml",
            "[model]\nname = 'rhino'\ndim = 64\ncheckpoint = 'weights/g.pt'\n[model.encoder]\n"
            "scales = [2, 3]\n");
  auto child = dir.write("child.toml",
                         "extends = 'base/base.toml'\n[model]\ndim = 128\n[model.encoder]\n"
                         "heads = 2\n");
  Config c = Config::load(child);
  Config m = c.table("model");
  EXPECT_EQ(m.get_string("name"), "rhino");
  EXPECT_EQ(m.get_int("dim"), 128);  // the file's own value wins
  EXPECT_EQ(m.get_int_list("encoder.scales"), (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(m.get_int("encoder.heads"), 2);
  EXPECT_EQ(m.get_path("checkpoint"), dir.path / "base" / "weights" / "g.pt");
  EXPECT_EQ(m.source_of("encoder.scales"), (dir.path / "base/base.toml").string());
  EXPECT_EQ(m.source_of("encoder.heads"), child.string());
  EXPECT_FALSE(c.has("extends"));
}

TEST(Config, ReplaceMarkerSwapsAWholeTableFromTheBase) {
  TempDir dir;
  dir.write("base.toml",
            "[model.encoder]\nname = 'hypergraph'\nscales = [2, 3]\n"
            "[profile.quick.model.encoder]\nscales = [2]\n");
  auto child = dir.write("child.toml",
                         "extends = 'base.toml'\n[model.encoder]\n_replace = true\n"
                         "name = 'graph'\norder = 2\n"
                         "[profile.quick.model.encoder]\n_replace = true\norder = 1\n");
  Config c = Config::load(child);
  Config e = c.table("model.encoder");
  EXPECT_EQ(e.get_string("name"), "graph");
  EXPECT_FALSE(e.has("scales"));  // the base's keys are gone
  EXPECT_FALSE(e.has("_replace"));
  c.apply_profile("quick");
  EXPECT_EQ(c.table("model.encoder").get_int("order"), 1);
  EXPECT_FALSE(c.table("model.encoder").has("scales"));
  // _replace = false merges as usual.
  auto merged = dir.write("merged.toml",
                          "extends = 'base.toml'\n[model.encoder]\n_replace = false\norder = 2\n");
  EXPECT_EQ(Config::load(merged).table("model.encoder").get_int_list("scales"),
            (std::vector<int64_t>{2, 3}));
  auto bad = dir.write("bad.toml", "extends = 'base.toml'\n[model.encoder]\n_replace = 1\n");
  EXPECT_EQ(error_of([&] { Config::load(bad); }),
            bad.string() + ": model.encoder._replace: expected a boolean, got an integer");
}

TEST(Config, ExtendsErrors) {
  TempDir dir;
  auto a = dir.write("a.toml", "extends = 'b.toml'\n");
  dir.write("b.toml", "extends = 'a.toml'\n");
  std::string cycle = error_of([&] { Config::load(a); });
  EXPECT_NE(cycle.find("extends: 'a.toml' is already being loaded (a cycle)"), std::string::npos)
      << cycle;
  auto missing = dir.write("m.toml", "extends = 'nope.toml'\n");
  EXPECT_EQ(
      error_of([&] { Config::load(missing); }),
      missing.string() + ": extends: cannot open '" + (dir.path / "nope.toml").string() + "'");
  auto wrong = dir.write("w.toml", "extends = 3\n");
  EXPECT_EQ(error_of([&] { Config::load(wrong); }),
            wrong.string() +
                ": extends: expected a file name or an array of file names, got an "
                "integer");
}

TEST(Config, SetOverridesWithTomlValues) {
  Config c =
      Config::parse("[model]\nname = 'rhino'\n[model.encoder]\nscales = [2, 3, 5]\n", "r.toml");
  c.set_assignment("model.encoder.scales=[2,3]");
  c.set_assignment("model.encoder.name=graph");    // a bare word is a string
  c.set_assignment("model.generator.samples=50");  // creates the table
  c.set_assignment("model.lr=1e-4");
  Config m = c.table("model");
  EXPECT_EQ(m.get_int_list("encoder.scales"), (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(m.get_string("encoder.name"), "graph");
  EXPECT_EQ(m.get_int("generator.samples"), 50);
  EXPECT_DOUBLE_EQ(m.get_double("lr"), 1e-4);
  EXPECT_EQ(m.source_of("generator.samples"), "--set");
  EXPECT_EQ(m.source_of("name"), "r.toml");
}

TEST(Config, SetErrors) {
  Config c = Config::parse("[model]\nname = 'rhino'\n", "r.toml");
  EXPECT_EQ(error_of([&] { c.set_assignment("model.name"); }),
            "--set 'model.name': expected key=value");
  std::string e = error_of([&] { c.set_assignment("model.scales=[2,"); });
  EXPECT_EQ(e.rfind("--set model.scales=[2,: expected a TOML value", 0), 0u) << e;
  EXPECT_EQ(error_of([&] { c.set_assignment("model.name.x=1"); }),
            "--set model.name.x=1: 'model.name' is a string, not a table");
  c.set_assignment("model.nmae=cv");
  c.table("model").get_string("name");
  EXPECT_EQ(error_of([&] { c.check_unused(); }),
            "--set: model.nmae: unknown key (did you mean 'model.name'?)");
}

TEST(Config, ProfilesMergeOverTheRoot) {
  Config c = Config::parse(
      "[model]\nname = 'rhino'\ndim = 128\n[profile.quick.model]\ndim = 16\n[profile.paper]\n",
      "r.toml");
  c.apply_profile("quick");
  EXPECT_EQ(c.table("model").get_int("dim"), 16);
  c.table("model").get_string("name");
  EXPECT_NO_THROW(c.check_unused());  // the [profile] tables are not unknown keys
  EXPECT_EQ(error_of([&] { c.apply_profile("quik"); }),
            "r.toml: profile 'quik' not found (did you mean 'quick'? known: paper, quick)");
}

TEST(Config, ResolvedConfigRoundTripsToTheSameValues) {
  TempDir dir;
  dir.write("base.toml", "[model]\nname = 'rhino'\nlr = 0.001\ndata = 'd/x.csv'\n");
  auto file = dir.write("sub/m.toml",
                        "extends = '../base.toml'\n[model]\nscales = [2, 3, 5]\nbeta = 0.8\n"
                        "flag = true\n[profile.quick.model]\nbeta = 0.1\n");
  Config c = Config::load(file);
  c.set_assignment("model.tau=0.3333333333333333");
  c.table("model").get_path("data");
  std::string text = c.to_toml();

  Config back = Config::parse(text, "resolved.toml", "/elsewhere");
  Config a = c.table("model"), b = back.table("model");
  EXPECT_EQ(b.get_string("name"), a.get_string("name"));
  EXPECT_EQ(b.get_double("lr"), a.get_double("lr"));
  EXPECT_EQ(b.get_double("beta"), a.get_double("beta"));
  EXPECT_EQ(b.get_double("tau"), a.get_double("tau"));  // bit-identical float
  EXPECT_EQ(b.get_bool("flag"), a.get_bool("flag"));
  EXPECT_EQ(b.get_int_list("scales"), a.get_int_list("scales"));
  EXPECT_EQ(b.get_path("data"), dir.path / "d" / "x.csv");  // written absolute
  EXPECT_FALSE(back.has("extends"));
  EXPECT_FALSE(back.has("profile"));
  EXPECT_EQ(back.to_toml(), text);
}

TEST(Config, MergeOverlaysAnotherConfigsTableKeepingItsOrigin) {
  Config base = Config::parse(
      "[dataset]\nname = 'sim'\n[dataset.simulation]\nminutes = 10\nlanes = 3\n", "d.toml");
  Config exp = Config::parse("[experiment.dataset_overrides.simulation]\nminutes = 2\n", "e.toml");
  base.merge("dataset", exp.table("experiment.dataset_overrides"));
  Config d = base.table("dataset");
  EXPECT_EQ(d.get_int("simulation.minutes"), 2);
  EXPECT_EQ(d.get_int("simulation.lanes"), 3);
  EXPECT_EQ(d.source_of("simulation.minutes"), "e.toml");
  EXPECT_EQ(d.source_of("simulation.lanes"), "d.toml");
  base.merge("fresh.table", exp.table("experiment"));  // creates tables on the way
  EXPECT_EQ(base.table("fresh.table").get_int("dataset_overrides.simulation.minutes"), 2);
  EXPECT_EQ(zoo::test::error_of([&] { base.merge("dataset.name", exp.table("experiment")); }),
            "d.toml: dataset.name: expected a table, got a string");
}

TEST(Config, AnEmptyTableIsKnownWhenOpenedAndUnknownOtherwise) {
  Config c = Config::parse("[model]\nname = 'cv'\n[model.encoder]\n[model.extra]\n", "m.toml");
  c.table("model").get_string("name");
  c.table("model.encoder").get_int("dim", 8);
  EXPECT_EQ(c.unused_keys(), std::vector<std::string>{"model.extra"});
}

TEST(Config, PathListsResolveAgainstTheirFileAndRoundTripAbsolute) {
  TempDir dir;
  auto file =
      dir.write("sub/d.toml", "[dataset]\nfiles = ['a.csv', '/abs/b.csv']\none = 'c.csv'\n");
  Config c = Config::load(file);
  Config d = c.table("dataset");
  EXPECT_EQ(d.get_path_list("files"),
            (std::vector<std::filesystem::path>{dir.path / "sub/a.csv", "/abs/b.csv"}));
  EXPECT_EQ(d.get_path_list("one"), std::vector<std::filesystem::path>{dir.path / "sub/c.csv"});
  Config back = Config::parse(c.to_toml(), "resolved.toml", "/elsewhere");
  EXPECT_EQ(back.table("dataset").get_path_list("files"), d.get_path_list("files"));
  Config bad = Config::parse("[dataset]\nfiles = [1]\n", "b.toml");
  EXPECT_EQ(zoo::test::error_of([&] { bad.table("dataset").get_path_list("files"); }),
            "b.toml: dataset.files: expected an array of strings, got an integer at index 0");
}

// A bare word is one line of UTF-8: anything else was meant as TOML and is
// refused, so that the resolved config reads back as itself (found by
// fuzzing: a value with a newline and a stray byte became another string).
TEST(Config, BareWordsAreOneLineOfUtf8) {
  Config c = Config::parse("[model]\nname = 'x'\n", "m.toml");
  c.set_assignment("model.note=two words, café");
  EXPECT_EQ(c.table("model").get_string("note"), "two words, café");
  for (const std::string bad : {"model.note=a\nb", "model.note=tab\there", "model.note=\xd5o"}) {
    const std::string e = error_of([&] { c.set_assignment(bad); });
    EXPECT_EQ(e.rfind("--set model.note=", 0), 0u) << e;
    EXPECT_NE(e.find("expected a TOML value"), std::string::npos) << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  for (const std::string bad : {"model.a b=1", "model..x=1", "\n##\xd5.x=1", "model.x\n=1"}) {
    const std::string e = error_of([&] { c.set_assignment(bad); });
    EXPECT_NE(e.find("expected a dotted key of letters, digits, '_' and '-'"), std::string::npos)
        << e;
  }
  EXPECT_EQ(Config::parse(c.to_toml(), "resolved").to_toml(), c.to_toml());
}

// A profile may set `profile` itself: applying it replaces the table it came
// from (found by fuzzing: the origin of [profile.NAME] was read after it had
// been erased, under AddressSanitizer a use after free).
TEST(Config, AProfileThatReplacesTheProfilesTable) {
  Config c = Config::parse(
      "[model]\nhidden = 8\n[profile.p]\nprofile = 93\n[profile.p.model]\nhidden = 4\n", "p.toml");
  c.apply_profile("p");
  EXPECT_EQ(c.get_int("profile"), 93);
  EXPECT_EQ(c.table("model").get_int("hidden"), 4);
  EXPECT_EQ(c.source_of("model.hidden"), "p.toml");
  EXPECT_EQ(Config::parse(c.to_toml(), "resolved").to_toml(), c.to_toml());
}
