#pragma once
// A folder with a 1.5-minute synthetic dataset, a one-epoch V-LSTM and an
// experiment running it beside constant velocity; caches stay inside the
// folder. Shared by the eval suite's end-to-end tests.
#include <filesystem>
#include <string>

#include "cli_runner.h"
#include "test_util.h"

namespace zoo::test {

inline const std::string kSource = ZOO_TEST_SOURCE_DIR;

struct Tiny {
  zoo::test::TempDir dir;
  std::string env;
  std::filesystem::path dataset, vlstm, experiment;
  Tiny() {
    env = "ZOO_CACHE_DIR=" + (dir.path / "cache").string();
    dataset = dir.write("tiny-data.toml", R"([dataset]
name = "tiny"
format = "synthetic"
[dataset.simulation]
minutes = 1.5
[dataset.windows]
stride = 20
)");
    vlstm = dir.write("tiny-vlstm.toml", "extends = '" + kSource + R"(/configs/models/vlstm.toml'
[model]
embedding = 8
encoder_hidden = 8
decoder_hidden = 8
[train]
epochs = 1
max_windows = 128
batch_size = 32
[eval]
batch_size = 64
)");
    experiment = dir.write("tiny-exp.toml", R"([experiment]
name = "tiny"
dataset = "tiny-data.toml"
runs = ["cv", "vlstm"]
[runs.cv]
model = ")" + kSource + R"(/configs/models/cv.toml"
[runs.vlstm]
model = "tiny-vlstm.toml"
)");
  }
  Result zoo(const std::string& args) const { return run_zoo(args + " --threads 1 --quiet", env); }
  // rhino-exp.toml: runs giraffe and rhino (stage_run giraffe) in `order`
  // (a TOML list), after write_stage_models().
  std::filesystem::path write_stage_experiment(
      const std::string& order = R"(["giraffe", "rhino"])") const {
    return dir.write("rhino-exp.toml", R"([experiment]
name = "tiny-rhino"
dataset = "tiny-data.toml"
runs = )" + order + R"(
[runs.giraffe]
model = "tiny-giraffe.toml"
[runs.rhino]
model = "tiny-rhino.toml"
stage_run = "giraffe"
)");
  }
  // tiny-giraffe.toml and tiny-rhino.toml (a RHINO on that GIRAFFE).
  void write_stage_models() const {
    dir.write("tiny-giraffe.toml", "extends = '" + kSource + R"(/configs/models/giraffe.toml'
[model]
hidden = 8
embedding = 8
latent = 8
decoder_hidden = 8
[train]
epochs = 1
max_windows = 64
batch_size = 32
)");
    dir.write("tiny-rhino.toml", "extends = '" + kSource + R"(/configs/models/rhino.toml'
[model]
dim = 8
samples = 3
[model.stage]
config = "tiny-giraffe.toml"
[model.history_encoder]
dim = 8
[model.future_encoder]
dim = 8
[model.generator]
latent_width = 8
hidden = 8
[train]
epochs = 1
max_windows = 64
batch_size = 32
[eval]
max_windows = 40
)");
  }
};

}  // namespace zoo::test
