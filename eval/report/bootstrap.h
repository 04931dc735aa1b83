#pragma once
// Paired bootstrap of RMSE differences (DESIGN §7 intervals): two runs
// scored on the same windows, their per-window squared errors
// (window_errors.csv beside each metrics.json, eval::WindowErrors) and the
// difference RMSE_a(h) - RMSE_b(h) with a percentile interval from
// resampling the windows with replacement (the same resample for both runs
// and every horizon, so the pairing is kept). Torch-free.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace zoo::cli {

// window_errors.csv read back.
struct WindowErrorTable {
  std::vector<int64_t> windows;  // window ids, in file order
  std::vector<int> horizons;     // frame numbers
  // Per protocol name ("point", "best-of-K", ...): windows x horizons, row
  // major, NaN where the window does not observe the horizon.
  std::map<std::string, std::vector<double>> squared;
  // Per protocol, each window's ADE and FDE (m; NaN where unobserved);
  // empty in files written before they were kept.
  std::map<std::string, std::vector<double>> ade, fde;
};

// Throws zoo::Error "FILE:LINE: ..." naming what was expected.
WindowErrorTable read_window_errors(const std::filesystem::path& file);

struct BootstrapOptions {
  int64_t resamples = 1000;
  uint64_t seed = 0;
  double level = 0.95;
};

struct PairedDifference {
  int horizon = 0;
  int64_t windows = 0;       // observed by both at this horizon
  double difference = 0;     // RMSE_a - RMSE_b on all those windows (m)
  double low = 0, high = 0;  // the percentile interval of the difference
  bool excludes_zero() const { return low > 0 || high < 0; }
};

// Per horizon of `a` (which `b` must share), for `protocol`. Throws
// zoo::Error when the runs were scored on other windows, lack the protocol,
// or have no horizon in common.
std::vector<PairedDifference> paired_bootstrap(const WindowErrorTable& a, const WindowErrorTable& b,
                                               const std::string& protocol,
                                               const BootstrapOptions& options);

// The difference of a mean per-window error ("ade" or "fde") between two
// runs, averaged over datasets: per dataset the mean of a - b over the
// windows both observe, then the mean of those over the datasets (the
// pedestrian literature's average of per-scene ADEs). The interval
// resamples each dataset's windows with replacement, independently.
struct MeanDifference {
  int64_t windows = 0;  // observed by both, over all datasets
  double difference = 0, low = 0, high = 0;
  bool excludes_zero() const { return low > 0 || high < 0; }
};
// `pairs`: (run a, run b) per dataset. Throws zoo::Error when a pair was
// scored on other windows, lacks the protocol or has no `quantity` column.
MeanDifference paired_bootstrap_mean(
    const std::vector<std::pair<const WindowErrorTable*, const WindowErrorTable*>>& pairs,
    const std::string& protocol, const std::string& quantity, const BootstrapOptions& options);

// A uniform integer in [0, n) from a 64-bit draw, the same on every
// platform (multiply-shift; no std:: distribution, whose output varies).
uint64_t uniform_below(uint64_t draw, uint64_t n);

}  // namespace zoo::cli
