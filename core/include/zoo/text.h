#pragma once
// Small string helpers shared by the registry, the config and the CLI.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace zoo {

// Levenshtein distance between two strings.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `name` by edit distance, or "" when none is
// close enough to be a plausible misspelling (distance > max(2, |name|/2)).
std::string closest_match(std::string_view name, const std::vector<std::string>& candidates);

// 64-bit FNV-1a of `data` as 16 hex digits: a stable content hash for cache
// keys and config hashes (not cryptographic).
std::string fnv1a_hex(std::string_view data);

std::string join(const std::vector<std::string>& parts, std::string_view separator);

// A tensor's sizes for messages: "[64, 9, 50, 2]" (t.sizes().vec()).
std::string shape_text(const std::vector<int64_t>& sizes);

// What a choice key takes, for messages and tables: "'a' or 'b'", or
// "one of 'a', 'b', 'c'".
std::string either_of(const std::vector<std::string>& choices);

// Whether `text` is well-formed UTF-8.
bool is_valid_utf8(std::string_view text);

// `text` safe inside a one-line message: control characters and bytes that
// are not UTF-8 written as \n, \t, \xNN; everything else as it is.
std::string printable(std::string_view text);

}  // namespace zoo
