#pragma once
// A file written under a temporary name in the same folder and renamed into
// place on commit(), so a reader never sees half a file. Buffered; every
// failure throws zoo::Error naming the target file.
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace zoo {

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();  // removes the temporary file unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Text to append; flushed to disk in large blocks.
  std::string& buffer() { return buffer_; }
  void flush_if_large();
  void commit();

 private:
  void flush();
  void write(const char* data, std::size_t size);
  [[noreturn]] void fail(const std::string& what) const;

  std::filesystem::path target_, temp_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  bool committed_ = false;
};

// Creates `dir` (and parents) or throws zoo::Error naming it.
void ensure_directory(const std::filesystem::path& dir);

}  // namespace zoo
