#pragma once
// Fast CSV number formatting (std::to_chars; no locale).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>

namespace zoo::data::synthetic {

// `value` with `decimals` digits after the point; never prints "-0.00".
inline void put(std::string& out, double value, int decimals) {
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  out.append(buf, r.ptr);
}

inline void put(std::string& out, std::int64_t value) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

}  // namespace zoo::data::synthetic
