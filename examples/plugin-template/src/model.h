#pragma once
// What plugin.cpp and the test need from model.cpp; model.cpp defines both.
// ZOO_MODEL_NAME comes from CMakeLists.txt.
#include <memory>

#include <zoo/config.h>
#include <zoo/model.h>
#include <zoo/schema.h>
#include <zoo/window_spec.h>

namespace zoo_model {

// The model's keys: the registry rejects any other key of its [model] table.
zoo::Schema model_schema();
// `window`: the dataset's window shape (T, F, frame rate), which sizes the model.
std::unique_ptr<zoo::Model> make_model(const zoo::Config& config, const zoo::WindowSpec& window);

}  // namespace zoo_model
