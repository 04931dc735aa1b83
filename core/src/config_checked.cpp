// Config's checked getters: a typed read plus a range check that fails with
// one line naming the file, the key and what was expected.
#include <cmath>

#include <fmt/format.h>

#include "zoo/config.h"
#include "zoo/text.h"

namespace zoo {

namespace {

int64_t at_least(const Config& c, const std::string& key, int64_t v, int64_t min) {
  if (v < min) c.fail(key, fmt::format("expected an integer >= {}, got {}", min, v));
  return v;
}

double positive(const Config& c, const std::string& key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) c.fail(key, fmt::format("expected a number > 0, got {}", v));
  return v;
}

}  // namespace

int64_t Config::get_int_at_least(const std::string& key, int64_t min) const {
  return at_least(*this, key, get_int(key), min);
}
int64_t Config::get_int_at_least(const std::string& key, int64_t min, int64_t fallback) const {
  return at_least(*this, key, get_int(key, fallback), min);
}

double Config::get_positive(const std::string& key) const {
  return positive(*this, key, get_double(key));
}
double Config::get_positive(const std::string& key, double fallback) const {
  return positive(*this, key, get_double(key, fallback));
}

double Config::get_non_negative(const std::string& key, double fallback) const {
  const double v = get_double(key, fallback);
  if (!(v >= 0.0) || !std::isfinite(v)) fail(key, fmt::format("expected a number >= 0, got {}", v));
  return v;
}

namespace {

std::string chosen(const Config& config, const std::string& key, const std::string& v,
                   const std::vector<std::string>& choices) {
  for (const std::string& c : choices)
    if (v == c) return v;
  config.fail(key, fmt::format("expected {}, got '{}'", either_of(choices), v));
}

}  // namespace

std::string Config::get_choice(const std::string& key,
                               const std::vector<std::string>& choices) const {
  return chosen(*this, key, get_string(key), choices);
}

std::string Config::get_choice(const std::string& key, const std::vector<std::string>& choices,
                               const std::string& fallback) const {
  return chosen(*this, key, get_string(key, fallback), choices);
}

}  // namespace zoo
