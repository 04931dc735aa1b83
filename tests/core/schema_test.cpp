// zoo::Schema and zoo::Options (core/include/zoo/schema.h): a component's
// keys declared once, checked, and read through the declaration.
#include <gtest/gtest.h>

#include <zoo/error.h>
#include <zoo/json.h>
#include <zoo/schema.h>

#include "test_util.h"

namespace {

using zoo::test::error_of;

zoo::Schema encoder_schema() {
  return zoo::Schema()
      .integer("hidden", 32, 1, "width")
      .positive("scale", 10.0, "m per unit")
      .non_negative("dropout", 0.0, "rate")
      .flag("gumbel", false, "noise at eval")
      .choice("basis", {"diffusion", "chebyshev"}, "chebyshev", "polynomials")
      .integers("scales", {2, 3}, "group sizes")
      .required_integer("in_features", 1, "input width")
      .table("stage", "another model");
}

zoo::Config table(const std::string& text) {
  return zoo::Config::parse("[e]\n" + text, "e.toml").table("e");
}

TEST(Schema, OptionsReadDefaultsAndValuesThroughTheDeclaration) {
  const zoo::Config c = table("in_features = 7\nscale = 2.5\nbasis = 'diffusion'\n");
  const zoo::Options o(c, encoder_schema());
  EXPECT_EQ(o.integer("hidden"), 32);  // the declared default
  EXPECT_EQ(o.integer("in_features"), 7);
  EXPECT_DOUBLE_EQ(o.number("scale"), 2.5);
  EXPECT_DOUBLE_EQ(o.number("dropout"), 0.0);
  EXPECT_FALSE(o.flag("gumbel"));
  EXPECT_EQ(o.choice("basis"), "diffusion");
  EXPECT_EQ(o.integers("scales"), (std::vector<int64_t>{2, 3}));
  // The declared default of a choice, not its first choice.
  EXPECT_EQ(zoo::Options(table("in_features = 1\n"), encoder_schema()).choice("basis"),
            "chebyshev");
}

TEST(Schema, RangesAndRequiredKeysAreOneLineErrors) {
  auto error = [](const std::string& text, const std::string& key) {
    return error_of([&] {
      const zoo::Options o(table("in_features = 1\n" + text), encoder_schema());
      if (key == "hidden") o.integer(key);
      if (key == "scale" || key == "dropout") o.number(key);
      if (key == "basis") o.choice(key);
    });
  };
  EXPECT_EQ(error("hidden = 0\n", "hidden"), "e.toml: e.hidden: expected an integer >= 1, got 0");
  EXPECT_EQ(error("scale = 0.0\n", "scale"), "e.toml: e.scale: expected a number > 0, got 0");
  EXPECT_EQ(error("dropout = -1\n", "dropout"),
            "e.toml: e.dropout: expected a number >= 0, got -1");
  EXPECT_EQ(error("basis = 'cheb'\n", "basis"),
            "e.toml: e.basis: expected 'diffusion' or 'chebyshev', got 'cheb'");
  EXPECT_EQ(error_of([&] { zoo::Options(table(""), encoder_schema()).integer("in_features"); }),
            "e.toml: e.in_features: missing, expected an integer");
}

TEST(Schema, CheckRejectsUndeclaredKeysNamingTheComponentAndTheClosestKey) {
  const zoo::Schema s = encoder_schema();
  EXPECT_EQ(error_of([&] { s.check(table("name = 'x'\nhiden = 3\n"), "encoder 'x'"); }),
            "e.toml: e.hiden: encoder 'x' has no key 'hiden' (did you mean 'hidden'? its keys: "
            "hidden, scale, dropout, gumbel, basis, scales, in_features, stage)");
  EXPECT_EQ(error_of([&] { s.check(table("zzzzzzzz = 3\n"), "encoder 'x'"); }).find("did you"),
            std::string::npos);
  // `name` (the registry's) and declared tables pass.
  EXPECT_EQ(error_of([&] { s.check(table("name = 'x'\n[e.stage]\nconfig = 'g.toml'\n"), "x"); }),
            "(no error)");
}

TEST(Schema, DeclarationsAreCheckedThemselves) {
  EXPECT_NE(error_of([] {
              zoo::Schema().integer("a", 1, 1, "").integer("a", 2, 1, "");
            }).find("declared twice"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              zoo::Schema().choice("b", {"x", "y"}, "z", "");
            }).find("not one of its choices"),
            std::string::npos);
  EXPECT_NE(error_of([] { zoo::Schema().integer("c", 0, 1, ""); }).find("below its minimum"),
            std::string::npos);
  EXPECT_NE(error_of([] { zoo::Schema().text("name", "", ""); }).find("reserved"),
            std::string::npos);
  // Reading a key the component did not declare is the component's bug.
  EXPECT_NE(error_of([] {
              zoo::Options(table(""), encoder_schema()).integer("width");
            }).find("does not declare"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              zoo::Options(table(""), encoder_schema()).number("hidden");
            }).find("declared as integer"),
            std::string::npos);
}

TEST(Schema, PrintsAsJsonAndMarkdown) {
  const zoo::Schema s = encoder_schema();
  const zoo::JsonValue v = zoo::parse_json(s.to_json(), "schema");
  ASSERT_EQ(v.array.size(), s.keys().size());
  EXPECT_EQ(v.array[0].at("key", "s").string, "hidden");
  EXPECT_EQ(v.array[0].at("type", "s").string, "integer");
  EXPECT_EQ(v.array[0].at("default", "s").string, "32");
  EXPECT_EQ(v.array[0].at("allowed", "s").string, ">= 1");
  EXPECT_EQ(v.array[4].at("allowed", "s").string, "'diffusion' or 'chebyshev'");
  const std::string md = s.to_markdown();
  EXPECT_NE(md.find("| `scale` | number | `10.0` | > 0 | m per unit |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `basis` | choice | `\"chebyshev\"` |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `in_features` | integer |  | >= 1 | input width |"), std::string::npos)
      << md;
}

}  // namespace
