#include <gtest/gtest.h>

#include <zoo/text.h>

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
