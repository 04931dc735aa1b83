// Reading and windowing speed in rows per second (issue: at least one
// million rows per second per core). Run with one thread of work: the
// readers are single-threaded.
//   build/bench/zoo_datasets_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <cstdio>

#include <filesystem>

#include <zoo/datasets/highd.h>
#include <zoo/datasets/ngsim.h>
#include <zoo/datasets/synthetic/simulator.h>
#include <zoo/datasets/synthetic/writers.h>
#include <zoo/datasets/window.h>

namespace fs = std::filesystem;
using namespace zoo::data;

namespace {

const fs::path kSample = fs::path(ZOO_SOURCE_DIR) / "datasets/samples/us101_sample.csv.gz";

// The sample decompressed once: the downloaded NGSIM files are plain CSV.
const fs::path& plain_sample() {
  static const fs::path file = [] {
    fs::path f = fs::temp_directory_path() / "zoo-bench-us101_sample.csv";
    gzFile gz = gzopen(kSample.c_str(), "rb");
    std::FILE* out = std::fopen(f.c_str(), "wb");
    std::vector<char> buffer(1 << 20);
    for (int n; (n = gzread(gz, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0;) {
      std::fwrite(buffer.data(), 1, static_cast<std::size_t>(n), out);
    }
    std::fclose(out);
    gzclose(gz);
    return f;
  }();
  return file;
}

int64_t rows(const std::vector<Recording>& recordings) {
  int64_t n = 0;
  for (const Recording& r : recordings) {
    for (const Track& t : r.tracks)
      n += static_cast<int64_t>(t.size());
  }
  return n;
}

// The US-101 sample (102,462 rows): range(0) = 0 plain CSV, 1 as it ships (.gz).
void NgsimRead(benchmark::State& state) {
  const fs::path file = state.range(0) ? kSample : plain_sample();
  int64_t n = 0;
  for (auto _ : state) {
    NgsimStats stats;
    auto recordings = read_ngsim({file}, NgsimOptions{}, &stats);
    benchmark::DoNotOptimize(recordings);
    n += stats.rows;
  }
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(NgsimRead)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Reading (plain CSV) plus windowing (stride 1 frame, as dense as the paper's
// preprocessing gets), counted in input rows.
void NgsimReadAndWindow(benchmark::State& state) {
  int64_t n = 0, windows = 0;
  WindowOptions w;
  w.stride = static_cast<int>(state.range(0));
  for (auto _ : state) {
    NgsimStats stats;
    auto recordings = read_ngsim({plain_sample()}, NgsimOptions{}, &stats);
    for (const Recording& r : recordings)
      windows += static_cast<int64_t>(build_windows(r, w, SplitOptions{}).size());
    n += stats.rows;
  }
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
  state.counters["windows/s"] =
      benchmark::Counter(static_cast<double>(windows), benchmark::Counter::kIsRate);
}
BENCHMARK(NgsimReadAndWindow)->Arg(1)->Arg(10)->Unit(benchmark::kMillisecond);

// HighD layout: the simulator's default 10 minutes at 25 Hz, read and
// resampled to 10 Hz, then windowed.
void HighdReadAndWindow(benchmark::State& state) {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / "zoo-bench-highd";
    if (!fs::exists(d / "01_tracks.csv")) {
      synthetic::SimulationOptions o;
      o.frame_rate = 25.0;
      synthetic::write_highd(synthetic::simulate(o), d, 1);
    }
    return d;
  }();
  int64_t n = 0;
  for (auto _ : state) {
    auto recordings = read_highd({dir / "01_tracks.csv"}, HighdOptions{});
    int64_t windows = 0;
    for (const Recording& r : recordings)
      windows += static_cast<int64_t>(build_windows(r, WindowOptions{}, SplitOptions{}).size());
    benchmark::DoNotOptimize(windows);
    n += rows(recordings) * 5 / 2;  // input rows at 25 Hz
  }
  state.counters["rows/s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(HighdReadAndWindow)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
