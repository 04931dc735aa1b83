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

// Bump when the window rules change: old caches rebuild. (A new file layout
// changes kMagic in window_cache.cpp instead, which leaves the key, and so
// the training hashes of trained checkpoints, as they are.)
inline constexpr int kWindowBuilderVersion = 4;  // 4: causal HighD resampling (issue 14)

// Writes atomically (temporary file + rename); throws zoo::Error.
void save_window_set(const std::filesystem::path& file, const WindowSet& set,
                     const std::string& key);

// The cached set, or nullopt when the file is missing, has another key or
// is damaged (`why` then says which, for a log line).
std::optional<WindowSet> load_window_set(const std::filesystem::path& file, const std::string& key,
                                         std::string* why = nullptr);

// The same from the file's bytes (what load_window_set reads; the fuzz
// target's entry): checksum, layout and that every window indexes a track
// and sample of its recording are checked.
std::optional<WindowSet> parse_window_set(const std::string& file_bytes, const std::string& key,
                                          std::string* why = nullptr);

}  // namespace zoo::data
