#pragma once
// Small string helpers shared by the registry, the config and the CLI.
#include <string>
#include <string_view>
#include <vector>

namespace zoo {

// Levenshtein distance between two strings.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `name` by edit distance, or "" when none is
// close enough to be a plausible misspelling (distance > max(2, |name|/2)).
std::string closest_match(std::string_view name, const std::vector<std::string>& candidates);

std::string join(const std::vector<std::string>& parts, std::string_view separator);

}  // namespace zoo
