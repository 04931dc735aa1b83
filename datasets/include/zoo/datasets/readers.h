#pragma once
// The dataset formats as components: `dataset.format` names a Reader in
// Registries::readers (zoo/reader.h). zoo's own readers, "ngsim", "highd"
// and "synthetic", are registered by register_builtin_readers (the CLI's
// Session does it before loading plugins, so a plugin cannot shadow them);
// a plugin adds its own the same way.
#include <memory>

#include <zoo/config.h>
#include <zoo/reader.h>
#include <zoo/registry.h>

namespace zoo::data {

// ngsim: files, lane_width, main_lanes, auxiliary, segment, location;
// highd: files, segment; synthetic: [dataset.simulation].
void register_builtin_readers(Registries& registries);

// The reader `dataset.format` names, built from `registries` (nullptr: the
// built-in readers only); its keys are read and checked, nothing is read
// from disk yet. An unknown format fails at dataset.format with the
// closest known one.
std::shared_ptr<Reader> make_reader(const Config& dataset, Registries* registries = nullptr);

}  // namespace zoo::data
