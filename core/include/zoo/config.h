#pragma once
// Config: a view of one table of a TOML config (toml++ stays behind it).
//
// - Getters are typed; a wrong or missing value throws zoo::Error with
//   "FILE: dotted.key: expected ..., got ...", FILE being the file that set
//   the key (or "--set" for an override).
// - Every key read is remembered. After the components of a run are built,
//   check_unused() reports the first key nobody read as unknown, with the
//   closest key that was read. A component with a declared Schema
//   (zoo/schema.h) is checked against it before it is built; for one
//   without, its own reads are the schema.
// - `extends = "base.toml"` (or a list) at the top of a file merges the
//   base first; the file's own values win. Relative paths read with
//   get_path() resolve against the file that set them.
// - set("a.b", "[2, 3]") overrides with a TOML value (a bare word is a
//   string); apply_profile("quick") merges [profile.quick] over the root.
// - to_toml() writes the resolved config (paths made absolute, `extends`
//   and `profile` dropped) so that parse(to_toml()) reads the same values.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace zoo {

class Config {
 public:
  Config();  // an empty config
  static Config load(const std::filesystem::path& file);
  // `source` names the text in messages; relative paths resolve against
  // `base_dir` (default: the current directory).
  static Config parse(const std::string& text, const std::string& source,
                      const std::filesystem::path& base_dir = {});

  // A view of the sub-table `key` (dotted); a missing table reads as empty.
  Config table(const std::string& key) const;
  bool has(const std::string& key) const;
  bool empty() const;
  // Direct keys of this table, sorted.
  std::vector<std::string> keys() const;
  // Dotted path of this view from the root ("" for the root).
  const std::string& prefix() const { return prefix_; }
  // The file that set `key` (or the nearest enclosing table).
  std::string source_of(const std::string& key) const;

  int64_t get_int(const std::string& key) const;
  int64_t get_int(const std::string& key, int64_t fallback) const;
  double get_double(const std::string& key) const;
  double get_double(const std::string& key, double fallback) const;
  bool get_bool(const std::string& key) const;
  bool get_bool(const std::string& key, bool fallback) const;
  std::string get_string(const std::string& key) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  std::vector<int64_t> get_int_list(const std::string& key) const;
  std::vector<int64_t> get_int_list(const std::string& key,
                                    const std::vector<int64_t>& fallback) const;
  std::vector<double> get_double_list(const std::string& key) const;
  std::vector<double> get_double_list(const std::string& key,
                                      const std::vector<double>& fallback) const;
  std::vector<std::string> get_string_list(const std::string& key) const;
  std::vector<std::string> get_string_list(const std::string& key,
                                           const std::vector<std::string>& fallback) const;
  // Each element of the array `key` as TOML text ("[2, 3]", "0.5", "'a'"),
  // whatever its type: what a sweep sets with set().
  std::vector<std::string> get_value_texts(const std::string& key) const;
  std::filesystem::path get_path(const std::string& key) const;
  std::filesystem::path get_path(const std::string& key,
                                 const std::filesystem::path& fallback) const;
  // A string or an array of strings, each resolved like get_path.
  std::vector<std::filesystem::path> get_path_list(const std::string& key) const;

  // Checked getters (config_checked.cpp): as above, and fail() with one line
  // ("expected an integer >= 1, got 0") when the value is out of range.
  int64_t get_int_at_least(const std::string& key, int64_t min) const;
  int64_t get_int_at_least(const std::string& key, int64_t min, int64_t fallback) const;
  // A finite number > 0, or >= 0.
  double get_positive(const std::string& key) const;
  double get_positive(const std::string& key, double fallback) const;
  double get_non_negative(const std::string& key, double fallback) const;
  // One of `choices`. Without a fallback the key is required: a choice has
  // no implicit default (the first listed is not one).
  std::string get_choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string get_choice(const std::string& key, const std::vector<std::string>& choices,
                         const std::string& fallback) const;

  // Marks `key` (a value or a whole table) as read without reading it.
  void mark_used(const std::string& key) const;
  // Throws "FILE: dotted.key: MESSAGE" for a value that has the right type
  // but is out of range.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  // Override `key` (dotted, from the root of this view) with a TOML value.
  void set(const std::string& key, const std::string& toml_value);
  // Parses "key=value" as given to --set.
  void set_assignment(const std::string& assignment);
  void apply_profile(const std::string& name);
  // Deep-merges the table `source` views (of any config) over the table
  // `key` of this view ("" = this table), creating it when missing; each
  // merged key keeps the file it came from.
  void merge(const std::string& key, const Config& source);

  // Dotted keys under this view that no getter read.
  std::vector<std::string> unused_keys() const;
  // Throws for the first unused key: "FILE: key: unknown key (did you mean 'k'?)".
  void check_unused() const;

  std::string to_toml() const;
  // A short stable hash (16 hex digits) of to_toml(): equal for equal
  // resolved configs, different when any value differs.
  std::string hash() const;

 private:
  struct State;
  Config(std::shared_ptr<State> state, std::string prefix);
  std::string full(const std::string& key) const;
  std::shared_ptr<State> state_;
  std::string prefix_;
};

}  // namespace zoo
