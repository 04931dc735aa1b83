#include "published_scenes.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <zoo/config.h>
#include <zoo/error.h>

#include "published.h"

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

const std::vector<std::string> kSampleSets{"every-agent", "sgan", "unstated"};

// Per-dataset values of one key, one per dataset, each finite and >= 0.
std::vector<double> scene_values(const Config& row, const std::string& key, std::size_t n) {
  std::vector<double> v = row.get_double_list(key);
  if (v.size() != n)
    row.fail(key, fmt::format("expected {} values (one per dataset of published_scenes.datasets), "
                              "got {}",
                              n, v.size()));
  for (double x : v)
    if (!std::isfinite(x) || x < 0)
      row.fail(key, fmt::format("expected finite values >= 0 (m), got {}", x));
  return v;
}

double mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

PublishedSceneRow read_row(const Config& rows, const std::string& name, const PublishedScenes& p) {
  if (!rows.has(name)) rows.fail(name, "expected a table for this row of published_scenes.rows");
  const Config c = rows.table(name);
  PublishedSceneRow r;
  r.name = name;
  r.label = c.get_string("label");
  r.source = c.get_string("source");
  if (p.protocol == "best-of-K") r.best_of = c.get_choice("best_of", {"per-agent", "scene"});
  r.sample_set = c.get_choice("sample_set", kSampleSets);
  r.leak = c.get_string("leak", "");
  r.ade = scene_values(c, "ade", p.datasets.size());
  r.fde = scene_values(c, "fde", p.datasets.size());
  const std::vector<double> average = c.get_double_list("average");
  if (average.size() != 2) c.fail("average", "expected [ADE, FDE], the printed average");
  r.average_ade = average[0], r.average_fde = average[1];
  // The printed average is the mean of the scenes, rounded: a larger gap is
  // a misprint in the source or a miscopy here.
  for (const auto& [printed, values, what] :
       {std::tuple{r.average_ade, &r.ade, "ADE"}, std::tuple{r.average_fde, &r.fde, "FDE"}})
    if (std::abs(printed - mean(*values)) > 0.01 + 1e-9)
      c.fail("average", fmt::format("the {} average {} is not the mean of the scenes ({:.4f}): "
                                    "expected them within 0.01",
                                    what, printed, mean(*values)));
  return r;
}

}  // namespace

PublishedScenes read_published_scenes(const fs::path& file) {
  Config config = Config::load(file);
  Config t = config.table("published_scenes");
  if (t.empty()) config.fail("published_scenes", "expected a [published_scenes] table");
  PublishedScenes p;
  p.file = report_path(file);
  p.benchmark = t.get_string("benchmark");
  p.protocol = t.get_choice("protocol", {"point", "best-of-K"});
  if (p.protocol == "best-of-K") p.samples = t.get_int_at_least("samples", 2);
  p.datasets = t.get_string_list("datasets");
  if (p.datasets.empty()) t.fail("datasets", "expected our dataset names, one per scene");
  for (std::size_t i = 0; i < p.datasets.size(); ++i)
    if (std::find(p.datasets.begin(), p.datasets.begin() + static_cast<long>(i), p.datasets[i]) !=
        p.datasets.begin() + static_cast<long>(i))
      t.fail("datasets", fmt::format("'{}' is listed twice", p.datasets[i]));
  const std::vector<std::string> names = t.get_string_list("rows");
  if (names.empty()) t.fail("rows", "expected at least one row");
  const Config rows = t.table("row");
  for (const std::string& name : names)
    p.rows.push_back(read_row(rows, name, p));
  for (const std::string& k : rows.keys())
    if (std::find(names.begin(), names.end(), k) == names.end())
      rows.fail(k, "a row not listed in published_scenes.rows");
  config.check_unused();
  return p;
}

void write_published_scenes_json(JsonWriter& w, const PublishedScenes& p) {
  w.begin_object().key("file").value(p.file).key("benchmark").value(p.benchmark);
  w.key("protocol").value(p.protocol).key("samples").value(p.samples);
  w.key("datasets").begin_array();
  for (const std::string& d : p.datasets)
    w.value(d);
  w.end_array().key("rows").begin_array();
  for (const PublishedSceneRow& r : p.rows) {
    w.begin_object().key("name").value(r.name).key("label").value(r.label);
    w.key("source").value(r.source).key("best_of").value(r.best_of);
    w.key("sample_set").value(r.sample_set).key("leak").value(r.leak);
    for (const auto& [key, values] : {std::pair{"ade", &r.ade}, std::pair{"fde", &r.fde}}) {
      w.key(key).begin_array();
      for (double v : *values)
        w.value(v);
      w.end_array();
    }
    w.key("average").begin_array().value(r.average_ade).value(r.average_fde).end_array();
    w.end_object();
  }
  w.end_array().end_object();
}

PublishedScenes read_published_scenes_json(const JsonValue& v, const std::string& source) {
  PublishedScenes p;
  p.file = v.at("file", source).string;
  p.benchmark = v.at("benchmark", source).string;
  p.protocol = v.at("protocol", source).string;
  if (p.protocol != "point" && p.protocol != "best-of-K")
    throw Error(source + ": published_scenes.protocol: unknown " + p.protocol);
  p.samples = static_cast<int64_t>(v.at("samples", source).as_number(source));
  for (const JsonValue& d : v.at("datasets", source).array)
    p.datasets.push_back(d.string);
  for (const JsonValue& r : v.at("rows", source).array) {
    PublishedSceneRow row{r.at("name", source).string,
                          r.at("label", source).string,
                          r.at("source", source).string,
                          r.at("best_of", source).string,
                          r.at("sample_set", source).string,
                          r.at("leak", source).string,
                          {},
                          {}};
    for (const JsonValue& x : r.at("ade", source).array)
      row.ade.push_back(x.as_number(source));
    for (const JsonValue& x : r.at("fde", source).array)
      row.fde.push_back(x.as_number(source));
    const auto& average = r.at("average", source).array;
    if (row.ade.size() != p.datasets.size() || row.fde.size() != p.datasets.size() ||
        average.size() != 2)
      throw Error(source + ": published_scenes.rows." + row.name +
                  ": expected a value per dataset and [ADE, FDE] averages");
    row.average_ade = average[0].as_number(source);
    row.average_fde = average[1].as_number(source);
    p.rows.push_back(std::move(row));
  }
  return p;
}

std::vector<const PublishedSceneRow*> published_rows(const std::vector<PublishedScenes>& files,
                                                     const std::string& protocol) {
  std::vector<const PublishedSceneRow*> out;
  for (const PublishedScenes& f : files)
    if (f.protocol == protocol)
      for (const PublishedSceneRow& r : f.rows)
        out.push_back(&r);
  return out;
}

const PublishedScenes& file_of(const std::vector<PublishedScenes>& files,
                               const PublishedSceneRow& row) {
  for (const PublishedScenes& f : files)
    for (const PublishedSceneRow& r : f.rows)
      if (&r == &row) return f;
  throw Error("published_scenes: a row of no file (a bug)");
}

std::optional<std::pair<double, double>> published_at(const PublishedScenes& file,
                                                      const PublishedSceneRow& row,
                                                      const std::string& dataset) {
  for (std::size_t i = 0; i < file.datasets.size(); ++i)
    if (file.datasets[i] == dataset) return std::pair{row.ade[i], row.fde[i]};
  return std::nullopt;
}

std::string published_conventions(const PublishedScenes& file, const PublishedSceneRow& row) {
  std::string text =
      file.protocol == "point"
          ? std::string("deterministic (one prediction)")
          : fmt::format("best of {}, minimum {}", file.samples,
                        row.best_of == "scene" ? "jointly per scene (Social-GAN's)" : "per agent");
  text += "; sample set: ";
  text += row.sample_set == "every-agent" ? "every agent (single pedestrians included)"
          : row.sample_set == "sgan"      ? "Social-GAN's (scenes of at least two pedestrians)"
                                          : "not stated";
  if (!row.leak.empty()) text += "; known leak: " + row.leak;
  return text + "; source: " + row.source;
}

}  // namespace zoo::cli
