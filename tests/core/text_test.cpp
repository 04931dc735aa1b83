#include <gtest/gtest.h>

#include <cmath>

#include <zoo/json.h>
#include <zoo/text.h>

#include "test_util.h"

TEST(Text, EditDistanceCountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(zoo::edit_distance("", ""), 0u);
  EXPECT_EQ(zoo::edit_distance("abc", ""), 3u);
  EXPECT_EQ(zoo::edit_distance("hypergrph", "hypergraph"), 1u);
  EXPECT_EQ(zoo::edit_distance("kitten", "sitting"), 3u);
}

TEST(Text, ClosestMatchPicksTheNearestPlausibleName) {
  EXPECT_EQ(zoo::closest_match("hypergrph", {"graph", "hypergraph"}), "hypergraph");
  EXPECT_EQ(zoo::closest_match("grap", {"graph", "hypergraph"}), "graph");
  EXPECT_EQ(zoo::closest_match("transformer", {"graph", "hypergraph"}), "");
  EXPECT_EQ(zoo::closest_match("x", {}), "");
}

TEST(Text, JoinSeparatesParts) {
  EXPECT_EQ(zoo::join({"a", "b", "c"}, ", "), "a, b, c");
  EXPECT_EQ(zoo::join({}, ", "), "");
}

TEST(Json, WriterOutputParsesBackToTheSameValues) {
  zoo::JsonWriter w;
  w.begin_object().key("model").value("rhino").key("windows").value(int64_t{5210});
  w.key("rmse").begin_object().key("10").value(0.41).key("50").value(3.375).end_object();
  w.key("flags").begin_array().value(true).value(false).null().end_array();
  w.key("text").value("a \"quoted\"\n\\line").key("nan").value(std::nan(""));
  w.end_object();
  zoo::JsonValue v = zoo::parse_json(w.str(), "m.json");
  EXPECT_EQ(v.at("model", "m.json").string, "rhino");
  EXPECT_EQ(v.at("windows", "m.json").number, 5210);
  EXPECT_EQ(v.at("rmse", "m.json").at("50", "m.json").number, 3.375);
  EXPECT_EQ(v.at("rmse", "m.json").at("10", "m.json").number, 0.41);
  ASSERT_EQ(v.at("flags", "m.json").array.size(), 3u);
  EXPECT_TRUE(v.at("flags", "m.json").array[0].boolean);
  EXPECT_FALSE(v.at("flags", "m.json").array[1].boolean);
  EXPECT_EQ(v.at("text", "m.json").string, "a \"quoted\"\n\\line");
  EXPECT_TRUE(std::isnan(v.at("nan", "m.json").as_number("m.json")));
}

TEST(Json, BadDocumentsNameTheSourceAndOffset) {
  EXPECT_EQ(zoo::test::error_of([] { zoo::parse_json("{\"a\": }", "m.json"); }),
            "m.json: offset 6: expected a value");
  EXPECT_EQ(zoo::test::error_of([] { zoo::parse_json("{\"a\": 1", "m.json"); }),
            "m.json: offset 7: expected '}'");
  EXPECT_EQ(zoo::test::error_of([] { zoo::parse_json("{} x", "m.json"); }),
            "m.json: offset 3: expected the end of the document");
  zoo::JsonValue v = zoo::parse_json("{\"a\": 1}", "m.json");
  EXPECT_EQ(zoo::test::error_of([&] { v.at("b", "m.json"); }), "m.json: missing key 'b'");
}
