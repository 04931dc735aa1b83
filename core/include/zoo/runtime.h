#pragma once
// Process-wide settings a command applies once at start-up.
#include <filesystem>
#include <string>

namespace zoo {

// Sets LibTorch's intra-op (and OpenMP/BLAS) thread count; 0 = all cores.
// Returns the count in effect.
int set_threads(int threads);

// Writes `content` to `path` through a temporary file in the same folder and
// a rename, so a reader never sees half a file. Throws zoo::Error.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);

}  // namespace zoo
