#pragma once
// Checksums in the files zoo writes, so that a reader tells a damaged file
// (truncated, a flipped bit, a disk that lost a block) from a good one
// instead of loading garbage. The CRC-32 is zlib's.
//
// - Binary files (checkpoints, window caches) end with a 20-byte trailer,
//   "\nzoo-crc32 XXXXXXXX\n", the CRC of every byte before it. LibTorch's
//   archive reader ignores bytes after the zip directory, so a checkpoint
//   with its trailer still loads in Python's torch.load.
// - JSON objects (metrics.json, manifest.json) end with a member
//   "crc32": "XXXXXXXX", the CRC of the object as written without it, so
//   the file is still JSON for every other tool.
//
// A file without a trailer or member (written before checksums, or edited
// by hand into another layout) is read unchecked; the readers that need one
// (the window cache) say so themselves.
#include <cstdint>
#include <string>
#include <string_view>

namespace zoo {

uint32_t crc32_of(std::string_view bytes);

// `bytes` with its trailer appended.
std::string with_crc_trailer(std::string bytes);

// The bytes before the trailer. Throws zoo::Error "SOURCE: damaged: its
// checksum does not match ..." when the trailer disagrees with them.
// `*checked` (when given) says whether there was a trailer.
std::string_view without_crc_trailer(std::string_view bytes, const std::string& source,
                                     bool* checked = nullptr);

// A JSON object (as JsonWriter writes it, optionally followed by
// whitespace) with its "crc32" member added last.
std::string with_json_crc(std::string_view object);

// Throws zoo::Error "SOURCE: damaged: ..." when `text` ends with a "crc32"
// member that disagrees with the rest. Returns whether it had one.
bool check_json_crc(std::string_view text, const std::string& source);

}  // namespace zoo
