#pragma once
// Checks a zip archive (what LibTorch's serializer writes) before LibTorch's
// own reader sees it: the end-of-directory records, every entry of the
// central directory within the file, stored (not compressed), and its data
// matching the entry's CRC-32. LibTorch's reader trusts these and crashes on
// some damaged files (found by fuzzing the checkpoint loader); after this
// check it only sees archives whose every byte of data is what was written.
#include <string>
#include <string_view>

namespace zoo::detail {

// Throws zoo::Error "SOURCE: not a zoo checkpoint (WHY)" or "SOURCE: damaged:
// ..." naming the first problem.
void check_zip_archive(std::string_view bytes, const std::string& source);

}  // namespace zoo::detail
