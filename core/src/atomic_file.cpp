#include "zoo/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <signal.h>
#include <unistd.h>

#include "zoo/error.h"
#include "zoo/runtime.h"

namespace zoo {

namespace {

// Removes the temporary files of `target` left by writers that were killed
// (".NAME.tmpPID" whose process is gone), so that kills do not pile them up.
void remove_stale_temporaries(const std::filesystem::path& target) {
  const std::string prefix = "." + target.filename().string() + ".tmp";
  std::error_code ec;
  const std::filesystem::path dir =
      target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid.size() > 9) continue;
    const pid_t owner = static_cast<pid_t>(std::stol(pid));
    if (owner != ::getpid() && ::kill(owner, 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      std::filesystem::remove(it->path(), ignored);
    }
  }
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  remove_stale_temporaries(target_);
  temp_ = target_;
  temp_.replace_filename("." + target_.filename().string() + ".tmp" + std::to_string(::getpid()));
  file_ = std::fopen(temp_.c_str(), "wb");
  if (!file_) fail(std::strerror(errno));
  buffer_.reserve(1 << 21);
}

AtomicFile::~AtomicFile() {
  if (file_) std::fclose(file_);
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::fail(const std::string& what) const {
  throw Error("cannot write " + target_.string() + ": " + what);
}

void AtomicFile::write(const char* data, std::size_t size) {
  if (size > 0 && std::fwrite(data, 1, size, file_) != size) fail(std::strerror(errno));
}

void AtomicFile::flush() {
  write(buffer_.data(), buffer_.size());
  buffer_.clear();
}

void AtomicFile::flush_if_large() {
  if (buffer_.size() >= (1u << 20)) flush();
}

void AtomicFile::commit() {
  // Half the bytes, then the crash tests' "killed while writing" point
  // (zoo/runtime.h), then the rest.
  const std::size_t half = buffer_.size() / 2;
  write(buffer_.data(), half);
  if (std::fflush(file_) != 0) fail(std::strerror(errno));
  crash_point("write:" + target_.filename().string());
  write(buffer_.data() + half, buffer_.size() - half);
  buffer_.clear();
  // On disk before the rename, so that a power cut leaves the old file or
  // the new one, never an empty one.
  if (std::fflush(file_) != 0 || ::fsync(::fileno(file_)) != 0) fail(std::strerror(errno));
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) fail(std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(temp_, target_, ec);
  if (ec) fail(ec.message());
  committed_ = true;
}

void ensure_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error("cannot create folder " + dir.string() + ": " +
                (ec ? ec.message() : std::string("not a folder")));
}

}  // namespace zoo
