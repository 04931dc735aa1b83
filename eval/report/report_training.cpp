#include "report_training.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "svg.h"

namespace zoo::cli {

namespace {

const JsonValue* training_of(const RunMetrics& r) {
  return r.json.has("training") ? &r.json.object.at("training") : nullptr;
}

struct Curve {
  std::vector<double> epoch, train, val;
};

Curve curve_of(const RunMetrics& r) {
  Curve c;
  const JsonValue* t = training_of(r);
  if (!t || !t->has("curve")) return c;
  for (const JsonValue& p : t->object.at("curve").array) {
    c.epoch.push_back(p.at("epoch", r.source).as_number(r.source));
    c.train.push_back(p.at("train", r.source).as_number(r.source));
    c.val.push_back(p.at("val", r.source).as_number(r.source));
  }
  return c;
}

}  // namespace

std::optional<double> recent_fall(const std::vector<double>& val, int window) {
  const auto n = static_cast<int>(val.size());
  if (n <= window || std::any_of(val.begin(), val.end(), [](double v) { return std::isnan(v); }))
    return std::nullopt;
  const double before = *std::min_element(val.begin(), val.end() - window);
  const double best = std::min(before, *std::min_element(val.end() - window, val.end()));
  const double fall = val.front() - best;
  if (!(fall > 0)) return 0.0;  // never fell below the first epoch: nothing to gain
  return (before - best) / fall;
}

std::string convergence_cell(const RunMetrics& r) {
  const JsonValue* t = training_of(r);
  if (!t) return "";
  if (t->at("stopped_early", r.source).boolean) return "yes (early stopping)";
  const std::optional<double> fall = recent_fall(curve_of(r).val, kConvergenceWindow);
  if (!fall) return "not known (too few epochs or no validation)";
  if (*fall < kConvergenceFall)
    return fmt::format("yes (plateau: {:.1f} % in the last {})", 100 * *fall, kConvergenceWindow);
  return fmt::format("**no: still falling ({:.1f} % in the last {}); raise epochs**", 100 * *fall,
                     kConvergenceWindow);
}

std::string smoke_test_sentence(const std::vector<Column>& columns) {
  std::string names;
  for (const Column& c : columns) {
    const JsonValue* t = training_of(c.first());
    if (t && t->has("smoke_test") && t->object.at("smoke_test").boolean)
      names += (names.empty() ? "`" : ", `") + c.name + "`";
  }
  if (names.empty()) return "";
  return fmt::format(
      "**Smoke tests, not results: {}.** Their configs mark this training as too short for its "
      "scores to mean anything about the model (a quick profile that does not beat constant "
      "velocity); `--profile paper` trains them fully.\n\n",
      names);
}

std::string training_markdown(const std::vector<Column>& columns) {
  std::ostringstream md;
  bool any = false;
  for (const Column& c : columns) {
    const RunMetrics& r = c.first();
    const JsonValue* t = training_of(r);
    if (!t) continue;
    if (!any)
      md << "\n\n## Training: how far each run trained\n\nThe evaluated checkpoint is the best "
            "epoch's (lowest validation loss). Early stopping ends a run after `patience` epochs "
            "without an improvement of more than `min_delta`; the learning curves are in "
            "learning-curves.svg. Converged: early stopping ended the run, or the last 5 epochs "
            "lowered the best validation loss by less than 1 % of its fall since epoch 1 (a run "
            "still falling at its maximum epochs needs more of them).\n\n| run | epochs run | "
            "best epoch | ended by | patience, min_delta | converged |\n"
            "|---|---|---|---|---|---|\n";
    any = true;
    auto number = [&](const char* key) { return t->at(key, r.source).as_number(r.source); };
    const bool early = t->at("stopped_early", r.source).boolean;
    const double best = number("best_epoch");
    md << fmt::format("| {} | {:.0f} of at most {:.0f} | {} | {} | {} | {} |\n", c.name,
                      number("epochs"), number("max_epochs"),
                      best > 0 ? fmt::format("{:.0f}", best) : "not recorded",
                      early ? "early stopping" : "the maximum epochs",
                      number("patience") > 0
                          ? fmt::format("{:.0f}, {:g}", number("patience"), number("min_delta"))
                          : "off",
                      convergence_cell(r));
  }
  return md.str();
}

std::string learning_curves_figure(const Manifest& m, const std::vector<Column>& columns) {
  std::vector<std::pair<const Column*, Curve>> panels;
  for (const Column& c : columns)
    if (Curve curve = curve_of(c.first()); !curve.epoch.empty()) panels.emplace_back(&c, curve);
  if (panels.empty()) return "";
  const int per_row = 3;
  const double pw = 300, ph = 210;
  const int rows = static_cast<int>((panels.size() + per_row - 1) / per_row);
  svg::Document doc(per_row * pw + 20, rows * ph + 70);
  doc.text((per_row * pw + 20) / 2, 22, "Learning curves: total loss per epoch", 14, "middle", 0,
           true);
  doc.text((per_row * pw + 20) / 2, 38,
           fmt::format("{}; solid: training, dashed: validation; dot: the best epoch (the "
                       "evaluated checkpoint)",
                       m.dataset),
           11, "middle");
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const auto& [column, c] = panels[i];
    double lo = INFINITY, hi = -INFINITY;
    for (const std::vector<double>* v : {&c.train, &c.val})
      for (double x : *v)
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    if (!(hi > lo)) hi = lo + 1;
    const std::vector<double> y_ticks = svg::nice_ticks(lo, hi, 4);
    const double x_max = std::max(2.0, c.epoch.back());
    const std::vector<double> x_ticks = svg::nice_ticks(1, x_max, 4);
    const double left = 20 + static_cast<double>(i % per_row) * pw + 55;
    const double top = 60 + static_cast<double>(i / per_row) * ph + 18;
    svg::Frame f{
        left,          top, pw - 75, ph - 60, x_ticks.front(), x_ticks.back(), y_ticks.front(),
        y_ticks.back()};
    doc.begin_group("panel", column->name);
    doc.text(left + f.width / 2, top - 6, column->name, 12, "middle", 0, true);
    svg::draw_axes(doc, f, x_ticks, y_ticks, "epoch", "loss");
    const std::string colour = svg::colour(i);
    for (const auto& [values, dash] :
         {std::pair{&c.train, std::string()}, std::pair{&c.val, std::string("5 3")}}) {
      svg::Points line;
      for (std::size_t e = 0; e < c.epoch.size(); ++e)
        if (std::isfinite((*values)[e])) line.emplace_back(f.px(c.epoch[e]), f.py((*values)[e]));
      if (line.size() > 1) doc.polyline(line, {colour, "none", 1.8, 1.0, dash});
      if (line.size() == 1)
        doc.circle(line[0].first, line[0].second, 2, {"none", colour, 1, 1, ""});
    }
    const JsonValue* t = training_of(column->first());
    const double best =
        t->at("best_epoch", column->first().source).as_number(column->first().source);
    for (std::size_t e = 0; e < c.epoch.size(); ++e) {
      const double y = std::isfinite(c.val[e]) ? c.val[e] : c.train[e];
      if (c.epoch[e] == best && std::isfinite(y))
        doc.circle(f.px(c.epoch[e]), f.py(y), 4, {"#000000", colour, 1.0, 1.0, ""});
    }
    doc.end_group();
  }
  return doc.str();
}

std::string smoothness_markdown(const std::vector<Column>& columns, std::ostream& csv) {
  const RunMetrics& first = columns.front().first();
  if (!first.json.has("smoothness")) return "";  // metrics.json from before smoothness
  std::ostringstream md;
  md << "\n\n## Smoothness of the target's paths (lateral)\n\nOver the test windows whose "
        "target future is observed at every frame: the mean absolute lateral jerk (m/s³) of "
        "each path, and the share of paths whose lateral velocity changes sign more than twice "
        "(a change counted when it crosses from above +"
     << cell(lookup(first, {"smoothness", "threshold"}), "{:g}")
     << " m/s to below its negative or back). Candidates: every sample or mode. The ground "
        "truth's own values are the first column.\n\n| | ground truth |";
  std::string rule = "|---|---|";
  for (const Column& c : columns)
    md << " " << c.name << " |", rule += "---|";
  md << "\n" << rule << "\n";
  const std::vector<std::pair<std::string, std::string>> metrics = {
      {"lateral jerk (m/s³)", "lateral_jerk"}, {"zig-zag share", "zigzag_share"}};
  for (const char* group : {"point", "candidates"}) {
    for (const auto& [label, key] : metrics) {
      md << "| " << label << ", " << group << " | "
         << cell(lookup(first, {"smoothness", "ground_truth", key})) << " |";
      csv << key << "," << group << ",";
      for (const Column& c : columns) {
        md << " " << cell(lookup(c, {"smoothness", group, key})) << " |";
        csv << csv_cells(c, {"smoothness", group, key});
      }
      md << "\n";
      csv << "\n";
    }
  }
  return md.str();
}

}  // namespace zoo::cli
