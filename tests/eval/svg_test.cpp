// The SVG writer (eval/report/svg.cpp) and the XML reader the figure tests use.
#include <gtest/gtest.h>

#include <cmath>

#include "svg.h"
#include "xml.h"

using zoo::test::parse_xml;
namespace svg = zoo::cli::svg;

TEST(Svg, DocumentIsWellFormedAndKeepsTextAndSeries) {
  svg::Document doc(200, 100);
  doc.begin_group("series", "w/o \"HG\" & <MM>");
  doc.polyline({{1, 2}, {3, 4.5}}, {"#ff0000", "none", 2, 0.5, "4 2"});
  doc.text(10, 20, "a < b & 'c'", 12, "middle", -90, true);
  doc.end_group();
  doc.rect(0, 0, 5, 5, {"none", "#000000", 1, 1, ""}, "x > 1");
  auto root = parse_xml(doc.str());
  EXPECT_EQ(root->name, "svg");
  EXPECT_EQ(root->attr("viewBox"), "0 0 200.00 100.00");
  auto groups = root->all("g");
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(groups[0]->attr("data-name"), "w/o \"HG\" & <MM>");
  auto lines = root->all("polyline");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]->attr("points"), "1.00,2.00 3.00,4.50");
  EXPECT_EQ(lines[0]->attr("stroke-dasharray"), "4 2");
  EXPECT_EQ(lines[0]->attr("opacity"), "0.500");
  auto texts = root->all("text");
  ASSERT_EQ(texts.size(), 1u);
  EXPECT_EQ(texts[0]->text, "a < b & 'c'");
  EXPECT_EQ(texts[0]->attr("transform"), "rotate(-90.00 10.00 20.00)");
  EXPECT_EQ(root->all("title").at(0)->text, "x > 1");
}

TEST(Svg, OpenGroupsAndNonFiniteCoordinatesAreErrors) {
  svg::Document doc(10, 10);
  doc.begin_group("series");
  EXPECT_THROW(doc.str(), std::exception);
  doc.end_group();
  EXPECT_THROW(doc.end_group(), std::exception);
  EXPECT_THROW(doc.circle(NAN, 1, 1, {}), std::exception);
  EXPECT_THROW(doc.line(0, 0, INFINITY, 1, {}), std::exception);
}

// The reader must refuse what a browser refuses, or the figure tests prove nothing.
TEST(Svg, XmlReaderRefusesMalformedDocuments) {
  EXPECT_NO_THROW(parse_xml("<?xml version=\"1.0\"?>\n<!-- c --><a x='1'><b/>t &amp; u</a>\n"));
  for (const char* bad :
       {"<a><b></a></b>", "<a x=1/>", "<a>x & y</a>", "<a/><b/>", "<a>", "<a x=\"1\" x=\"2\"/>",
        "<a>&nbsp;</a>", "<a x=\"<\"/>", "text", "<a></b>"}) {
    EXPECT_THROW(parse_xml(bad), std::runtime_error) << bad;
  }
}

TEST(Svg, TicksAreRoundAndCoverTheRange) {
  EXPECT_EQ(svg::nice_ticks(0, 7.3, 6), (std::vector<double>{0, 2, 4, 6, 8}));
  EXPECT_EQ(svg::nice_ticks(0, 5, 5), (std::vector<double>{0, 1, 2, 3, 4, 5}));
  for (auto [lo, hi] : std::vector<std::pair<double, double>>{
           {0, 1.72}, {0, 0.013}, {-3, 250}, {2.2, 2.3}, {0, 1e4}}) {
    std::vector<double> t = svg::nice_ticks(lo, hi, 6);
    ASSERT_GE(t.size(), 3u) << lo << " " << hi;
    EXPECT_LE(t.size(), 12u) << lo << " " << hi;
    EXPECT_LE(t.front(), lo);
    EXPECT_GE(t.back(), hi);
    for (std::size_t i = 2; i < t.size(); ++i)
      EXPECT_NEAR(t[i] - t[i - 1], t[1] - t[0], 1e-9 * std::abs(hi - lo));
  }
  EXPECT_EQ(svg::tick_label(2.5), "2.5");
  EXPECT_EQ(svg::tick_label(2), "2");
  EXPECT_EQ(svg::tick_label(0.25), "0.25");
  EXPECT_EQ(svg::tick_label(-0.0001), "0");
  EXPECT_EQ(svg::heat(0), "#ffffff");
  EXPECT_EQ(svg::heat(1), "#08306b");
  EXPECT_EQ(svg::heat(7), "#08306b");
}
