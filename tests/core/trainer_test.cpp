// The trainer on a tiny linear model and an in-memory batch source.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <numeric>
#include <random>
#include <sstream>

#include <zoo/trainer.h>

#include "test_util.h"
#include "tiny_training.h"

using zoo::test::error_of;

namespace {

using zoo::test::Source;
using zoo::test::TinyModel;

zoo::TrainOptions options(int64_t epochs) {
  zoo::TrainOptions o;
  o.epochs = epochs;
  o.lr = 0.2;
  o.lr_decay = 0.7;
  return o;
}

std::vector<double> losses(const zoo::TrainResult& r) {
  std::vector<double> out;
  for (const auto& e : r.epochs)
    out.push_back(e.train.at("total"));
  return out;
}

}  // namespace

TEST(Trainer, LearnsLogsEachTermAndWritesCheckpoints) {
  at::set_num_threads(1);
  zoo::test::TempDir dir;
  torch::manual_seed(1);
  TinyModel model;
  Source train(6, 3), val(2, 4);
  std::ostringstream log;
  zoo::Trainer trainer(options(4), dir.path, "abc", nullptr, &log);
  zoo::TrainResult r = trainer.fit(model, train, &val, false);
  ASSERT_EQ(r.epochs.size(), 4u);
  EXPECT_LT(r.epochs.back().train.at("total"), 0.1 * r.epochs.front().train.at("total"));
  EXPECT_TRUE(r.epochs.back().val.count("mse"));
  EXPECT_NEAR(r.epochs[2].lr, 0.2 * 0.7 * 0.7, 1e-12);  // step decay every epoch
  EXPECT_TRUE(std::filesystem::exists(dir.path / "last.pt"));
  EXPECT_TRUE(std::filesystem::exists(dir.path / "best.pt"));
  std::string text = log.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);
  EXPECT_NE(text.find("mse="), std::string::npos) << text;
  EXPECT_NE(text.find("w="), std::string::npos) << text;

  TinyModel fresh;
  zoo::Trainer::load_model(fresh, dir.path / "last.pt", "abc");
  EXPECT_TRUE(torch::equal(fresh.module()->parameters()[0], model.module()->parameters()[0]));
  EXPECT_NE(error_of([&] {
              zoo::Trainer::load_model(fresh, dir.path / "last.pt", "other");
            }).find("trained with config hash abc, this config has other"),
            std::string::npos);
}

// TinyModel whose loss is scaled up 1000 times from epoch `switch_at` (a
// new objective, as CS-LSTM's NLL after its MSE pre-training).
class SwitchingModel : public TinyModel {
 public:
  explicit SwitchingModel(int64_t switch_at) : switch_at_(switch_at) {}
  bool begin_epoch(int64_t epoch) override {
    scale_ = epoch >= switch_at_ ? 1000.0 : 1.0;
    started_.push_back(epoch);
    return epoch == switch_at_;
  }
  zoo::LossTerms loss(const zoo::Batch& batch) override {
    zoo::LossTerms terms = TinyModel::loss(batch);
    terms["total"] = terms["total"] * scale_;
    return terms;
  }
  std::vector<int64_t> started_;

 private:
  int64_t switch_at_;
  double scale_ = 1.0;
};

TEST(Trainer, ChangedObjectiveStartsTheChoiceOfBestAfresh) {
  at::set_num_threads(1);
  Source train(6, 3), val(2, 4);
  for (bool announce : {true, false}) {
    zoo::test::TempDir dir;
    torch::manual_seed(1);
    SwitchingModel model(announce ? 2 : 99);
    zoo::Trainer trainer(options(4), dir.path, "abc", nullptr, nullptr);
    trainer.fit(model, train, &val, false);
    EXPECT_EQ(model.started_, (std::vector<int64_t>{0, 1, 2, 3}));
    // Announced, best.pt is the better of epochs 3 and 4 (the loss falls:
    // 4); without a switch the loss falls every epoch, best.pt is also 4.
    EXPECT_EQ(zoo::Trainer::inspect(dir.path / "best.pt").epochs, 4);
  }
  // A switch the trainer is not told about: the 1000x losses never beat
  // epoch 2's, and best.pt stays there.
  class Silent : public SwitchingModel {
   public:
    Silent() : SwitchingModel(2) {}
    bool begin_epoch(int64_t epoch) override {
      SwitchingModel::begin_epoch(epoch);
      return false;
    }
  };
  zoo::test::TempDir dir;
  torch::manual_seed(1);
  Silent silent;
  zoo::Trainer trainer(options(4), dir.path, "abc", nullptr, nullptr);
  trainer.fit(silent, train, &val, false);
  EXPECT_EQ(zoo::Trainer::inspect(dir.path / "best.pt").epochs, 2);
}

TEST(Trainer, SameSeedGivesBitIdenticalLosses) {
  at::set_num_threads(1);
  auto run = [] {
    zoo::test::TempDir dir;
    torch::manual_seed(5);
    TinyModel model;
    Source train(5, 9);
    return losses(zoo::Trainer(options(3), dir.path, "h", nullptr, nullptr)
                      .fit(model, train, nullptr, false));
  };
  std::vector<double> a = run(), b = run();
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(a[i], b[i]);  // bit-identical
}

TEST(Trainer, InterruptSavesAndResumeContinuesExactly) {
  at::set_num_threads(1);
  zoo::test::TempDir straight_dir, split_dir;
  torch::manual_seed(2);
  TinyModel straight;
  Source s1(6, 1);
  auto full = zoo::Trainer(options(3), straight_dir.path, "h", nullptr, nullptr)
                  .fit(straight, s1, nullptr, false);

  torch::manual_seed(2);
  TinyModel model;
  Source s2(6, 1);
  s2.interrupt_epoch_ = 1, s2.interrupt_batch_ = 3;  // Ctrl-C in the middle of epoch 2
  zoo::Trainer trainer(options(3), split_dir.path, "h", nullptr, nullptr);
  auto first = trainer.fit(model, s2, nullptr, false);
  zoo::InterruptGuard::clear();
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.completed_epochs, 1);
  s2.interrupt_epoch_ = -1;
  // The interrupted epoch's seconds so far travel in last.pt and count in
  // the resumed epoch's time (timing.json, the wall-time tables).
  const double before = zoo::Trainer::inspect(split_dir.path / "last.pt").partial_seconds;
  EXPECT_GT(before, 0.0);

  torch::manual_seed(99);  // the checkpoint, not the seed, decides now
  TinyModel resumed;
  auto second = trainer.fit(resumed, s2, nullptr, true);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.completed_epochs, 3);
  ASSERT_EQ(second.epochs.size(), 2u);
  EXPECT_EQ(second.epochs[0].train.at("total"), full.epochs[1].train.at("total"));
  EXPECT_EQ(second.epochs[1].train.at("total"), full.epochs[2].train.at("total"));
  EXPECT_GE(second.epochs[0].seconds, before);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(
        torch::equal(resumed.module()->parameters()[i], straight.module()->parameters()[i]));
  }
}

TEST(Trainer, ResumeErrors) {
  zoo::test::TempDir dir;
  TinyModel model;
  Source train(2, 1);
  EXPECT_EQ(
      error_of([&] {
        zoo::Trainer(options(1), dir.path, "h", nullptr, nullptr).fit(model, train, nullptr, true);
      }),
      (dir.path / "last.pt").string() + ": checkpoint not found");
  zoo::Trainer(options(1), dir.path, "h", nullptr, nullptr).fit(model, train, nullptr, false);
  std::string e = error_of([&] {
    zoo::Trainer(options(2), dir.path, "other", nullptr, nullptr).fit(model, train, nullptr, true);
  });
  EXPECT_NE(e.find("trained with config hash h, this config has other"), std::string::npos) << e;
  auto junk = dir.write("junk.pt", "not a checkpoint");
  e = error_of([&] { zoo::Trainer::load_model(model, junk); });
  EXPECT_EQ(e.rfind(junk.string() + ": not a zoo checkpoint", 0), 0u) << e;
}

namespace {
// One parameter 'b' of a given width: a checkpoint of one width does not
// fit a model of another (LibTorch's load alone would resize it).
class WidthModel : public zoo::Model {
 public:
  explicit WidthModel(int64_t width) : net_(std::make_shared<torch::nn::Module>()) {
    net_->register_parameter("b", torch::zeros({width}));
  }
  std::string name() const override { return "width"; }
  std::shared_ptr<torch::nn::Module> module() override { return net_; }
  zoo::Prediction predict(const zoo::Batch&, const zoo::PredictOptions&) override { return {}; }

 private:
  std::shared_ptr<torch::nn::Module> net_;
};
}  // namespace

TEST(Trainer, ACheckpointOfOtherShapesIsOneLineNamingTheParameter) {
  zoo::test::TempDir dir;
  WidthModel two(2), three(3);
  zoo::Trainer::save_model(two, dir.path / "two.pt", "h");
  const std::string e = error_of([&] { zoo::Trainer::load_model(three, dir.path / "two.pt"); });
  EXPECT_EQ(e, (dir.path / "two.pt").string() +
                   ": does not fit model 'width': 'b' is [2] in the checkpoint, [3] in the model "
                   "this config builds (trained with another config or --profile?)");
  WidthModel same(2);
  zoo::Trainer::load_model(same, dir.path / "two.pt");  // the same shapes load
  EXPECT_EQ(same.module()->named_parameters()["b"].sizes(), (std::vector<int64_t>{2}));
}

TEST(Trainer, SaveModelWritesACheckpointThatLoadModelReads) {
  zoo::test::TempDir dir;
  TinyModel trained, fresh;
  {
    torch::NoGradGuard no_grad;
    trained.module()->parameters()[0].fill_(0.75);
    trained.module()->parameters()[1].fill_(-2.0);
  }
  zoo::Trainer::save_model(trained, dir.path / "sub/model.pt", "h1");
  EXPECT_FALSE(torch::equal(fresh.module()->parameters()[0], trained.module()->parameters()[0]));
  zoo::Trainer::load_model(fresh, dir.path / "sub/model.pt", "h1");
  for (std::size_t i = 0; i < 2; ++i)
    EXPECT_TRUE(torch::equal(fresh.module()->parameters()[i], trained.module()->parameters()[i]));
  const auto info = zoo::Trainer::inspect(dir.path / "sub/model.pt");
  EXPECT_EQ(info.epochs, 0);
  EXPECT_EQ(info.config_hash, "h1");
  EXPECT_NE(error_of([&] {
              zoo::Trainer::load_model(fresh, dir.path / "sub/model.pt", "h2");
            }).find("trained with config hash h1, this config has h2"),
            std::string::npos);
  // Nothing half-written beside it.
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path / "sub"))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  // An unwritable place is one line naming the file.
  dir.write("blocker", "a file where a folder should be");
  EXPECT_EQ(error_of([&] {
              zoo::Trainer::save_model(trained, dir.path / "blocker/model.pt");
            }).rfind((dir.path / "blocker/model.pt").string() + ": cannot write checkpoint", 0),
            0u);
}

// A checkpoint carries its checksum: one flipped bit anywhere, or a cut,
// is named in one line and never loaded; one written before checksums (no
// trailer) still loads.
TEST(Trainer, DamagedCheckpointIsNamedNotLoaded) {
  zoo::test::TempDir dir;
  TinyModel model;
  const std::filesystem::path file = dir.path / "model.pt";
  zoo::Trainer::save_model(model, file, "h1");
  const std::string bytes = zoo::test::read_file(file);
  auto load = [&](const std::string& content) {
    dir.write("model.pt", content);
    return error_of([&] { zoo::Trainer::load_model(model, file, "h1"); });
  };
  for (std::size_t at : {std::size_t{0}, bytes.size() / 3, bytes.size() / 2, bytes.size() - 25}) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x01);
    const std::string e = load(flipped);
    EXPECT_EQ(e.rfind(file.string() + ": damaged: its checksum does not match", 0), 0u) << at << e;
    EXPECT_EQ(e.find('\n'), std::string::npos);
  }
  const std::string cut = load(bytes.substr(0, bytes.size() * 2 / 3));
  EXPECT_EQ(cut.rfind(file.string() + ": not a zoo checkpoint", 0), 0u) << cut;
  EXPECT_EQ(load(bytes), "(no error)");
  ASSERT_EQ(bytes.rfind("\nzoo-crc32 "), bytes.size() - 20);
  const std::string legacy = bytes.substr(0, bytes.size() - 20);  // from before checksums
  EXPECT_EQ(load(legacy), "(no error)");
  // Without the trailer, the zip archive's own CRCs catch a flipped byte of
  // data, and its directory is checked before LibTorch reads it.
  std::string flipped = legacy;
  auto u16 = [&](std::size_t at) {
    return static_cast<std::size_t>(static_cast<unsigned char>(legacy[at])) |
           static_cast<std::size_t>(static_cast<unsigned char>(legacy[at + 1])) << 8;
  };
  const std::size_t first_data = 30 + u16(26) + u16(28);  // after the first local header
  flipped[first_data] = static_cast<char>(flipped[first_data] ^ 0x01);
  const std::string e = load(flipped);
  EXPECT_EQ(e.rfind(file.string() + ": damaged: the checksum of its entry '", 0), 0u) << e;
  std::string no_directory = legacy;
  no_directory.replace(no_directory.rfind("PK\x05\x06"), 4, "XXXX");
  EXPECT_EQ(
      load(no_directory),
      file.string() + ": not a zoo checkpoint (damaged zip archive: no end of central directory)");
  // A zip archive that is not a zoo checkpoint: one line, no LibTorch trace.
  torch::serialize::OutputArchive other;
  other.write("something", torch::ones({2}));
  other.save_to(file.string());
  const std::string foreign = error_of([&] { zoo::Trainer::inspect(file); });
  EXPECT_EQ(foreign.rfind(file.string() + ": not a zoo checkpoint (", 0), 0u) << foreign;
  EXPECT_EQ(foreign.find('\n'), std::string::npos);
  EXPECT_NE(error_of([&] { zoo::Trainer::inspect(dir.path); }).find("is a folder"),
            std::string::npos);
}

TEST(Trainer, NonFiniteLossIsAnErrorNamingTheBatch) {
  zoo::test::TempDir dir;
  TinyModel model;
  model.poison_ = true;
  Source train(2, 1);
  EXPECT_EQ(
      error_of([&] {
        zoo::Trainer(options(1), dir.path, "h", nullptr, nullptr).fit(model, train, nullptr, false);
      }),
      "epoch 1 batch 0: loss term 'mse' is nan (try a lower lr or grad_clip)");
}

TEST(Trainer, RunsTheLossProductsInTheConfiguredPrecision) {
  at::set_num_threads(1);
  for (auto precision : {zoo::Precision::kFloat32, zoo::Precision::kBFloat16}) {
    zoo::test::TempDir dir;
    TinyModel model;
    Source train(2, 3);
    zoo::TrainOptions o = options(1);
    o.precision = precision;
    zoo::Trainer(o, dir.path, "h", nullptr, nullptr).fit(model, train, nullptr, false);
    EXPECT_EQ(model.product_type_,
              precision == zoo::Precision::kBFloat16 ? torch::kBFloat16 : torch::kFloat);
  }
  EXPECT_EQ(torch::mm(torch::ones({1, 2}), torch::ones({2, 1})).scalar_type(), torch::kFloat);
}

TEST(Trainer, OptionsFromConfigRejectBadValues) {
  auto opts = zoo::TrainOptions::from_config(
      zoo::Config::parse("[train]\nepochs = 3\nlr = 0.01\nlr_decay = 0.5\n", "t.toml")
          .table("train"));
  EXPECT_EQ(opts.epochs, 3);
  EXPECT_DOUBLE_EQ(opts.lr, 0.01);
  EXPECT_DOUBLE_EQ(opts.lr_decay, 0.5);
  auto bad = [](const std::string& body) {
    return error_of([&] {
      zoo::TrainOptions::from_config(
          zoo::Config::parse("[train]\n" + body, "t.toml").table("train"));
    });
  };
  EXPECT_EQ(bad("epochs = 0\n"), "t.toml: train.epochs: expected an integer >= 1, got 0");
  EXPECT_EQ(bad("lr = -1\n"), "t.toml: train.lr: expected a number > 0, got -1");
  EXPECT_EQ(bad("lr_decay = 1.5\n"),
            "t.toml: train.lr_decay: expected a number in (0, 1], got 1.5");
  EXPECT_EQ(bad("lr_step = 0\n"), "t.toml: train.lr_step: expected an integer >= 1, got 0");
  EXPECT_EQ(bad("grad_clip = -2\n"),
            "t.toml: train.grad_clip: expected a number >= 0 (0 = off), got -2");
  EXPECT_EQ(bad("weight_decay = -1\n"),
            "t.toml: train.weight_decay: expected a number >= 0, got -1");
  EXPECT_EQ(bad("epochs = 'ten'\n"), "t.toml: train.epochs: expected an integer, got a string");
  EXPECT_EQ(bad("patience = -1\n"), "t.toml: train.patience: expected an integer >= 0, got -1");
  EXPECT_EQ(bad("min_delta = -0.5\n"), "t.toml: train.min_delta: expected a number >= 0, got -0.5");
  EXPECT_EQ(bad("patience = 2.5\n"), "t.toml: train.patience: expected an integer, got a float");
  EXPECT_EQ(bad("precision = 'fp16'\n"),
            "t.toml: train.precision: expected \"fp32\", \"bf16\", \"bf16-recurrent\" or \"auto\", "
            "got \"fp16\"");
  EXPECT_EQ(bad("precision = 16\n"), "t.toml: train.precision: expected a string, got an integer");
  EXPECT_EQ(opts.precision, zoo::Precision::kFloat32);  // the default
  EXPECT_EQ(zoo::TrainOptions::from_config(
                zoo::Config::parse("[train]\nprecision = 'bf16'\n", "t.toml").table("train"))
                .precision,
            zoo::Precision::kBFloat16);
  auto early = zoo::TrainOptions::from_config(
      zoo::Config::parse("[train]\npatience = 4\nmin_delta = 0.01\n", "t.toml").table("train"));
  EXPECT_EQ(early.patience, 4);
  EXPECT_DOUBLE_EQ(early.min_delta, 0.01);
}

// With a min_delta no epoch can beat, every epoch after the first is
// "without an improvement": patience 2 stops after epoch 3, best.pt is
// epoch 1, and the stop survives a resume.
TEST(Trainer, EarlyStoppingEndsAfterPatienceEpochsWithoutImprovement) {
  at::set_num_threads(1);
  zoo::test::TempDir dir;
  torch::manual_seed(1);
  TinyModel model;
  Source train(6, 3), val(2, 4);
  zoo::TrainOptions o = options(10);
  o.patience = 2, o.min_delta = 1e9;
  std::ostringstream log;
  zoo::Trainer trainer(o, dir.path, "h", nullptr, &log);
  zoo::TrainResult r = trainer.fit(model, train, &val, false);
  EXPECT_EQ(r.epochs.size(), 3u);
  EXPECT_EQ(r.completed_epochs, 3);
  EXPECT_EQ(r.best_epoch, 1);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_NE(log.str().find("# early stop after epoch 3: 2 epochs without an improvement"),
            std::string::npos)
      << log.str();
  const auto last = zoo::Trainer::inspect(dir.path / "last.pt");
  EXPECT_TRUE(last.stopped_early);
  EXPECT_TRUE(last.finished(10));
  EXPECT_EQ(last.best_epoch, 1);
  ASSERT_EQ(last.curve.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {  // the curve is the epochs' logged totals
    EXPECT_EQ(last.curve[i].epoch, static_cast<int64_t>(i + 1));
    EXPECT_EQ(last.curve[i].train, r.epochs[i].train.at("total"));
    EXPECT_EQ(last.curve[i].val, r.epochs[i].val.at("total"));
    EXPECT_EQ(last.curve[i].lr, r.epochs[i].lr);
  }
  EXPECT_EQ(zoo::Trainer::inspect(dir.path / "best.pt").epochs, 1);
  zoo::TrainResult again = trainer.fit(model, train, &val, true);
  EXPECT_TRUE(again.epochs.empty());
  EXPECT_TRUE(again.stopped_early);

  // Patience off: every epoch runs and training is finished at the maximum.
  {
    zoo::test::TempDir other;
    torch::manual_seed(1);
    TinyModel m;
    zoo::TrainOptions p = options(5);
    p.min_delta = 1e9;
    zoo::TrainResult all =
        zoo::Trainer(p, other.path, "h", nullptr, nullptr).fit(m, train, &val, false);
    EXPECT_EQ(all.epochs.size(), 5u);
    EXPECT_FALSE(all.stopped_early);
    EXPECT_FALSE(zoo::Trainer::inspect(other.path / "last.pt").finished(6));
    EXPECT_TRUE(zoo::Trainer::inspect(other.path / "last.pt").finished(5));
  }
  // min_delta 0, patience 2: the stop epoch is where the logged validation
  // losses say (a best so far, then 2 epochs without a lower one), or the maximum.
  zoo::test::TempDir other;
  torch::manual_seed(1);
  TinyModel m;
  zoo::TrainOptions p = options(12);
  p.lr = 0.5, p.lr_decay = 1.0, p.patience = 2;
  zoo::TrainResult r2 =
      zoo::Trainer(p, other.path, "h", nullptr, nullptr).fit(m, train, &val, false);
  double best = INFINITY;
  int64_t best_epoch = 0, stop = 12;
  for (std::size_t e = 0; e < r2.epochs.size(); ++e) {
    const double v = r2.epochs[e].val.at("total");
    if (v < best) best = v, best_epoch = static_cast<int64_t>(e + 1);
    if (static_cast<int64_t>(e + 1) - best_epoch >= 2) {
      stop = static_cast<int64_t>(e + 1);
      break;
    }
  }
  EXPECT_EQ(r2.completed_epochs, stop);
  EXPECT_EQ(r2.best_epoch, best_epoch);
  EXPECT_EQ(r2.stopped_early, stop < 12);
}

// A model with a pre-training phase (final_objective_epoch 4): early
// stopping waits for the last objective, whose first epoch starts the
// patience count afresh.
TEST(Trainer, EarlyStoppingWaitsForTheLastObjective) {
  at::set_num_threads(1);
  class Pretrained : public SwitchingModel {
   public:
    Pretrained() : SwitchingModel(4) {}
    int64_t final_objective_epoch() const override { return 4; }
  };
  zoo::test::TempDir dir;
  torch::manual_seed(1);
  Pretrained model;
  Source train(6, 3), val(2, 4);
  zoo::TrainOptions o = options(12);
  o.patience = 2, o.min_delta = 1e9;
  zoo::TrainResult r =
      zoo::Trainer(o, dir.path, "h", nullptr, nullptr).fit(model, train, &val, false);
  EXPECT_EQ(r.completed_epochs, 7);  // 4 pre-training epochs, then 1 best and 2 without
  EXPECT_EQ(r.best_epoch, 5);
  EXPECT_TRUE(r.stopped_early);
}
