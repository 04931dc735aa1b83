// Writes the binary and synthetic seeds of the fuzz corpus (README.md):
//   build/tests/fuzz/zoo_fuzz_make_seeds tests/fuzz/corpus
// A small two-lane recording as HighD's three files and as the original
// NGSIM export, its window cache (without the checksum trailer: the
// window_cache target appends one), and checkpoints as the trainer writes
// them (with the trailer, and without it, as before checksums). The text
// seeds (configs, JSON, the samples' first lines) are copied by
// scripts/fuzz.sh --seed.
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <zoo/checksum.h>
#include <zoo/datasets/synthetic/writers.h>
#include <zoo/datasets/window_cache.h>

namespace fs = std::filesystem;
using namespace zoo::data;

namespace {

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
}

// Two vehicles, one lane apart, `n` samples at `rate` Hz.
Recording recording(double rate, int n) {
  Recording r;
  r.name = "seed";
  r.frame_rate = rate;
  r.num_lanes = 2;
  r.lane_markings = {0.0, 3.6, 7.2};
  for (int v = 0; v < 2; ++v) {
    Track t;
    t.id = t.vehicle = v + 1;
    t.length = 4.5, t.width = 1.8;
    for (int i = 0; i < n; ++i) {
      t.frame.push_back(i + 1);
      t.x.push_back(10.0 + 25.0 * i / rate + 8.0 * v);
      t.y.push_back(1.8 + 3.6 * v);
      t.vx.push_back(25.0), t.vy.push_back(0.0);
      t.lane.push_back(v);
    }
    r.tracks.push_back(t);
  }
  return r;
}

std::string checkpoint(bool trailer) {
  torch::serialize::OutputArchive archive, model;
  torch::nn::Linear layer(2, 2);
  layer->save(model);
  archive.write("model", model);
  archive.write("epoch", torch::tensor(int64_t{3}));
  archive.write("batch", torch::tensor(int64_t{0}));
  archive.write("best", torch::tensor(0.5, torch::kDouble));
  archive.write("best_epoch", torch::tensor(int64_t{2}));
  archive.write("stopped", torch::tensor(int64_t{0}));
  archive.write("curve", torch::zeros({3, 4}, torch::kDouble));
  archive.write("config_hash", c10::IValue(std::string("0123456789abcdef")));
  archive.write("window", c10::IValue(std::string("T=30 F=50 at 10 Hz")));
  std::ostringstream out;
  archive.save_to(out);
  return trailer ? zoo::with_crc_trailer(out.str()) : out.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: zoo_fuzz_make_seeds CORPUS_DIR\n";
    return 2;
  }
  const fs::path corpus = argv[1], tmp = corpus / ".make_seeds";
  synthetic::write_highd(recording(25.0, 8), tmp, 1);
  put(corpus / "highd/synthetic", slurp(tmp / "01_tracks.csv") + "\n#####\n" +
                                      slurp(tmp / "01_tracksMeta.csv") + "\n#####\n" +
                                      slurp(tmp / "01_recordingMeta.csv"));
  put(corpus / "csv/highd-tracks.csv", slurp(tmp / "01_tracks.csv"));
  synthetic::write_ngsim(recording(10.0, 6), tmp / "ngsim.csv");
  put(corpus / "ngsim/synthetic-original.csv", slurp(tmp / "ngsim.csv"));

  WindowSet set;
  set.recordings.push_back(recording(10.0, 6));
  Window w;
  w.recording = 0, w.target = 0, w.sample = 3;
  w.neighbours.fill(-1);
  w.neighbours[2] = 1;
  set.windows = {w, w};
  set.windows[1].target = 1, set.windows[1].neighbours.fill(-1);
  save_window_set(tmp / "cache.bin", set, "fuzz-key");
  const std::string cache = slurp(tmp / "cache.bin");
  put(corpus / "window_cache/two-windows", cache.substr(0, cache.size() - 20));

  put(corpus / "checkpoint/with-checksum.pt", checkpoint(true));
  put(corpus / "checkpoint/before-checksums.pt", checkpoint(false));
  fs::remove_all(tmp);
  std::cout << "seeds written to " << corpus.string() << "\n";
  return 0;
}
