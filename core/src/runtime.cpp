#include "zoo/runtime.h"

#include <ATen/Parallel.h>
#include <fmt/format.h>

#include <thread>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "zoo/atomic_file.h"
#include "zoo/error.h"

namespace zoo {

int set_threads(int threads) {
  if (threads < 0)
    throw Error(fmt::format("--threads: expected 0 (all cores) or more, got {}", threads));
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  at::set_num_threads(threads);
  return at::get_num_threads();
}

void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);              // big blocks come from the heap too ...
  mallopt(M_TRIM_THRESHOLD, 1 << 30);  // ... and stay there when freed
#endif
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  if (path.has_parent_path()) ensure_directory(path.parent_path());
  AtomicFile file(path);
  file.buffer() = content;
  file.commit();
}

}  // namespace zoo
