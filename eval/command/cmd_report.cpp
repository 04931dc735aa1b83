// zoo report RUN_DIR [--scene ID ...]: rebuild report.md, results.csv,
// tables.tex and the figures from an experiment's finished runs; --scene
// also draws test window ID with every column's prediction (scene-ID.svg)
// and, for each column whose model exposes a hypergraph (RHINO), the paper's
// hypergraph figure (hypergraph-ID-COLUMN.svg). Scenes run the models on
// the CPU, torch seeded with --seed (0) before each prediction.
#include <fmt/format.h>
#include <torch/torch.h>

#include <iostream>
#include <set>

#include <zoo/error.h>
#include <zoo/runtime.h>

#include "commands.h"
#include "pipeline.h"
#include "report.h"
#include "scene_figures.h"

namespace zoo::cli {
namespace fs = std::filesystem;
namespace {

// Frames [L, 2] of `xy` where `mask` [L] is set, as points.
svg::Points observed(const torch::Tensor& xy, const torch::Tensor& mask) {
  svg::Points out;
  auto p = xy.to(torch::kDouble).contiguous();
  auto m = mask.to(torch::kBool);
  for (int64_t k = 0; k < p.size(0); ++k)
    if (m[k].item<bool>()) out.emplace_back(p[k][0].item<double>(), p[k][1].item<double>());
  return out;
}

svg::Points all_frames(const torch::Tensor& xy) {
  return observed(xy, torch::ones({xy.size(0)}, torch::kBool));
}

// The historical hypergraph of window 0 from a prediction's extras.
SceneHypergraph hypergraph_of(const std::string& run, const Prediction& p, const Batch& b) {
  SceneHypergraph g;
  g.run = run;
  auto affinity = p.extras.at(extras::kHypergraphAffinity)[0].to(torch::kDouble);    // [N, N]
  auto incidence = p.extras.at(extras::kHypergraphIncidence)[0].to(torch::kDouble);  // [N, S1 * N]
  auto sizes = p.extras.at(extras::kHypergraphGroupSizes)[0][0].to(torch::kLong);    // [S1]
  const int64_t N = affinity.size(0);
  auto seen = (b.history_mask.any(-1) & b.agent_mask)[0];  // [N]
  std::vector<int64_t> index_of(N, -1);
  for (int64_t i = 0; i < N; ++i)
    if (seen[i].item<bool>()) {
      index_of[i] = static_cast<int64_t>(g.nodes.size());
      g.nodes.push_back(static_cast<int>(i));
    }
  for (int a : g.nodes) {
    g.affinity.emplace_back();
    for (int c : g.nodes)
      g.affinity.back().push_back(affinity[a][c].item<double>());
  }
  for (int64_t s = 0; s < sizes.size(0); ++s) {
    g.group_sizes.push_back(static_cast<int>(sizes[s].item<int64_t>()));
    std::set<std::vector<int>> distinct;
    for (int owner : g.nodes) {
      std::vector<int> members;
      for (int v : g.nodes)
        if (incidence[v][s * N + owner].item<double>() > 0) members.push_back(index_of[v]);
      if (!members.empty()) distinct.insert(members);
    }
    g.hyperedges.emplace_back(distinct.begin(), distinct.end());
  }
  return g;
}

void draw_scenes(const fs::path& dir, const std::vector<int64_t>& ids, CommonOptions common) {
  common.device = "cpu";
  apply_runtime(common);
  Session session(common);
  const Manifest manifest = read_manifest(dir);
  struct Loaded {
    std::string column;
    std::shared_ptr<Model> model;
    RunPlan plan;
  };
  std::vector<Loaded> loaded;
  std::optional<data::OpenedDataset> dataset;
  for (const auto& [column, runs] : manifest.columns) {
    const fs::path run_dir = dir / runs.front();
    const fs::path config = run_dir / "config.toml";
    if (std::error_code ec; !fs::exists(config, ec))
      throw Error(config.string() + ": missing (is the run finished?)");
    RunConfigs configs = load_run_configs(session, config.string(), config.string(), common);
    if (!dataset) dataset = open_dataset(configs.dataset, common, session.registries);
    const WindowSpec window = dataset->spec.window();
    auto model = build_model(session, configs.model, window, common.seed, "cpu");
    if (model->trainable()) {
      const fs::path best = run_dir / "checkpoint" / "best.pt";
      if (std::error_code ec; !fs::exists(best, ec))
        throw Error(best.string() + ": missing (is the run trained?)");
      Trainer::load_model(*model, best, {}, &window);
    }
    RunPlan plan =
        read_plan(configs.model, dataset->spec.window(), common.seed, session.registries);
    loaded.push_back({column, model, plan});
  }
  if (!dataset) throw Error(dir.string() + "/manifest.json: the experiment has no runs");
  const std::vector<std::size_t> test = data::split_indices(dataset->set, data::Split::kTest, 0, 0);
  for (int64_t id : ids) {
    if (id < 0 || id >= static_cast<int64_t>(test.size()))
      throw Error(fmt::format("--scene {}: expected a test window 0 .. {} of dataset {}", id,
                              static_cast<int64_t>(test.size()) - 1, dataset->spec.name));
    data::WindowLoader loader(dataset->set, {test[static_cast<std::size_t>(id)]},
                              dataset->spec.windows, {1, false, 0, 0});
    const Batch b = loader.batch(0, 0);
    Scene scene;
    scene.nearest = dataset->spec.window().layout == Layout::kNearest;
    scene.title = fmt::format("{}, test window {} of {}{}", dataset->spec.name, id, test.size(),
                              scene.nearest ? fmt::format(" ({} frame, one scale)",
                                                          frame_name(dataset->spec.window().frame))
                                            : "");
    for (int64_t i = 0; i < b.agent_mask.size(1); ++i) {
      if (!b.agent_mask[0][i].item<bool>()) continue;
      scene.agents.push_back({static_cast<int>(i),
                              observed(b.history[0][i].slice(-1, 0, 2), b.history_mask[0][i]),
                              observed(b.future[0][i], b.future_mask[0][i])});
    }
    if (b.has_road())
      for (int64_t l = 0; l < b.lanes.size(1); ++l) {
        SceneLane lane{static_cast<int>(b.lane_type[0][l].item<int64_t>()),
                       observed(b.lanes[0][l], b.lane_mask[0][l])};
        if (!lane.points.empty()) scene.lanes.push_back(std::move(lane));
      }
    std::vector<SceneHypergraph> hypergraphs;
    for (Loaded& l : loaded) {
      torch::manual_seed(common.seed);
      Prediction p = l.model->predict(b, l.plan.predict);
      SceneRun run{l.column, all_frames(p.point[0][0]), {}, {}, {}};
      if (p.modes.defined() && p.modes.size(2) > 1)  // (one mode is the point prediction)
        for (int64_t m = 0; m < p.modes.size(2); ++m) {
          run.modes.push_back(all_frames(p.modes[0][0][m]));
          run.mode_prob.push_back(p.mode_prob[0][0][m].item<double>());
        }
      if (p.samples.defined())
        for (int64_t k = 0; k < p.samples.size(2); ++k)
          run.samples.push_back(all_frames(p.samples[0][0][k]));
      scene.runs.push_back(std::move(run));
      if (p.extras.count(extras::kHypergraphIncidence))
        hypergraphs.push_back(hypergraph_of(l.column, p, b));
    }
    const fs::path file = dir / fmt::format("scene-{}.svg", id);
    write_file_atomic(file, scene_figure(scene));
    info(common, "scene: " + file.string());
    for (const SceneHypergraph& g : hypergraphs) {
      const fs::path h = dir / fmt::format("hypergraph-{}-{}.svg", id, g.run);
      write_file_atomic(h, hypergraph_figure(scene, g));
      info(common, "hypergraph: " + h.string());
    }
  }
}

int report(const Command& self, const std::vector<std::string>& args) {
  CommonOptions common;
  std::string dir;
  std::vector<int64_t> scenes;
  po::options_description desc("options");
  desc.add_options()("dir", po::value<std::string>(&dir)->required(), "an experiment's run folder")(
      "scene", po::value<std::vector<int64_t>>(&scenes)->composing(),
      "also draw test window ID (0 = the first of the test split; repeatable)");
  add_common_options(desc, common);
  po::positional_options_description positional;
  positional.add("dir", 1);
  po::variables_map vm;
  if (!parse(self, args, desc, positional, vm, common)) return kExitOk;
  std::cout << write_report(dir);
  info(common, fmt::format("report: {}", (fs::path(dir) / "report.md").string()));
  if (!scenes.empty()) draw_scenes(dir, scenes, common);
  return kExitOk;
}

}  // namespace

Command report_command() {
  return make_command("report", "RUN_DIR [--scene ID ...]",
                      "rebuild the report, tables and figures from finished runs; draw scenes",
                      report);
}

}  // namespace zoo::cli
