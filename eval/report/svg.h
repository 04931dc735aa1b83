#pragma once
// A small SVG writer for zoo's figures (report plots, scenes, hypergraphs):
// shapes, text and groups into one standalone document that any browser
// opens, plus plot frames with axes, ticks and legends. Chosen over a
// plotting tool so that figures need nothing beyond zoo itself.
#include <string>
#include <utility>
#include <vector>

namespace zoo::cli::svg {

using Points = std::vector<std::pair<double, double>>;

struct Style {
  std::string stroke = "none";
  std::string fill = "none";
  double width = 1.0;
  double opacity = 1.0;  // of the whole shape
  std::string dash;      // stroke-dasharray, "" = solid
};

class Document {
 public:
  Document(double width, double height);
  void line(double x1, double y1, double x2, double y2, const Style& style);
  void polyline(const Points& points, const Style& style);
  void polygon(const Points& points, const Style& style);
  void circle(double cx, double cy, double r, const Style& style);
  void rect(double x, double y, double w, double h, const Style& style,
            const std::string& title = {});
  // anchor: "start", "middle" or "end"; rotate in degrees about (x, y).
  void text(double x, double y, const std::string& text, double size = 12,
            const std::string& anchor = "start", double rotate = 0, bool bold = false);
  // <g class="..." data-name="...">; data-name (if given) names a series.
  void begin_group(const std::string& css_class, const std::string& name = {});
  void end_group();
  std::string str() const;  // the whole document; throws if a group is open

 private:
  double width_, height_;
  std::string body_;
  int open_ = 0;
};

// Text escaped for XML content and attribute values.
std::string escape(const std::string& text);

// Series colour i of a colour-blind-safe palette (Okabe-Ito), cycling.
std::string colour(std::size_t i);

// A heat-map colour for v in [0, 1] (white -> dark blue).
std::string heat(double v);

// A diverging colour for v in [-1, 1] (red -> white -> blue).
std::string diverging(double v);

// About `count` round tick values (1, 2, 2.5 or 5 x 10^k steps), the first at
// or below lo, the last at or above hi.
std::vector<double> nice_ticks(double lo, double hi, int count = 5);

// A tick label without trailing zeros ("2", "2.5", "0.25").
std::string tick_label(double value);

// A plot area on the page and the data range it shows.
struct Frame {
  double left, top, width, height;  // pixels
  double x0, x1, y0, y1;            // data at the left/right and bottom/top edges
  double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
  double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

// Axes with ticks, grid lines and labels around `frame` (ticks within its range).
void draw_axes(Document& doc, const Frame& frame, const std::vector<double>& x_ticks,
               const std::vector<double>& y_ticks, const std::string& x_label,
               const std::string& y_label);

// A legend box, one row per (name, style) with a line sample, its top-left at (x, y).
void draw_legend(Document& doc, double x, double y,
                 const std::vector<std::pair<std::string, Style>>& rows);

}  // namespace zoo::cli::svg
