// Checkpoint files: see checkpoint.h.
#include "checkpoint.h"

#include <fmt/format.h>
#include <torch/torch.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../zip_check.h"
#include "zoo/checksum.h"
#include "zoo/error.h"
#include "zoo/runtime.h"
#include "zoo/text.h"
#include "zoo/trainer.h"

namespace zoo {
namespace fs = std::filesystem;
namespace {

// "window" of a checkpoint ("" in one from before windows were recorded).
std::string read_window(torch::serialize::InputArchive& archive) {
  c10::IValue v;
  return archive.try_read("window", v) ? v.toStringRef() : std::string();
}

void check_window(const fs::path& file, const std::string& stored, const WindowSpec* window) {
  if (!window || stored.empty() || stored == window->describe()) return;
  throw Error(fmt::format("{}: trained on windows of {}; this dataset's windows are {}",
                          file.string(), stored, window->describe()));
}

// The curve as a [E, 5] double tensor (epoch, train, val, lr, seconds) and
// back; checkpoints written before the seconds column have [E, 4].
torch::Tensor curve_tensor(const std::vector<CurvePoint>& curve) {
  std::vector<double> v;
  for (const CurvePoint& p : curve)
    v.insert(v.end(), {static_cast<double>(p.epoch), p.train, p.val, p.lr, p.seconds});
  return torch::tensor(v, torch::kDouble).view({static_cast<int64_t>(curve.size()), 5});
}
std::vector<CurvePoint> curve_points(const torch::Tensor& t) {
  std::vector<CurvePoint> out;
  const torch::Tensor c = t.contiguous();
  const int64_t width = c.size(1);
  const double* d = c.data_ptr<double>();
  for (int64_t i = 0; i < c.size(0); ++i, d += width)
    out.push_back({static_cast<int64_t>(d[0]), d[1], d[2], d[3], width > 4 ? d[4] : std::nan("")});
  return out;
}

// The early-stopping bookkeeping of a checkpoint; left as it is where the
// checkpoint predates early stopping (no such keys).
void read_progress(torch::serialize::InputArchive& archive, int64_t& best_epoch, bool& stopped,
                   std::vector<CurvePoint>& curve) {
  torch::Tensor b, s, c;
  if (archive.try_read("best_epoch", b)) best_epoch = b.item<int64_t>();
  if (archive.try_read("stopped", s)) stopped = s.item<int64_t>() != 0;
  if (archive.try_read("curve", c) && c.dim() == 2 && (c.size(1) == 4 || c.size(1) == 5))
    curve = curve_points(c.to(torch::kDouble));
}

// Writes `archive` with its checksum trailer (zoo/checksum.h) to a
// temporary file beside `file`, then renames it: a reader never sees half a
// checkpoint, and a damaged one is named instead of loaded.
void write_atomically(torch::serialize::OutputArchive& archive, const fs::path& file) {
  std::ostringstream bytes;
  try {
    archive.save_to(bytes);
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: cannot write checkpoint: {}", file.string(),
                            std::string(e.what()).substr(0, std::string(e.what()).find('\n'))));
  }
  try {
    write_file_atomic(file, with_crc_trailer(std::move(bytes).str()));
  } catch (const Error& e) {  // "cannot write FILE: why" or "cannot create folder ...: why"
    const std::string what = e.what();
    const std::size_t why = what.rfind(": ");
    throw Error(fmt::format("{}: cannot write checkpoint: {}", file.string(),
                            why == std::string::npos ? what : what.substr(why + 2)));
  }
}

torch::serialize::InputArchive open_checkpoint(const fs::path& file) {
  std::error_code ec;
  if (!fs::exists(file, ec)) throw Error(file.string() + ": checkpoint not found");
  if (fs::is_directory(file, ec)) throw Error(file.string() + ": is a folder, not a checkpoint");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream read;
  read << in.rdbuf();
  if (!in && !in.eof()) throw Error(file.string() + ": cannot read the checkpoint");
  const std::string bytes = std::move(read).str();
  // A checkpoint from before checksums has no trailer; either way the zip
  // archive is checked entry by entry before LibTorch reads it.
  const std::string_view payload = without_crc_trailer(bytes, file.string());
  detail::check_zip_archive(payload, file.string());
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(payload.data(), payload.size());
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: not a zoo checkpoint ({})", file.string(),
                            std::string(e.what()).substr(0, std::string(e.what()).find('\n'))));
  }
  return archive;
}

// Runs `read` over an opened checkpoint; LibTorch's errors (a key missing,
// a value of another type: a file that is a zip archive but not one zoo
// wrote) become one line naming the file.
template <class Read>
auto reading(const fs::path& file, Read&& read) {
  try {
    return read();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: not a zoo checkpoint ({})", file.string(),
                            std::string(e.what()).substr(0, std::string(e.what()).find('\n'))));
  }
}

std::string read_hash(torch::serialize::InputArchive& archive) {
  c10::IValue v;
  archive.read("config_hash", v);
  return v.toStringRef();
}

void check_hash(const fs::path& file, const std::string& stored, const std::string& expected) {
  if (!expected.empty() && stored != expected) {
    throw Error(
        fmt::format("{}: trained with config hash {}, this config has {} (use another "
                    "output folder, or the config it was trained with)",
                    file.string(), stored, expected));
  }
}

void load_model_archive(Model& model, torch::serialize::InputArchive& archive,
                        const fs::path& file) {
  torch::serialize::InputArchive model_archive;
  archive.read("model", model_archive);
  // LibTorch's load resizes a parameter to the stored tensor's shape
  // (set_), so a checkpoint of another config (another --profile, another
  // width) would load and fail later in a product: compare the shapes.
  auto shapes = [&model] {
    std::vector<std::pair<std::string, std::vector<int64_t>>> out;
    for (const auto& item : model.module()->named_parameters())
      out.emplace_back(item.key(), item.value().sizes().vec());
    for (const auto& item : model.module()->named_buffers())
      out.emplace_back(item.key(), item.value().sizes().vec());
    return out;
  };
  const auto built = shapes();
  try {
    model.module()->load(model_archive);
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: does not fit model '{}' ({})", file.string(), model.name(),
                            std::string(e.what()).substr(0, std::string(e.what()).find('\n'))));
  }
  const auto loaded = shapes();  // the same names in the same order
  for (std::size_t i = 0; i < built.size(); ++i) {
    if (loaded[i].second == built[i].second) continue;
    throw Error(fmt::format(
        "{}: does not fit model '{}': '{}' is {} in the checkpoint, {} in the model this "
        "config builds (trained with another config or --profile?)",
        file.string(), model.name(), built[i].first, shape_text(loaded[i].second),
        shape_text(built[i].second)));
  }
}

}  // namespace

void save_checkpoint(const fs::path& file, Model& model, torch::optim::Optimizer& optimizer,
                     const TrainState& s, const std::string& hash) {
  torch::serialize::OutputArchive archive, model_archive, optimizer_archive;
  model.module()->save(model_archive);
  optimizer.save(optimizer_archive);
  archive.write("model", model_archive);
  archive.write("optimizer", optimizer_archive);
  archive.write("epoch", torch::tensor(s.epoch));
  archive.write("batch", torch::tensor(s.batch));
  archive.write("best", torch::tensor(s.best, torch::kDouble));
  archive.write("best_epoch", torch::tensor(s.best_epoch));
  archive.write("stopped", torch::tensor(static_cast<int64_t>(s.stopped)));
  archive.write("curve", curve_tensor(s.curve));
  archive.write("config_hash", c10::IValue(hash));
  archive.write("window", c10::IValue(s.window));
  std::vector<std::string> names;
  std::vector<double> sums;
  for (const auto& [k, v] : s.partial.sum)
    names.push_back(k), sums.push_back(v);
  archive.write("partial_names", c10::IValue(join(names, ",")));
  archive.write("partial_sums", torch::tensor(sums, torch::kDouble));
  archive.write("partial_batches", torch::tensor(s.partial.batches));
  archive.write("partial_seconds", torch::tensor(s.partial_seconds, torch::kDouble));
  archive.write("rng", at::detail::getDefaultCPUGenerator().get_state());

  write_atomically(archive, file);
}

// The training state of `last` (resume): the model's and optimizer's
// parameters loaded, the bookkeeping and the random generator restored.
TrainState resume_from(const fs::path& last, Model& model, torch::optim::Optimizer& optimizer,
                       const std::string& config_hash) {
  TrainState state;
  auto archive = open_checkpoint(last);
  reading(last, [&] {
    check_hash(last, read_hash(archive), config_hash);
    state.window = read_window(archive);
    load_model_archive(model, archive, last);
    torch::serialize::InputArchive optimizer_archive;
    archive.read("optimizer", optimizer_archive);
    optimizer.load(optimizer_archive);
    // read() into a defined tensor would set_() it in place: read fresh ones.
    auto tensor = [&archive](const char* key) {
      torch::Tensor t;
      archive.read(key, t);
      return t;
    };
    state.epoch = tensor("epoch").item<int64_t>();
    state.batch = tensor("batch").item<int64_t>();
    state.best = tensor("best").item<double>();
    read_progress(archive, state.best_epoch, state.stopped, state.curve);
    state.partial.batches = tensor("partial_batches").item<int64_t>();
    torch::Tensor seconds;  // absent from checkpoints before it was recorded
    if (archive.try_read("partial_seconds", seconds))
      state.partial_seconds = seconds.item<double>();
    torch::Tensor sums = tensor("partial_sums");
    c10::IValue names;
    archive.read("partial_names", names);
    std::vector<std::string> keys;
    std::stringstream in(names.toStringRef());
    for (std::string k; std::getline(in, k, ',');)
      keys.push_back(k);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      state.partial.sum[keys[i]] = sums[static_cast<int64_t>(i)].item<double>();
    }
    torch::Tensor t = tensor("rng");
    at::Generator generator = at::detail::getDefaultCPUGenerator();
    generator.set_state(t.clone());
  });
  return state;
}

void Trainer::load_model(Model& model, const fs::path& checkpoint, const std::string& hash,
                         const WindowSpec* window) {
  if (!model.module())
    throw Error(fmt::format("model '{}' has no parameters to load", model.name()));
  auto archive = open_checkpoint(checkpoint);
  reading(checkpoint, [&] {
    check_hash(checkpoint, read_hash(archive), hash);
    check_window(checkpoint, read_window(archive), window);
    load_model_archive(model, archive, checkpoint);
  });
}

void Trainer::save_model(Model& model, const fs::path& checkpoint, const std::string& hash) {
  if (!model.module())
    throw Error(fmt::format("model '{}' has no parameters to save", model.name()));
  torch::serialize::OutputArchive archive, model_archive;
  model.module()->save(model_archive);
  archive.write("model", model_archive);
  archive.write("epoch", torch::tensor(int64_t{0}));
  archive.write("batch", torch::tensor(int64_t{0}));
  archive.write("config_hash", c10::IValue(hash));
  write_atomically(archive, checkpoint);
}

Trainer::CheckpointInfo Trainer::inspect(const fs::path& checkpoint) {
  auto archive = open_checkpoint(checkpoint);
  return reading(checkpoint, [&] {
    CheckpointInfo info;
    info.config_hash = read_hash(archive);
    torch::Tensor epoch, batch;
    archive.read("epoch", epoch);
    archive.read("batch", batch);
    info.epochs = epoch.item<int64_t>();
    info.batch = batch.item<int64_t>();
    torch::Tensor seconds;
    if (archive.try_read("partial_seconds", seconds)) info.partial_seconds = seconds.item<double>();
    read_progress(archive, info.best_epoch, info.stopped_early, info.curve);
    return info;
  });
}

}  // namespace zoo
