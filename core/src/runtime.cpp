#include "zoo/runtime.h"

#include <ATen/Parallel.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <thread>

#include "zoo/error.h"

namespace zoo {

int set_threads(int threads) {
  if (threads < 0)
    throw Error(fmt::format("--threads: expected 0 (all cores) or more, got {}", threads));
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  at::set_num_threads(threads);
  return at::get_num_threads();
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  namespace fs = std::filesystem;
  fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot create folder: {}", dir.string(), ec.message()));
  fs::path tmp = dir / fmt::format(".{}.tmp.{}", path.filename().string(), ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw Error(fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::string reason = ec.message();
    fs::remove(tmp, ec);
    throw Error(fmt::format("{}: cannot replace: {}", path.string(), reason));
  }
}

}  // namespace zoo
