#include "report_figures.h"

#include <fmt/format.h>

#include <algorithm>

#include "report_training.h"
#include "svg.h"

namespace zoo::cli {
namespace {

constexpr double kWidth = 680, kHeight = 420;

std::string tick_label_seconds(double seconds) {
  return svg::tick_label(seconds) + " s";
}

struct Axes {
  svg::Frame frame;
  std::vector<double> y_ticks;
};

// A frame for y in [0, max] (rounded up to a tick) and the title above it.
Axes start_plot(svg::Document& doc, const std::string& title, const std::string& subtitle,
                double x0, double x1, double y_max) {
  std::vector<double> ticks = svg::nice_ticks(0, y_max > 0 ? y_max : 1, 6);
  Axes a{{70, 50, 430, 300, x0, x1, 0, ticks.back()}, ticks};
  doc.text(kWidth / 2, 22, title, 14, "middle", 0, true);
  doc.text(kWidth / 2, 38, subtitle, 11, "middle");
  return a;
}

std::string subtitle(const Manifest& m, const std::vector<Column>& columns) {
  const RunMetrics& first = columns.front().first();
  return fmt::format(
      "{}, split {}, {} windows, {}{}", m.dataset, first.json.at("split", first.source).string,
      cell(lookup(first, {"windows"}), "{:.0f}"),
      m.profile.empty() ? "no profile" : "profile " + m.profile,
      m.seeds.size() > 1 ? fmt::format(", mean ± std over {} seeds", m.seeds.size()) : "");
}

svg::Style series_style(std::size_t i) {
  return {svg::colour(i), "none", 2.0, 1.0, i >= 8 ? "6 3" : ""};
}

// RMSE against horizon (s), one line per column, error bars over seeds.
std::string rmse_figure(const Manifest& m, const std::vector<Column>& columns,
                        const Section& section, const std::vector<std::string>& horizons) {
  std::vector<std::string> prefix;
  if (!section.group.empty()) prefix.push_back(section.group);
  prefix.push_back("rmse");
  auto key = [&](const std::string& h) {
    std::vector<std::string> k = prefix;
    k.push_back(h);
    return k;
  };
  double y_max = 0, x_max = 0;
  for (const std::string& h : horizons) {
    x_max = std::max(x_max, std::stoi(h) / m.frame_rate);
    for (const Column& c : columns)
      if (auto s = lookup(c, key(h)); s && s->mean == s->mean)
        y_max = std::max(y_max, s->mean + s->std);
  }
  svg::Document doc(kWidth, kHeight);
  Axes a = start_plot(doc, section.title, subtitle(m, columns), 0, x_max, y_max);
  svg::draw_axes(doc, a.frame, svg::nice_ticks(0, x_max, 5), a.y_ticks, "horizon (s)", "RMSE (m)");
  std::vector<std::pair<std::string, svg::Style>> legend;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const svg::Style style = series_style(i);
    doc.begin_group("series", columns[i].name);
    svg::Points line;
    for (const std::string& h : horizons) {
      std::optional<Stat> s = lookup(columns[i], key(h));
      if (!s || s->mean != s->mean) continue;
      const double x = a.frame.px(std::stoi(h) / m.frame_rate), y = a.frame.py(s->mean);
      line.emplace_back(x, y);
      if (s->n > 1)
        doc.line(x, a.frame.py(s->mean - s->std), x, a.frame.py(s->mean + s->std),
                 {style.stroke, "none", 1.0, 1.0, ""});
    }
    doc.polyline(line, style);
    for (const auto& [x, y] : line)
      doc.circle(x, y, 3, {"none", style.stroke, 1.0, 1.0, ""});
    doc.end_group();
    legend.emplace_back(columns[i].name, style);
  }
  svg::draw_legend(doc, a.frame.left + a.frame.width + 16, a.frame.top, legend);
  return doc.str();
}

// Lateral point RMSE: at each horizon one bar per column.
std::string lateral_bars(const Manifest& m, const std::vector<Column>& columns,
                         const std::vector<std::string>& horizons) {
  double y_max = 0;
  for (const std::string& h : horizons)
    for (const Column& c : columns)
      if (auto s = lookup(c, {"rmse_lat", h}); s && s->mean == s->mean)
        y_max = std::max(y_max, s->mean + s->std);
  svg::Document doc(kWidth, kHeight);
  const double groups = static_cast<double>(horizons.size());
  Axes a =
      start_plot(doc, "Lateral RMSE (m), point prediction", subtitle(m, columns), 0, groups, y_max);
  svg::draw_axes(doc, a.frame, {}, a.y_ticks, "horizon (s)", "lateral RMSE (m)");
  const double group_width = a.frame.width / groups;
  const double bar = group_width * 0.8 / static_cast<double>(columns.size());
  for (std::size_t g = 0; g < horizons.size(); ++g)
    doc.text(a.frame.left + group_width * (g + 0.5), a.frame.top + a.frame.height + 16,
             tick_label_seconds(std::stoi(horizons[g]) / m.frame_rate), 11, "middle");
  std::vector<std::pair<std::string, svg::Style>> legend;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const std::string fill = svg::colour(i);
    doc.begin_group("series", columns[i].name);
    for (std::size_t g = 0; g < horizons.size(); ++g) {
      std::optional<Stat> s = lookup(columns[i], {"rmse_lat", horizons[g]});
      if (!s || s->mean != s->mean) continue;
      const double x = a.frame.left + group_width * (g + 0.1) + bar * static_cast<double>(i);
      const double top = a.frame.py(s->mean);
      doc.rect(x, top, bar * 0.92, a.frame.py(0) - top, {"none", fill, 1.0, 1.0, ""},
               fmt::format("{} at {}: {}", columns[i].name,
                           tick_label_seconds(std::stoi(horizons[g]) / m.frame_rate), cell(s)));
      if (s->n > 1) {
        const double cx = x + bar * 0.46;
        doc.line(cx, a.frame.py(s->mean - s->std), cx, a.frame.py(s->mean + s->std),
                 {"#333333", "none", 1.0, 1.0, ""});
      }
    }
    doc.end_group();
    legend.emplace_back(columns[i].name, svg::Style{fill, fill, 6.0, 1.0, ""});
  }
  svg::draw_legend(doc, a.frame.left + a.frame.width + 16, a.frame.top, legend);
  return doc.str();
}

}  // namespace

std::vector<std::pair<std::string, std::string>> report_figures(
    const Manifest& m, const std::vector<Column>& columns) {
  std::vector<std::pair<std::string, std::string>> figures;
  if (columns.empty()) return figures;
  for (const Section& s : report_sections()) {
    std::vector<std::string> horizons = horizons_of(columns, s.group);
    if (horizons.empty()) continue;
    figures.emplace_back("rmse-" + s.protocol + ".svg", rmse_figure(m, columns, s, horizons));
  }
  std::vector<std::string> horizons = horizons_of(columns, "");
  if (!horizons.empty())
    figures.emplace_back("lateral-rmse.svg", lateral_bars(m, columns, horizons));
  if (std::string curves = learning_curves_figure(m, columns); !curves.empty())
    figures.emplace_back("learning-curves.svg", curves);
  return figures;
}

}  // namespace zoo::cli
