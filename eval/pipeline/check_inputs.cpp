#include "check_inputs.h"

#include <fmt/format.h>

#include <zoo/datasets/loader.h>
#include <zoo/error.h>
#include <zoo/testing/scenes.h>
#include <zoo/trainer.h>

namespace zoo::cli {

Batch check_dataset_batch(const data::OpenedDataset& dataset) {
  auto indices = data::split_indices(dataset.set, data::Split::kTest, 0, 0);
  if (indices.empty()) indices = data::split_indices(dataset.set, data::Split::kTrain, 0, 0);
  if (indices.empty()) throw Error(fmt::format("dataset {}: no windows", dataset.spec.name));
  if (indices.size() > static_cast<std::size_t>(kCheckWindows)) indices.resize(kCheckWindows);
  data::LoaderOptions o;
  o.batch_size = kCheckWindows, o.shuffle = false;
  data::WindowLoader loader(dataset.set, indices, dataset.spec.windows, o);
  return loader.batch(0, 0);
}

check::CheckInputs check_inputs(std::function<std::shared_ptr<Model>(uint64_t)> build,
                                const Config& model_config, Batch batch, const WindowSpec& window,
                                const std::string& checkpoint, uint64_t seed,
                                const std::string& device) {
  const int64_t epochs =
      model_config.table("train").get_int_at_least("epochs", 1, TrainOptions{}.epochs);
  model_config.mark_used("train"), model_config.mark_used("eval");
  check::CheckInputs in;
  in.build = std::move(build);
  in.checkpoint = checkpoint;
  const check::SceneShape shape = check::SceneShape::of(window);
  in.batch = std::move(batch);
  in.edges = check::edge_scenes(shape);
  in.epochs = epochs > 1 ? std::vector<int64_t>{0, epochs - 1} : std::vector<int64_t>{0};
  in.seed = seed;
  if (device == "cuda") {
    in.batch = in.batch.to(at::kCUDA);
    for (check::EdgeScene& e : in.edges)
      e.batch = e.batch.to(at::kCUDA);
  }
  return in;
}

}  // namespace zoo::cli
