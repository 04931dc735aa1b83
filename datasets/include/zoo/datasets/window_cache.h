#pragma once
// The on-disk window cache: a dataset's recordings and windows in one
// binary file, stamped with a key (the hash of the dataset config and the
// builder version). A file with another key, or a damaged one, is not used.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zoo/datasets/recording.h"
#include "zoo/datasets/window.h"

namespace zoo::data {

struct WindowSet {
  std::vector<Recording> recordings;
  std::vector<Window> windows;
};

// Bump when the window rules or the file layout change: old caches rebuild.
inline constexpr int kWindowBuilderVersion = 4;  // 4: causal HighD resampling (issue 14)

// Writes atomically (temporary file + rename); throws zoo::Error.
void save_window_set(const std::filesystem::path& file, const WindowSet& set,
                     const std::string& key);

// The cached set, or nullopt when the file is missing, has another key or
// is damaged (`why` then says which, for a log line).
std::optional<WindowSet> load_window_set(const std::filesystem::path& file, const std::string& key,
                                         std::string* why = nullptr);

}  // namespace zoo::data
