#pragma once
// A small JSON writer for machine-readable output (--json, metrics.json).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace zoo {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view k);
  JsonWriter& value(std::string_view v);
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }
  JsonWriter& value(const std::string& v) { return value(std::string_view(v)); }
  JsonWriter& value(double v);
  JsonWriter& value(int64_t v);
  JsonWriter& value(int v) { return value(static_cast<int64_t>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& null();
  // A value that is JSON text already (Schema::to_json), written as is.
  JsonWriter& raw(std::string_view json);
  const std::string& str() const { return out_; }

 private:
  void separate();
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written yet
  bool after_key_ = false;
};

std::string json_quote(std::string_view s);

// A parsed JSON document (what zoo report reads back from metrics.json).
struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<JsonValue> array;
  std::map<std::string, JsonValue> object;

  bool is_object() const { return kind == Kind::kObject; }
  bool has(const std::string& key) const { return is_object() && object.count(key) > 0; }
  // The member `key` of an object; throws zoo::Error naming `source` and the key.
  const JsonValue& at(const std::string& key, const std::string& source) const;
  double as_number(const std::string& source) const;
};

// Parses `text`; throws zoo::Error "SOURCE: offset N: what was expected".
JsonValue parse_json(std::string_view text, const std::string& source);

// parse_json of a file zoo wrote with its checksum (metrics.json,
// manifest.json: zoo/checksum.h); a damaged one throws "SOURCE: damaged: ...".
JsonValue parse_checksummed_json(std::string_view text, const std::string& source);

}  // namespace zoo
