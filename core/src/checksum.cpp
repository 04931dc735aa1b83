#include "zoo/checksum.h"

#include <fmt/format.h>
#include <zlib.h>

#include <cstdlib>

#include "zoo/error.h"

namespace zoo {
namespace {

constexpr std::string_view kTrailerTag = "\nzoo-crc32 ";          // then 8 hex digits and '\n'
constexpr std::size_t kTrailerSize = kTrailerTag.size() + 8 + 1;  // 20
constexpr std::string_view kJsonKey = "\"crc32\":\"";             // then 8 hex digits, "\"}"

std::string hex(uint32_t crc) {
  return fmt::format("{:08x}", crc);
}

// The value of 8 lower-case hex digits, or -1.
int64_t parse_hex(std::string_view digits) {
  if (digits.size() != 8) return -1;
  int64_t v = 0;
  for (char c : digits) {
    int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (d < 0) return -1;
    v = v * 16 + d;
  }
  return v;
}

[[noreturn]] void damaged(const std::string& source, uint32_t stored, uint32_t actual) {
  throw Error(fmt::format(
      "{}: damaged: its checksum does not match its contents (crc32 {} stored, {} read; "
      "truncated, corrupted or edited: write it again)",
      source, hex(stored), hex(actual)));
}

std::string_view trim_end(std::string_view s) {
  while (!s.empty() &&
         (s.back() == '\n' || s.back() == '\r' || s.back() == ' ' || s.back() == '\t'))
    s.remove_suffix(1);
  return s;
}

}  // namespace

uint32_t crc32_of(std::string_view bytes) {
  uLong crc = ::crc32(0L, Z_NULL, 0);
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t left = bytes.size();
  while (left > 0) {  // zlib takes uInt lengths
    const uInt n = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    crc = ::crc32(crc, p, n);
    p += n, left -= n;
  }
  return static_cast<uint32_t>(crc);
}

std::string with_crc_trailer(std::string bytes) {
  const uint32_t crc = crc32_of(bytes);
  bytes += kTrailerTag;
  bytes += hex(crc);
  bytes += '\n';
  return bytes;
}

std::string_view without_crc_trailer(std::string_view bytes, const std::string& source,
                                     bool* checked) {
  if (checked) *checked = false;
  if (bytes.size() < kTrailerSize) return bytes;
  const std::string_view trailer = bytes.substr(bytes.size() - kTrailerSize);
  const int64_t stored = parse_hex(trailer.substr(kTrailerTag.size(), 8));
  if (trailer.substr(0, kTrailerTag.size()) != kTrailerTag || trailer.back() != '\n' || stored < 0)
    return bytes;
  const std::string_view payload = bytes.substr(0, bytes.size() - kTrailerSize);
  const uint32_t actual = crc32_of(payload);
  if (actual != static_cast<uint32_t>(stored))
    damaged(source, static_cast<uint32_t>(stored), actual);
  if (checked) *checked = true;
  return payload;
}

std::string with_json_crc(std::string_view object) {
  std::string_view body = trim_end(object);
  if (body.size() < 2 || body.front() != '{' || body.back() != '}')
    throw Error("with_json_crc: not a JSON object");
  const uint32_t crc = crc32_of(body);
  std::string out(body.substr(0, body.size() - 1));
  if (trim_end(out).back() != '{') out += ',';
  out += kJsonKey;
  out += hex(crc);
  out += "\"}";
  out += object.substr(body.size());  // the trailing newline, if any
  return out;
}

bool check_json_crc(std::string_view text, const std::string& source) {
  const std::string_view body = trim_end(text);
  const std::size_t tail = kJsonKey.size() + 8 + 2;  // "crc32":"XXXXXXXX"}
  if (body.size() < tail + 1 || body.substr(body.size() - 2) != "\"}") return false;
  const std::size_t key_at = body.size() - tail;
  if (body.substr(key_at, kJsonKey.size()) != kJsonKey) return false;
  const int64_t stored = parse_hex(body.substr(key_at + kJsonKey.size(), 8));
  if (stored < 0) return false;
  // The object as written without the member: drop it and the comma before.
  std::string_view before = trim_end(body.substr(0, key_at));
  if (!before.empty() && before.back() == ',') before.remove_suffix(1);
  const std::string original = std::string(before) + "}";
  const uint32_t actual = crc32_of(original);
  if (actual != static_cast<uint32_t>(stored))
    damaged(source, static_cast<uint32_t>(stored), actual);
  return true;
}

}  // namespace zoo
