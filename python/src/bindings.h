#pragma once
// The pieces of zoo's Python module (_zoo) shared between its files that
// hand tensors across (torch/extension.h: its pybind11 casters): the
// session (registries and loaded plugins), a dataset split, a model with
// what rebuilds it. module.cpp defines the module; each bind_*.cpp adds
// its classes.
#include <torch/extension.h>

#include <memory>
#include <string>
#include <vector>

#include <zoo/config.h>
#include <zoo/datasets/dataset.h>
#include <zoo/model.h>
#include <zoo/window_spec.h>

#include "cli.h"
#include "module.h"

namespace zoo::python {

namespace py = pybind11;

// Registries with the built-in readers and metrics and the plugins of the
// search path (zoo plugins' path, plus plugin_dirs).
struct Session {
  cli::CommonOptions common;
  std::shared_ptr<cli::Session> impl;
  explicit Session(std::vector<std::string> plugin_dirs, bool quiet);
};

// The session module-level calls use when none is given: the search
// path's plugins, made on first use and kept for the process.
std::shared_ptr<Session> default_session();

// One split of a dataset's windows (or all of them): the windows' indices
// in the dataset's window set, in the order zoo's loaders visit them.
struct DatasetSplit {
  std::shared_ptr<data::OpenedDataset> opened;
  std::shared_ptr<Config> config;  // the resolved [dataset] config
  std::string split;               // "train", "val", "test" or "all"
  std::vector<std::size_t> indices;
  WindowSpec window() const { return opened->spec.window(); }
  // The windows indices[positions...] as one batch, validated.
  Batch batch_of(const std::vector<std::size_t>& positions) const;
};

// A model built from its config, and what builds it again (zoo.check).
struct LoadedModel {
  std::shared_ptr<Session> session;
  Config config;  // [model], [train], [eval]
  WindowSpec window;
  std::string device;
  uint64_t seed = 0;
  std::string checkpoint;
  std::shared_ptr<Model> model;
};

}  // namespace zoo::python
