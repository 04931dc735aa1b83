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

// printable(): what every zoo::Error message goes through, so that a value
// quoted from a damaged file keeps the message on one line.
TEST(Text, PrintableEscapesControlsAndBrokenUtf8AndKeepsTheRest) {
  EXPECT_EQ(zoo::printable("lane 3: 'x'"), "lane 3: 'x'");
  EXPECT_EQ(zoo::printable("a\nb\tc\rd"), "a\\nb\\tc\\rd");
  EXPECT_EQ(zoo::printable(std::string("nul\0bell\a", 9)), "nul\\x00bell\\x07");
  EXPECT_EQ(zoo::printable("caf\xc3\xa9 \xe2\x80\x93 \xf0\x9f\x9a\x97"),
            "caf\xc3\xa9 \xe2\x80\x93 \xf0\x9f\x9a\x97");
  EXPECT_EQ(zoo::printable("bad \xd5o and \xff"), "bad \\xD5o and \\xFF");
  EXPECT_EQ(zoo::printable("overlong \xc0\xaf, surrogate \xed\xa0\x80"),
            "overlong \\xC0\\xAF, surrogate \\xED\\xA0\\x80");
  EXPECT_EQ(zoo::printable("cut \xe2\x80"), "cut \\xE2\\x80");
  EXPECT_TRUE(zoo::is_valid_utf8("caf\xc3\xa9"));
  EXPECT_FALSE(zoo::is_valid_utf8("\xd5o"));
  EXPECT_FALSE(zoo::is_valid_utf8("\xf4\x90\x80\x80"));  // beyond U+10FFFF
  EXPECT_EQ(std::string(zoo::Error("x.csv:3: got 'a\nb'").what()), "x.csv:3: got 'a\\nb'");
}
