#pragma once
// Schema: the keys a component declares once (name, type, default, allowed
// range or choices, one line of help). The registry checks every table it
// builds a declared component from against its schema before the factory
// runs, so a key the component does not declare fails in one line naming
// the component and the closest declared key; Options reads the table
// through the same declaration, so the default and the range live in one
// place. `zoo config schema NAME`, `zoo plugins --json` and the key tables
// of the plugin READMEs are printed from it.
//
//   static zoo::Schema schema() {
//     return zoo::Schema()
//         .integer("hidden", 32, 1, "width of the hidden layer")
//         .choice("loss_agents", {"target", "all"}, "target", "whose error the loss sums");
//   }
//   Model(const zoo::Config& c) { zoo::Options o(c, schema()); hidden_ = o.integer("hidden"); }
//
// A component registered without a schema (an empty Schema) keeps the older
// rule: the keys its constructor reads are its schema (Config::check_unused).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "zoo/config.h"

namespace zoo {

enum class KeyType {
  kInt,
  kNumber,
  kBool,
  kString,
  kChoice,
  kIntList,
  kNumberList,
  kStringList,
  kPath,
  kPathList,
  kTable,
  kStage,
};

// "integer", "number", ... as printed by the schema.
const char* key_type_name(KeyType type);

struct KeySpec {
  std::string name;
  KeyType type = KeyType::kString;
  // The default as TOML text ("32", "\"all\"", "[2, 3]"); empty: required
  // (paths and tables: optional, without a default).
  std::string fallback;
  std::optional<double> min;   // numbers: the smallest allowed value
  bool min_exclusive = false;  // true: > min, else >= min
  std::vector<std::string> choices;
  std::string help;
  // Integers and integer lists: the largest allowed value (each element's
  // for a list). Every size, width and count declares one, so that a typo
  // of an extra digit is refused before anything is allocated.
  std::optional<double> max;

  // ">= 1", "1 to 4096", "each 1 to 64", "> 0", "'all' or 'target'": what
  // the key takes.
  std::string allowed() const;
};

class Schema {
 public:
  Schema() = default;  // undeclared until a key is added

  Schema& integer(const std::string& name, int64_t fallback, int64_t min, const std::string& help);
  // An integer from min to max (a size, a width, a count).
  Schema& integer(const std::string& name, int64_t fallback, int64_t min, int64_t max,
                  const std::string& help);
  // An integer >= min (from min to max) the table must give (no default).
  Schema& required_integer(const std::string& name, int64_t min, const std::string& help);
  Schema& required_integer(const std::string& name, int64_t min, int64_t max,
                           const std::string& help);
  Schema& number(const std::string& name, double fallback, const std::string& help);    // finite
  Schema& positive(const std::string& name, double fallback, const std::string& help);  // > 0
  Schema& non_negative(const std::string& name, double fallback, const std::string& help);
  Schema& flag(const std::string& name, bool fallback, const std::string& help);
  Schema& text(const std::string& name, const std::string& fallback, const std::string& help);
  // One of `choices`; `fallback` must be one of them (a choice has no
  // implicit default).
  Schema& choice(const std::string& name, const std::vector<std::string>& choices,
                 const std::string& fallback, const std::string& help);
  Schema& integers(const std::string& name, const std::vector<int64_t>& fallback,
                   const std::string& help);
  // A list of integers, each from min to max.
  Schema& integers(const std::string& name, const std::vector<int64_t>& fallback, int64_t min,
                   int64_t max, const std::string& help);
  // A list of numbers (no default: absent means what `help` says).
  Schema& numbers(const std::string& name, const std::string& help);
  // A list of strings, `fallback` when absent.
  Schema& texts(const std::string& name, const std::vector<std::string>& fallback,
                const std::string& help);
  // An optional file, resolved against the config that names it.
  Schema& path(const std::string& name, const std::string& help);
  // Files: a string or a list of strings, each resolved like path().
  Schema& paths(const std::string& name, const std::string& help);
  // A sub-table: another component's (checked when that one is built) or
  // one the component reads with Options::table and checks itself.
  Schema& table(const std::string& name, const std::string& help);
  // A stage: the table of another model this one holds (RHINO's GIRAFFE),
  // with the keys `config` (its model config), `checkpoint` and
  // `checkpoint_hash`. `zoo run`'s stage_run hands a trained run to the
  // model through the stage key its schema declares, and refuses a model
  // that declares none.
  Schema& stage(const std::string& name, const std::string& help);
  // Every key of `other` (a shared group such as future_anchor's).
  Schema& extend(const Schema& other);

  bool declared() const { return !keys_.empty(); }
  const std::vector<KeySpec>& keys() const { return keys_; }
  bool has(const std::string& name) const { return find(name) != nullptr; }
  // The declaration of `name`; nullptr when undeclared.
  const KeySpec* find(const std::string& name) const;
  // The first key of `type`; nullptr when there is none.
  const KeySpec* first_of(KeyType type) const;

  // Fails at the first key of `table` (other than `name`, which the
  // registry reads) this schema does not declare:
  //   FILE: model.hiden: encoder 'giraffe_dgcn' has no key 'hiden' (did you mean 'hidden'?)
  // `component` is what the message calls the component.
  void check(const Config& table, const std::string& component) const;

  // [{"key", "type", "default", "allowed", "help"}, ...] as one JSON array.
  std::string to_json() const;
  // A Markdown table: | key | type | default | allowed | help |.
  std::string to_markdown() const;

 private:
  Schema& add(KeySpec spec);
  std::vector<KeySpec> keys_;
};

// A component's table read through its schema: each getter takes the
// default and the range from the declaration. Asking for an undeclared key,
// or for one as the wrong type, throws zoo::Error (a bug in the component).
class Options {
 public:
  Options(const Config& table, const Schema& schema);

  int64_t integer(const std::string& key) const;
  double number(const std::string& key) const;
  bool flag(const std::string& key) const;
  std::string text(const std::string& key) const;
  std::string choice(const std::string& key) const;
  std::vector<int64_t> integers(const std::string& key) const;
  std::vector<double> numbers(const std::string& key) const;  // empty when absent
  std::vector<std::string> texts(const std::string& key) const;
  std::vector<std::filesystem::path> paths(const std::string& key) const;  // empty when absent
  std::filesystem::path path(const std::string& key) const;                // empty when absent
  Config table(const std::string& key) const;
  bool has(const std::string& key) const { return table_.has(key); }
  const Config& config() const { return table_; }
  const Schema& schema() const { return schema_; }

 private:
  const KeySpec& spec(const std::string& key, std::initializer_list<KeyType> types) const;
  Config table_;
  Schema schema_;
};

}  // namespace zoo
