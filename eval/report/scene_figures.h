#pragma once
// zoo report --scene: one test window drawn with what each run predicts
// for its target (scene-ID.svg), and RHINO's historical hypergraph beside
// its affinity and incidence matrices as heat maps, as in the paper's
// hypergraph figure (hypergraph-ID.svg). Torch-free: cmd_report.cpp fills
// these structs from the models' predictions.
//
// Coordinates are the window's (DESIGN §2): in the lanes layout x
// longitudinal, y lateral (left positive), metres, origin at the target at
// t, and a panel stretches y so that lanes are visible (the axes say by how
// much); in the nearest layout (pedestrians, `Scene::nearest`) x and y are
// the window's frame (the recording's axes in the world frame) at one scale,
// and the agents are numbered by their slot (T, 1, 2, ...: nearest first).
#include <string>
#include <vector>

#include "svg.h"

namespace zoo::cli {

struct SceneAgent {
  int slot = 0;         // zoo::Slot
  svg::Points history;  // observed frames, oldest first
  svg::Points future;   // ground truth, observed frames
};

struct SceneRun {
  std::string name;                  // the report column (run)
  svg::Points point;                 // the target's point prediction
  std::vector<svg::Points> modes;    // multi-modal futures (GIRAFFE: L, K, R)
  std::vector<double> mode_prob;     // one per mode
  std::vector<svg::Points> samples;  // generated futures (RHINO: K)
};

// One road polyline of the window (Batch::lanes), its present points.
struct SceneLane {
  int type = 0;  // zoo::LaneType
  svg::Points points;
};

struct Scene {
  std::string title;  // "US-101 sample, test window 12"
  std::vector<SceneAgent> agents;
  std::vector<SceneRun> runs;
  std::vector<SceneLane> lanes;  // drawn under the trajectories; empty without road context
  bool nearest = false;          // the nearest layout: equal axes, numbered agents
};

// One panel per run: the road's lane lines (those within a lane of the
// trajectories), every agent's history and future, the run's point
// prediction, modes (labelled with their probability) and samples.
std::string scene_figure(const Scene& scene);

struct SceneHypergraph {
  std::string run;
  std::vector<int> nodes;                     // slot of each node (present agents)
  std::vector<std::vector<double>> affinity;  // [V][V]
  std::vector<int> group_sizes;               // J of each scale (scale 0: pairwise)
  // Per scale, its distinct hyperedges as member node indices.
  std::vector<std::vector<std::vector<int>>> hyperedges;
};

// Per scale a panel with each hyperedge as a polygon around its vehicles,
// beside the affinity matrix and the incidence matrix (nodes x the distinct
// hyperedges of every scale) as heat maps.
std::string hypergraph_figure(const Scene& scene, const SceneHypergraph& graph);

// "T", "P", "LA", ...: a slot's initials in the lanes layout; in the
// nearest layout "T" and the slot's number.
std::string slot_initials(int slot, bool nearest = false);

}  // namespace zoo::cli
