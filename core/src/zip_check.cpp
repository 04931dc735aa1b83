#include "zip_check.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>

#include "zoo/checksum.h"
#include "zoo/error.h"

namespace zoo::detail {
namespace {

constexpr uint32_t kLocalHeader = 0x04034b50, kCentralHeader = 0x02014b50;
constexpr uint32_t kEnd = 0x06054b50, kEnd64 = 0x06064b50, kLocator64 = 0x07064b50;

// Little-endian reads at a checked offset of the archive.
class Bytes {
 public:
  Bytes(std::string_view bytes, const std::string& source) : b_(bytes), source_(source) {}
  uint64_t u(uint64_t at, int width) const {
    if (at > b_.size() || static_cast<uint64_t>(width) > b_.size() - at)
      fail("a record past its end");
    uint64_t v = 0;
    for (int i = width - 1; i >= 0; --i)
      v = (v << 8) | static_cast<unsigned char>(b_[static_cast<std::size_t>(at) + i]);
    return v;
  }
  uint64_t size() const { return b_.size(); }
  std::string_view slice(uint64_t at, uint64_t n) const {
    if (at > b_.size() || n > b_.size() - at) fail("an entry past the end of the file");
    return b_.substr(static_cast<std::size_t>(at), static_cast<std::size_t>(n));
  }
  [[noreturn]] void fail(const std::string& why) const {
    throw Error(fmt::format("{}: not a zoo checkpoint (damaged zip archive: {})", source_, why));
  }

 private:
  std::string_view b_;
  const std::string& source_;
};

struct Directory {
  uint64_t entries = 0, offset = 0, size = 0;
};

// The central directory's place, from the end record (and its zip64 form,
// which LibTorch always writes).
Directory find_directory(const Bytes& z) {
  if (z.size() < 22) z.fail("too short");
  uint64_t end = z.size() - 22;
  const uint64_t lowest = z.size() > 22 + 65535 ? z.size() - 22 - 65535 : 0;
  while (z.u(end, 4) != kEnd) {
    if (end == lowest) z.fail("no end of central directory");
    --end;
  }
  Directory d{z.u(end + 10, 2), z.u(end + 16, 4), z.u(end + 12, 4)};
  if (d.entries == 0xffff || d.offset == 0xffffffff || d.size == 0xffffffff) {
    if (end < 20 || z.u(end - 20, 4) != kLocator64) z.fail("no zip64 locator");
    const uint64_t end64 = z.u(end - 20 + 8, 8);
    if (z.u(end64, 4) != kEnd64) z.fail("no zip64 end of central directory");
    d = {z.u(end64 + 32, 8), z.u(end64 + 48, 8), z.u(end64 + 40, 8)};
  }
  if (d.offset > z.size() || d.size > z.size() - d.offset)
    z.fail("a central directory past its end");
  return d;
}

// The CRC-32 of a deflated entry (LibTorch compresses its code entries),
// inflated in blocks; nullopt when it does not inflate to `size` bytes.
std::optional<uint32_t> inflated_crc(std::string_view packed, uint64_t size) {
  z_stream z{};
  if (inflateInit2(&z, -MAX_WBITS) != Z_OK) return std::nullopt;  // raw deflate, as zip stores it
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data()));
  z.avail_in = static_cast<uInt>(std::min<std::size_t>(packed.size(), 1u << 30));
  unsigned char block[1 << 14];
  uLong crc = crc32(0L, Z_NULL, 0);
  uint64_t total = 0;
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = block;
    z.avail_out = sizeof block;
    rc = inflate(&z, Z_NO_FLUSH);
    const uInt got = static_cast<uInt>(sizeof block - z.avail_out);
    crc = crc32(crc, block, got);
    total += got;
    if (total > size || (rc == Z_OK && got == 0 && z.avail_in == 0)) rc = Z_DATA_ERROR;
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END || total != size) return std::nullopt;
  return static_cast<uint32_t>(crc);
}

}  // namespace

void check_zip_archive(std::string_view bytes, const std::string& source) {
  const Bytes z(bytes, source);
  const Directory d = find_directory(z);
  if (d.entries == 0) z.fail("no entries");
  uint64_t at = d.offset;
  for (uint64_t i = 0; i < d.entries; ++i) {
    if (z.u(at, 4) != kCentralHeader)
      z.fail(fmt::format("entry {} of {} is missing", i + 1, d.entries));
    const uint64_t method = z.u(at + 10, 2), crc = z.u(at + 16, 4);
    uint64_t packed = z.u(at + 20, 4), unpacked = z.u(at + 24, 4), local = z.u(at + 42, 4);
    const uint64_t name = z.u(at + 28, 2), extra = z.u(at + 30, 2), comment = z.u(at + 32, 2);
    // zip64 sizes and offset, in the order the entry's sentinels ask for them.
    uint64_t field = at + 46 + name;
    const uint64_t extra_end = field + extra;
    while (field + 4 <= extra_end &&
           (unpacked == 0xffffffff || packed == 0xffffffff || local == 0xffffffff)) {
      const uint64_t id = z.u(field, 2), length = z.u(field + 2, 2);
      uint64_t v = field + 4;
      if (id == 0x0001) {
        if (unpacked == 0xffffffff) unpacked = z.u(v, 8), v += 8;
        if (packed == 0xffffffff) packed = z.u(v, 8), v += 8;
        if (local == 0xffffffff) local = z.u(v, 8), v += 8;
        if (v > field + 4 + length) z.fail("a zip64 field shorter than its values");
      }
      field += 4 + length;
    }
    const std::string entry(z.slice(at + 46, name));
    if (method != 0 && method != 8)
      z.fail(fmt::format("entry '{}' is compressed by method {}", entry, method));
    if (method == 0 && packed != unpacked) z.fail(fmt::format("entry '{}' has two sizes", entry));
    if (z.u(local, 4) != kLocalHeader) z.fail(fmt::format("entry '{}' has no header", entry));
    const uint64_t data = local + 30 + z.u(local + 26, 2) + z.u(local + 28, 2);
    if (data > d.offset || packed > d.offset - data)
      z.fail(fmt::format("entry '{}' overlaps the directory", entry));
    const std::string_view stored = z.slice(data, packed);
    const std::optional<uint32_t> actual =
        method == 0 ? std::optional<uint32_t>(crc32_of(stored)) : inflated_crc(stored, unpacked);
    if (actual != crc)
      throw Error(
          fmt::format("{}: damaged: the checksum of its entry '{}' does not match", source, entry));
    at += 46 + name + extra + comment;
  }
  if (at > d.offset + d.size) z.fail("a central directory longer than it says");
}

}  // namespace zoo::detail
