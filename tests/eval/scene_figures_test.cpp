// zoo report --scene's figures (eval/report/scene_figures.cpp) on hand-made
// scenes: well-formed SVG with one panel per run and the expected series.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "scene_figures.h"
#include "xml.h"

using zoo::cli::Scene;
using zoo::cli::SceneHypergraph;
using zoo::test::parse_xml;
using zoo::test::XmlElement;

namespace {

zoo::cli::svg::Points straight(double x0, double y, double dx, int frames) {
  zoo::cli::svg::Points p;
  for (int k = 0; k < frames; ++k)
    p.emplace_back(x0 + dx * k, y);
  return p;
}

// Target, preceding and left-alongside vehicles; a run with 3 modes, one with 4 samples.
Scene three_vehicles() {
  Scene s;
  s.title = "hand-made & <small>";
  s.agents = {{0, straight(-20, 0, 2, 10), straight(2, 0, 2, 10)},
              {1, straight(10, 0, 2, 10), straight(32, 0.2, 2, 10)},
              {4, straight(-15, 3.7, 2, 10), {}}};
  zoo::cli::SceneRun modes{"giraffe", straight(2, 0, 2, 10), {}, {}, {}};
  modes.modes = {straight(2, 1, 2, 10), straight(2, 0, 2, 10), straight(2, -1, 2, 10)};
  modes.mode_prob = {0.1, 0.7, 0.2};
  zoo::cli::SceneRun samples{"rhino", straight(2, 0.1, 2, 10), {}, {}, {}};
  for (int k = 0; k < 4; ++k)
    samples.samples.push_back(straight(2, 0.2 * k, 2, 10));
  s.runs = {modes, samples};
  return s;
}

std::vector<const XmlElement*> groups(const XmlElement& root, const std::string& css_class) {
  std::vector<const XmlElement*> out;
  root.find_all([&](const XmlElement& e) { return e.name == "g" && e.attr("class") == css_class; },
                out);
  return out;
}

}  // namespace

TEST(SceneFigure, OnePanelPerRunWithItsModesSamplesAndPoint) {
  auto root = parse_xml(zoo::cli::scene_figure(three_vehicles()));
  EXPECT_EQ(root->all("text").at(0)->text, "hand-made & <small>");
  // Every vehicle in each of the two panels; the target's history and truth.
  EXPECT_EQ(groups(*root, "target").size(), 2u);
  EXPECT_EQ(groups(*root, "agent").size(), 4u);
  auto points = groups(*root, "point");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0]->attr("data-name"), "giraffe");
  EXPECT_EQ(points[1]->attr("data-name"), "rhino");
  auto modes = groups(*root, "mode");
  ASSERT_EQ(modes.size(), 3u);
  EXPECT_EQ(modes[0]->attr("data-name"), "L");
  EXPECT_EQ(modes[2]->attr("data-name"), "R");
  EXPECT_EQ(modes[1]->all("text").at(0)->text, "K 0.70");
  // The more probable mode is drawn more opaque.
  EXPECT_GT(std::stod(modes[1]->all("polyline")[0]->attr("opacity")),
            std::stod(modes[0]->all("polyline")[0]->attr("opacity")));
  auto samples = groups(*root, "samples");
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0]->all("polyline").size(), 4u);
  // Left is up: the left-alongside vehicle is above the target on the page.
  auto agents = groups(*root, "agent");
  auto left = std::find_if(agents.begin(), agents.end(), [](const XmlElement* g) {
    return g->attr("data-name") == "left-alongside";
  });
  ASSERT_NE(left, agents.end());
  const double y_left = std::stod((*left)->all("rect").at(0)->attr("y"));
  const double y_target = std::stod(groups(*root, "target")[0]->all("rect").at(0)->attr("y"));
  EXPECT_LT(y_left, y_target);
}

// Road context: the lane lines near the vehicles are drawn under them (the
// road group comes before the target's), inside the panel, one style per
// type; a line far to the side stays out.
TEST(SceneFigure, LaneLinesAreDrawnUnderTheTrajectories) {
  Scene s = three_vehicles();
  s.lanes = {{2, straight(-100, 5.55, 25, 11)},    // left edge
             {1, straight(-100, 1.85, 25, 11)},    // marking
             {0, straight(-100, 0.0, 25, 11)},     // the target's centre line
             {2, straight(-100, -40.0, 25, 11)}};  // far away: not drawn
  const std::string svg = zoo::cli::scene_figure(s);
  auto root = parse_xml(svg);
  auto roads = groups(*root, "road");
  ASSERT_EQ(roads.size(), 2u);  // one per panel
  auto lines = roads[0]->all("polyline");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[0]->attr("stroke-dasharray"), lines[1]->attr("stroke-dasharray"));
  EXPECT_LT(svg.find("class=\"road\""), svg.find("class=\"target\""));
  // Clamped to the panel: no point left of the axes' left edge (60 px).
  for (const XmlElement* line : lines) {
    std::istringstream points(line->attr("points"));
    double x, y;
    char comma;
    while (points >> x >> comma >> y)
      EXPECT_GE(x, 59.9);
  }
  EXPECT_TRUE(groups(*parse_xml(zoo::cli::scene_figure(three_vehicles())), "road").empty());
}

TEST(SceneFigure, HypergraphHasAPolygonPerHyperedgeAndBothMatrices) {
  Scene scene = three_vehicles();
  SceneHypergraph g;
  g.run = "rhino";
  g.nodes = {0, 1, 4};
  g.affinity = {{1, 0.5, -0.25}, {0.5, 1, 0.1}, {-0.25, 0.1, 1}};
  g.group_sizes = {2, 3};
  g.hyperedges = {{{0, 1}, {0, 2}}, {{0, 1, 2}}};
  auto root = parse_xml(zoo::cli::hypergraph_figure(scene, g));
  auto edges = groups(*root, "hyperedge");
  ASSERT_EQ(edges.size(), 3u);
  EXPECT_EQ(edges[0]->attr("data-name"), "0: T P");
  EXPECT_EQ(edges[2]->attr("data-name"), "1: T P LA");
  for (const XmlElement* e : edges)
    EXPECT_GE(e->all("polygon").at(0)->attr("points").size(), 20u);  // a rounded outline
  auto maps = groups(*root, "heatmap");
  ASSERT_EQ(maps.size(), 2u);
  EXPECT_EQ(maps[0]->attr("data-name"), "affinity (cosine, -0.25 .. 1.00)");
  EXPECT_EQ(maps[0]->all("rect").size(), 9u);  // 3 x 3 nodes
  EXPECT_EQ(maps[1]->all("rect").size(), 9u);  // 3 nodes x 3 hyperedges
  std::vector<std::string> cells;
  for (const XmlElement* t : maps[1]->all("title"))
    cells.push_back(t->text);
  // LA is in hyperedge 0.2 and 1.1, not in 0.1.
  EXPECT_NE(std::find(cells.begin(), cells.end(), "LA, 0.2: 1.000"), cells.end());
  EXPECT_NE(std::find(cells.begin(), cells.end(), "LA, 1.1: 1.000"), cells.end());
  EXPECT_NE(std::find(cells.begin(), cells.end(), "LA, 0.1: 0.000"), cells.end());
  std::vector<std::string> affinity;
  for (const XmlElement* t : maps[0]->all("title"))
    affinity.push_back(t->text);
  EXPECT_NE(std::find(affinity.begin(), affinity.end(), "P, LA: 0.100"), affinity.end());
}

TEST(SceneFigure, SlotInitials) {
  EXPECT_EQ(zoo::cli::slot_initials(0), "T");
  EXPECT_EQ(zoo::cli::slot_initials(3), "LP");
  EXPECT_EQ(zoo::cli::slot_initials(8), "RF");
}

// Pedestrians (the nearest layout): one scale on both axes, agents named
// by their slot number, "other agents" in the legend.
TEST(SceneFigure, APedestrianSceneHasEqualAxesAndNumberedAgents) {
  Scene s;
  s.title = "pedestrians";
  s.nearest = true;
  s.agents = {{0, straight(-3, 0, 0.5, 8), straight(0.5, 0.1, 0.5, 12)},
              {1, straight(1, 2, -0.4, 8), straight(-2, 2, -0.4, 12)},
              {3, straight(2, -1, 0, 8), {}}};
  zoo::cli::SceneRun run{"rhino", straight(0.5, 0, 0.5, 12), {}, {}, {}};
  for (int k = 0; k < 20; ++k)
    run.samples.push_back(straight(0.5, 0.05 * k - 0.5, 0.5, 12));
  s.runs = {run};
  const std::string svg = zoo::cli::scene_figure(s);
  auto root = parse_xml(svg);
  auto agents = groups(*root, "agent");
  ASSERT_EQ(agents.size(), 2u);
  EXPECT_EQ(agents[0]->attr("data-name"), "agent 1");
  EXPECT_EQ(agents[1]->all("text").at(0)->text, "3");
  EXPECT_EQ(groups(*root, "target")[0]->all("text").at(0)->text, "T");
  EXPECT_NE(svg.find(">other agents<"), std::string::npos);
  EXPECT_EQ(svg.find("lateral y"), std::string::npos);
  EXPECT_EQ(groups(*root, "samples").at(0)->all("polyline").size(), 20u);
  // One metre is as many pixels across as up: the truth's 0.5 m steps in x
  // and agent 1's constant y give the scale from two directions.
  auto pixels = [](const XmlElement* line) {
    std::istringstream in(line->attr("points"));
    std::vector<std::pair<double, double>> p;
    double x, y;
    char comma;
    while (in >> x >> comma >> y)
      p.emplace_back(x, y);
    return p;
  };
  const auto target = pixels(groups(*root, "target")[0]->all("polyline").at(0));
  const double per_metre_x = (target[1].first - target[0].first) / 0.5;
  const auto a1 = groups(*root, "agent")[0]->all("polyline").at(0);  // y = 2 m
  const auto t0 = target[0];                                         // y = 0 m
  const double per_metre_y = (t0.second - pixels(a1)[0].second) / 2.0;
  EXPECT_NEAR(per_metre_x, per_metre_y, 1e-6 * per_metre_x);
  EXPECT_EQ(zoo::cli::slot_initials(3, true), "3");
}
