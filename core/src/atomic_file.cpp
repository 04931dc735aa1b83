#include "zoo/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <unistd.h>

#include "zoo/error.h"

namespace zoo {

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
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

void AtomicFile::flush() {
  if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size())
    fail(std::strerror(errno));
  buffer_.clear();
}

void AtomicFile::flush_if_large() {
  if (buffer_.size() >= (1u << 20)) flush();
}

void AtomicFile::commit() {
  flush();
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
