#include "svg.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <zoo/error.h>

namespace zoo::cli::svg {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) throw Error("svg: a coordinate is not finite");
  return fmt::format("{:.2f}", v);
}

std::string style_attributes(const Style& s) {
  std::string a = fmt::format(R"( stroke="{}" fill="{}")", s.stroke, s.fill);
  if (s.stroke != "none") a += fmt::format(R"( stroke-width="{}")", num(s.width));
  if (s.opacity < 1) a += fmt::format(R"( opacity="{:.3f}")", s.opacity);
  if (!s.dash.empty()) a += fmt::format(R"( stroke-dasharray="{}")", s.dash);
  return a;
}

std::string points_text(const Points& points) {
  std::string p;
  for (const auto& [x, y] : points)
    p += (p.empty() ? "" : " ") + num(x) + "," + num(y);
  return p;
}

}  // namespace

Document::Document(double width, double height) : width_(width), height_(height) {}

void Document::line(double x1, double y1, double x2, double y2, const Style& s) {
  body_ += fmt::format(R"(<line x1="{}" y1="{}" x2="{}" y2="{}"{}/>)", num(x1), num(y1), num(x2),
                       num(y2), style_attributes(s)) +
           "\n";
}

void Document::polyline(const Points& points, const Style& s) {
  if (points.empty()) return;
  body_ +=
      fmt::format(R"(<polyline points="{}"{}/>)", points_text(points), style_attributes(s)) + "\n";
}

void Document::polygon(const Points& points, const Style& s) {
  if (points.empty()) return;
  body_ +=
      fmt::format(R"(<polygon points="{}"{}/>)", points_text(points), style_attributes(s)) + "\n";
}

void Document::circle(double cx, double cy, double r, const Style& s) {
  body_ += fmt::format(R"(<circle cx="{}" cy="{}" r="{}"{}/>)", num(cx), num(cy), num(r),
                       style_attributes(s)) +
           "\n";
}

void Document::rect(double x, double y, double w, double h, const Style& s,
                    const std::string& title) {
  const std::string open =
      fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}"{})", num(x), num(y),
                  num(std::max(0.0, w)), num(std::max(0.0, h)), style_attributes(s));
  body_ += title.empty() ? open + "/>\n" : open + "><title>" + escape(title) + "</title></rect>\n";
}

void Document::text(double x, double y, const std::string& t, double size,
                    const std::string& anchor, double rotate, bool bold) {
  std::string transform =
      rotate != 0 ? fmt::format(" transform=\"rotate({} {} {})\"", num(rotate), num(x), num(y))
                  : "";
  body_ += fmt::format(R"(<text x="{}" y="{}" font-size="{}" text-anchor="{}"{}{}>{}</text>)",
                       num(x), num(y), num(size), anchor, bold ? R"( font-weight="bold")" : "",
                       transform, escape(t)) +
           "\n";
}

void Document::begin_group(const std::string& css_class, const std::string& name) {
  body_ += fmt::format(R"(<g class="{}")", escape(css_class)) +
           (name.empty() ? "" : fmt::format(R"( data-name="{}")", escape(name))) + ">\n";
  ++open_;
}

void Document::end_group() {
  if (open_ == 0) throw Error("svg: end_group without begin_group");
  body_ += "</g>\n";
  --open_;
}

std::string Document::str() const {
  if (open_ != 0) throw Error("svg: a group is still open");
  return fmt::format(
             R"(<?xml version="1.0" encoding="UTF-8"?>)"
             "\n"
             R"(<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}" font-family="sans-serif">)"
             "\n"
             R"(<rect x="0" y="0" width="{0}" height="{1}" fill="white"/>)"
             "\n",
             num(width_), num(height_)) +
         body_ + "</svg>\n";
}

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string colour(std::size_t i) {
  static const char* palette[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                  "#E69F00", "#56B4E9", "#000000", "#F0E442"};
  return palette[i % 8];
}

std::string heat(double v) {
  v = std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 1.0);
  auto mix = [v](int a, int b) { return static_cast<int>(std::lround(a + (b - a) * v)); };
  return fmt::format("#{:02x}{:02x}{:02x}", mix(255, 8), mix(255, 48), mix(255, 107));
}

std::string diverging(double v) {
  v = std::clamp(std::isfinite(v) ? v : 0.0, -1.0, 1.0);
  if (v >= 0) return heat(v);
  const double t = -v;
  auto mix = [t](int a, int b) { return static_cast<int>(std::lround(a + (b - a) * t)); };
  return fmt::format("#{:02x}{:02x}{:02x}", mix(255, 103), mix(255, 0), mix(255, 13));
}

std::vector<double> nice_ticks(double lo, double hi, int count) {
  if (!(hi > lo)) hi = lo + 1;
  const double raw = (hi - lo) / std::max(1, count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude * 10;
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  // From the last tick at or below lo to the first at or above hi.
  const auto first = static_cast<int64_t>(std::floor(lo / step + 1e-9));
  const auto last = static_cast<int64_t>(std::ceil(hi / step - 1e-9));
  std::vector<double> ticks;
  for (int64_t k = first; k <= last; ++k)
    ticks.push_back(static_cast<double>(k) * step);
  return ticks;
}

std::string tick_label(double value) {
  std::string s = fmt::format("{:.3f}", value);
  while (s.back() == '0')
    s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

void draw_axes(Document& doc, const Frame& f, const std::vector<double>& x_ticks,
               const std::vector<double>& y_ticks, const std::string& x_label,
               const std::string& y_label) {
  const Style grid{"#dddddd", "none", 1.0, 1.0, ""};
  const Style axis{"#333333", "none", 1.0, 1.0, ""};
  doc.begin_group("axes");
  for (double x : x_ticks) {
    if (x < std::min(f.x0, f.x1) || x > std::max(f.x0, f.x1)) continue;
    doc.line(f.px(x), f.top, f.px(x), f.top + f.height, grid);
    doc.text(f.px(x), f.top + f.height + 16, tick_label(x), 11, "middle");
  }
  for (double y : y_ticks) {
    if (y < std::min(f.y0, f.y1) || y > std::max(f.y0, f.y1)) continue;
    doc.line(f.left, f.py(y), f.left + f.width, f.py(y), grid);
    doc.text(f.left - 6, f.py(y) + 4, tick_label(y), 11, "end");
  }
  doc.rect(f.left, f.top, f.width, f.height, axis);
  doc.text(f.left + f.width / 2, f.top + f.height + 34, x_label, 12, "middle");
  doc.text(f.left - 42, f.top + f.height / 2, y_label, 12, "middle", -90);
  doc.end_group();
}

void draw_legend(Document& doc, double x, double y,
                 const std::vector<std::pair<std::string, Style>>& rows) {
  if (rows.empty()) return;
  std::size_t longest = 0;
  for (const auto& [name, style] : rows)
    longest = std::max(longest, name.size());
  const double w = 40 + 7.0 * static_cast<double>(longest), h = 8 + 18.0 * rows.size();
  doc.begin_group("legend");
  doc.rect(x, y, w, h, {"#999999", "white", 1.0, 0.9, ""});
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double cy = y + 14 + 18.0 * static_cast<double>(i);
    Style sample = rows[i].second;
    if (sample.stroke == "none") sample.stroke = sample.fill;
    sample.width = std::max(2.0, sample.width);
    doc.line(x + 6, cy - 4, x + 28, cy - 4, sample);
    doc.text(x + 34, cy, rows[i].first, 11);
  }
  doc.end_group();
}

}  // namespace zoo::cli::svg
