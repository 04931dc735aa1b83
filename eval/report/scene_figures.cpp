#include "scene_figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <zoo/slots.h>

namespace zoo::cli {
namespace {

const svg::Style kOtherHistory{"#999999", "none", 1.5, 1.0, ""};
const svg::Style kOtherFuture{"#999999", "none", 1.0, 1.0, "4 3"};
const svg::Style kTargetHistory{"#000000", "none", 2.0, 1.0, ""};
const svg::Style kTruth{"#000000", "none", 2.0, 1.0, "6 3"};

// The data range of a scene: every point drawn, padded; y at least 8 m tall.
struct Range {
  double x0 = std::numeric_limits<double>::max(), x1 = std::numeric_limits<double>::lowest();
  double y0 = x0, y1 = x1;
  void add(const svg::Points& points) {
    for (const auto& [x, y] : points) {
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  // Widens y to the lane lines within `margin` of what is there, so that
  // the lanes the vehicles drive in are drawn whole.
  void add_lanes(const std::vector<SceneLane>& lanes, double margin) {
    if (y0 > y1) return;
    const double low = y0 - margin, high = y1 + margin;
    for (const SceneLane& lane : lanes)
      for (const auto& [x, y] : lane.points)
        if (y >= low && y <= high) y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  void finish() {
    if (x0 > x1) x0 = -10, x1 = 10, y0 = -4, y1 = 4;
    const double px = std::max(5.0, 0.03 * (x1 - x0));
    x0 -= px, x1 += px;
    const double mid = (y0 + y1) / 2, half = std::max(4.0, (y1 - y0) / 2 + 1.0);
    y0 = mid - half, y1 = mid + half;
  }
  // At one scale on both axes, padded by 0.5 m, for a panel `width` pixels
  // wide whose height stays within [low, high]: widens the shorter side so
  // that a metre is as long across as up. Returns the panel's height.
  double finish_equal(double width, double low, double high) {
    if (x0 > x1) x0 = -2, x1 = 2, y0 = -2, y1 = 2;
    x0 -= 0.5, x1 += 0.5, y0 -= 0.5, y1 += 0.5;
    const double height = std::clamp(width * (y1 - y0) / (x1 - x0), low, high);
    const double dx = std::max(x1 - x0, (y1 - y0) * width / height);
    const double dy = dx * height / width;
    const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    x0 = cx - dx / 2, x1 = cx + dx / 2, y0 = cy - dy / 2, y1 = cy + dy / 2;
    return height;
  }
};

Range scene_range(const Scene& scene, bool with_predictions) {
  Range r;
  for (const SceneAgent& a : scene.agents) {
    r.add(a.history);
    r.add(a.future);
  }
  if (with_predictions) {
    for (const SceneRun& run : scene.runs) {
      r.add(run.point);
      for (const auto& m : run.modes)
        r.add(m);
      for (const auto& s : run.samples)
        r.add(s);
    }
  }
  r.add_lanes(scene.lanes, 3.0);
  return r;
}

svg::Points to_pixels(const svg::Frame& f, const svg::Points& points) {
  svg::Points out;
  for (const auto& [x, y] : points)
    out.emplace_back(f.px(x), f.py(y));
  return out;
}

// A panel's frame and axes; returns the frame.
svg::Frame panel(svg::Document& doc, double top, double width, double height, const Range& r,
                 const std::string& title, bool nearest) {
  svg::Frame f{60, top + 22, width, height, r.x0, r.x1, r.y0, r.y1};
  doc.text(f.left, top + 14, title, 12, "start", 0, true);
  const double stretch = (width / (r.x1 - r.x0)) / (height / (r.y1 - r.y0));
  if (nearest)
    svg::draw_axes(doc, f, svg::nice_ticks(r.x0, r.x1, 8), svg::nice_ticks(r.y0, r.y1, 6), "x (m)",
                   "y (m)");
  else
    svg::draw_axes(doc, f, svg::nice_ticks(r.x0, r.x1, 8), svg::nice_ticks(r.y0, r.y1, 4),
                   "longitudinal x (m)", fmt::format("lateral y (m, x{:.0f})", 1 / stretch));
  return f;
}

// A scene's range and its panels' height: lanes stretched, or one scale.
double finish_range(Range& r, bool nearest, double width) {
  if (nearest) return r.finish_equal(width, 200, 480);
  r.finish();
  return 150;
}

// The lane lines inside the panel (points clamped to its x range): road
// edges solid, markings dashed, centre lines dotted and faint.
void draw_lanes(svg::Document& doc, const svg::Frame& f, const std::vector<SceneLane>& lanes) {
  static const svg::Style kStyles[kNumLaneTypes] = {{"#bbbbbb", "none", 0.8, 1.0, "1 3"},
                                                    {"#888888", "none", 1.0, 1.0, "8 6"},
                                                    {"#555555", "none", 1.5, 1.0, ""}};
  if (lanes.empty()) return;
  doc.begin_group("road", "lane lines");
  for (const SceneLane& lane : lanes) {
    svg::Points inside;
    for (const auto& [x, y] : lane.points)
      if (y >= f.y0 && y <= f.y1) inside.emplace_back(std::clamp(x, f.x0, f.x1), y);
    if (inside.size() < 2) continue;
    doc.polyline(to_pixels(f, inside), kStyles[std::clamp(lane.type, 0, kNumLaneTypes - 1)]);
  }
  doc.end_group();
}

// The slot's name in the lane layout ("left-preceding"); "agent N" in the
// nearest layout and past the nine lane slots.
std::string slot_title(int slot, bool nearest) {
  if (slot == 0) return "target";
  return !nearest && slot >= 0 && slot < kNumSlots
             ? std::string(kSlotNames[static_cast<std::size_t>(slot)])
             : "agent " + std::to_string(slot);
}

void draw_agents(svg::Document& doc, const svg::Frame& f, const std::vector<SceneAgent>& agents,
                 bool nearest) {
  for (const SceneAgent& a : agents) {
    const bool target = a.slot == 0;
    doc.begin_group(target ? "target" : "agent", slot_title(a.slot, nearest));
    doc.polyline(to_pixels(f, a.history), target ? kTargetHistory : kOtherHistory);
    doc.polyline(to_pixels(f, a.future), target ? kTruth : kOtherFuture);
    if (!a.history.empty()) {
      const auto [x, y] = a.history.back();
      doc.rect(f.px(x) - 6, f.py(y) - 3.5, 12, 7,
               {"#333333", target ? "#000000" : "#ffffff", 1.0, 1.0, ""},
               slot_title(a.slot, nearest));
      doc.text(f.px(x), f.py(y) - 6, slot_initials(a.slot, nearest), 9, "middle");
    }
    doc.end_group();
  }
}

// Andrew's monotone chain: the convex hull, counter-clockwise.
svg::Points convex_hull(svg::Points p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a.first - o.first) * (b.second - o.second) -
           (a.second - o.second) * (b.first - o.first);
  };
  svg::Points hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0)
      --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i]) <= 0)
      --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

// The hull of circles of radius r (pixels) around each member: a rounded polygon.
svg::Points hyperedge_outline(const svg::Points& members, double r) {
  svg::Points around;
  for (const auto& [x, y] : members)
    for (int k = 0; k < 12; ++k) {
      const double a = k * M_PI / 6;
      around.emplace_back(x + r * std::cos(a), y + r * std::sin(a));
    }
  return convex_hull(around);
}

// A heat map with row and column labels; `diverging`: values in [-1, 1].
void heat_map(svg::Document& doc, double left, double top, double cell, const std::string& title,
              const std::vector<std::vector<double>>& values,
              const std::vector<std::string>& row_labels,
              const std::vector<std::string>& column_labels, bool diverging) {
  doc.begin_group("heatmap", title);
  doc.text(left, top - 30, title, 12, "start", 0, true);
  for (std::size_t c = 0; c < column_labels.size(); ++c)  // slanted, so that many fit
    doc.text(left + cell * (c + 0.5) - 2, top - 4, column_labels[c], 8, "start", -60);
  for (std::size_t r = 0; r < values.size(); ++r) {
    doc.text(left - 4, top + cell * (r + 0.5) + 3, row_labels[r], 9, "end");
    for (std::size_t c = 0; c < values[r].size(); ++c) {
      const double v = values[r][c];
      const std::string fill = diverging ? svg::diverging(v) : svg::heat(v);
      doc.rect(left + cell * c, top + cell * r, cell, cell, {"#ffffff", fill, 0.5, 1.0, ""},
               fmt::format("{}, {}: {:.3f}", row_labels[r], column_labels[c], v));
    }
  }
  doc.end_group();
}

}  // namespace

std::string slot_initials(int slot, bool nearest) {
  if (nearest) return slot == 0 ? "T" : std::to_string(slot);
  std::string initials;
  bool start = true;
  for (char c : slot_title(slot, false)) {
    if (start) initials += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    start = c == '-';
  }
  return initials;
}

std::string scene_figure(const Scene& scene) {
  const double width = 640;
  Range r = scene_range(scene, true);
  const double height = finish_range(r, scene.nearest, width), step = height + 70;
  const std::size_t panels = std::max<std::size_t>(1, scene.runs.size());
  svg::Document doc(900, 40 + step * static_cast<double>(panels));
  doc.text(450, 20, scene.title, 14, "middle", 0, true);
  for (std::size_t p = 0; p < panels; ++p) {
    const SceneRun* run = p < scene.runs.size() ? &scene.runs[p] : nullptr;
    svg::Frame f = panel(doc, 30 + step * static_cast<double>(p), width, height, r,
                         run ? run->name : "ground truth", scene.nearest);
    draw_lanes(doc, f, scene.lanes);
    draw_agents(doc, f, scene.agents, scene.nearest);
    std::vector<std::pair<std::string, svg::Style>> legend = {
        {"target history", kTargetHistory},
        {"ground truth", kTruth},
        {scene.nearest ? "other agents" : "other vehicles", kOtherHistory}};
    if (!scene.lanes.empty())
      legend.emplace_back("lane marking", svg::Style{"#888888", "none", 1.0, 1.0, "8 6"});
    if (run) {
      if (!run->samples.empty()) {
        const svg::Style style{"#009E73", "none", 1.0, 0.35, ""};
        doc.begin_group("samples", run->name);
        for (const auto& s : run->samples)
          doc.polyline(to_pixels(f, s), style);
        doc.end_group();
        legend.emplace_back(fmt::format("{} samples", run->samples.size()), style);
      }
      for (std::size_t m = 0; m < run->modes.size(); ++m) {
        const double prob = m < run->mode_prob.size() ? run->mode_prob[m] : 0.0;
        const std::string label = run->modes.size() == 3 ? std::string(kManeuverNames.at(m))
                                                         : fmt::format("mode {}", m + 1);
        const svg::Style style{svg::colour(m + 1), "none", 1.5, 0.35 + 0.65 * prob, "2 2"};
        doc.begin_group("mode", label);
        const svg::Points pixels = to_pixels(f, run->modes[m]);
        doc.polyline(pixels, style);
        if (!pixels.empty())
          doc.text(pixels.back().first + 4, pixels.back().second + 3,
                   fmt::format("{} {:.2f}", label, prob), 9);
        doc.end_group();
        legend.emplace_back(fmt::format("{} (p {:.2f})", label, prob), style);
      }
      const svg::Style point{"#0072B2", "none", 2.5, 1.0, ""};
      doc.begin_group("point", run->name);
      doc.polyline(to_pixels(f, run->point), point);
      doc.end_group();
      legend.emplace_back("point prediction", point);
    }
    svg::draw_legend(doc, f.left + f.width + 16, f.top, legend);
  }
  return doc.str();
}

std::string hypergraph_figure(const Scene& scene, const SceneHypergraph& g) {
  const std::size_t scales = g.hyperedges.size();
  const double width = 520;
  // Positions of the nodes: each agent's last observed point.
  std::vector<std::pair<double, double>> at(g.nodes.size(), {0.0, 0.0});
  Scene agents_only{scene.title, {}, {}, {}, scene.nearest};
  for (std::size_t v = 0; v < g.nodes.size(); ++v)
    for (const SceneAgent& a : scene.agents)
      if (a.slot == g.nodes[v] && !a.history.empty()) at[v] = a.history.back();
  for (const SceneAgent& a : scene.agents)
    agents_only.agents.push_back({a.slot, a.history, {}});
  Range r = scene_range(agents_only, false);
  double height = 130;  // a hypergraph's panels are smaller than a scene's
  if (scene.nearest)
    height = r.finish_equal(width, 130, 300);
  else
    r.finish();
  const double step = height + 62;

  std::vector<std::string> labels;
  for (int slot : g.nodes)
    labels.push_back(slot_initials(slot, scene.nearest));
  std::vector<std::string> edge_labels;
  std::vector<std::vector<double>> incidence(g.nodes.size());
  for (std::size_t s = 0; s < scales; ++s)
    for (std::size_t e = 0; e < g.hyperedges[s].size(); ++e) {
      edge_labels.push_back(fmt::format("{}.{}", s, e + 1));
      for (std::size_t v = 0; v < g.nodes.size(); ++v) {
        const auto& members = g.hyperedges[s][e];
        incidence[v].push_back(std::find(members.begin(), members.end(), static_cast<int>(v)) !=
                               members.end());
      }
    }
  const double cell_a = std::min(24.0, 260.0 / std::max<std::size_t>(1, g.nodes.size()));
  const double cell_i = std::min(18.0, 300.0 / std::max<std::size_t>(1, edge_labels.size()));
  const double affinity_height = 60 + cell_a * g.nodes.size();
  const double page_height = std::max(40 + step * static_cast<double>(scales),
                                      affinity_height + 90 + cell_i * g.nodes.size() + 40);
  svg::Document doc(1000, page_height);
  doc.text(500, 20, fmt::format("{}: {} hypergraph", scene.title, g.run), 14, "middle", 0, true);
  for (std::size_t s = 0; s < scales; ++s) {
    const int J = s < g.group_sizes.size() ? g.group_sizes[s] : 0;
    svg::Frame f = panel(doc, 30 + step * static_cast<double>(s), width, height, r,
                         fmt::format("scale {}: groups of J = {}{} ({} distinct hyperedges)", s, J,
                                     s == 0 ? " (pairwise)" : "", g.hyperedges[s].size()),
                         scene.nearest);
    for (std::size_t e = 0; e < g.hyperedges[s].size(); ++e) {
      svg::Points members;
      for (int v : g.hyperedges[s][e])
        members.emplace_back(f.px(at[v].first), f.py(at[v].second));
      std::string names;
      for (int v : g.hyperedges[s][e])
        names += (names.empty() ? "" : " ") + labels[v];
      doc.begin_group("hyperedge", fmt::format("{}: {}", s, names));
      const std::string c = svg::colour(e);
      doc.polygon(hyperedge_outline(members, 9 + 2.5 * static_cast<double>(e % 4)),
                  {c, c, 1.2, 0.25, ""});
      doc.end_group();
    }
    draw_agents(doc, f, agents_only.agents, scene.nearest);
  }
  const double left = 60 + width + 150;
  double lo = 1, hi = -1;
  for (const auto& row : g.affinity)
    for (double a : row)
      lo = std::min(lo, a), hi = std::max(hi, a);
  heat_map(doc, left, 80, cell_a,
           lo <= hi ? fmt::format("affinity (cosine, {:.2f} .. {:.2f})", lo, hi) : "affinity",
           g.affinity, labels, labels, true);
  heat_map(doc, left, affinity_height + 90, cell_i, "incidence (node x hyperedge scale.k)",
           incidence, labels, edge_labels, false);
  return doc.str();
}

}  // namespace zoo::cli
