#pragma once
// Registry: one per component kind, name -> factory taking the component's
// config table and a BuildContext: the Registries (owned by whoever runs
// zoo, no global state, filled by the plugin loader), so a model can build
// its parts (or another model as a stage) by name, and the WindowSpec of
// the data it will see, so it sizes itself from the dataset. An entry
// may carry the component's declared Schema (zoo/schema.h): create() then
// checks the table against it before the factory runs.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "zoo/config.h"
#include "zoo/encoder.h"
#include "zoo/error.h"
#include "zoo/generator.h"
#include "zoo/graph_builder.h"
#include "zoo/metric.h"
#include "zoo/model.h"
#include "zoo/optimizer.h"
#include "zoo/reader.h"
#include "zoo/schema.h"
#include "zoo/window_spec.h"

namespace zoo {

struct Registries;

// What a factory receives beside its config table.
struct BuildContext {
  Registries& registries;  // to build parts and stages by name
  WindowSpec window;       // the dataset's window shape (a reader: what [dataset.windows] says)
};

namespace detail {
// Wraps `object` in a shared_ptr whose control block and deleter live in
// libzoo_core and which holds `library` until the object is destroyed.
std::shared_ptr<Component> adopt(std::unique_ptr<Component> object, std::shared_ptr<void> library);
[[noreturn]] void throw_unknown(const std::string& kind, const std::string& name,
                                const std::vector<std::string>& known);
[[noreturn]] void throw_duplicate(const std::string& kind, const std::string& name,
                                  const std::string& new_origin, const std::string& old_origin);
}  // namespace detail

template <class T>
class Registry {
 public:
  using Factory =
      std::function<std::unique_ptr<T>(const Config& config, const BuildContext& context)>;

  struct Entry {
    std::shared_ptr<void> library;  // keeps the plugin loaded; declared first, released last
    Factory factory;
    std::string description;
    std::string origin;  // "plugin 'name' (file)", or "built-in"
    Schema schema;       // the declared keys; empty: the factory's reads are the schema
  };

  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  const std::string& kind() const { return kind_; }

  void add(const std::string& name, Factory factory, std::string description = {},
           Schema schema = {}) {
    add_entry(name, Entry{nullptr, std::move(factory), std::move(description), "built-in",
                          std::move(schema)});
  }

  void add_entry(const std::string& name, Entry entry) {
    auto it = entries_.find(name);
    if (it != entries_.end()) detail::throw_duplicate(kind_, name, entry.origin, it->second.origin);
    entries_.emplace(name, std::move(entry));
  }

  bool has(const std::string& name) const { return entries_.count(name) > 0; }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& kv : entries_)
      out.push_back(kv.first);
    return out;
  }

  const Entry& entry(const std::string& name) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) detail::throw_unknown(kind_, name, names());
    return it->second;
  }

  std::shared_ptr<T> create(const std::string& name, const Config& config,
                            const BuildContext& context) const {
    const Entry& e = entry(name);
    if (e.schema.declared()) e.schema.check(config, kind_ + " '" + name + "'");
    std::unique_ptr<T> object;
    try {
      object = e.factory(config, context);
    } catch (const Error&) {
      throw;
    } catch (const std::exception& what) {  // LibTorch's (a width too large to allocate, ...)
      const std::string first =
          std::string(what.what()).substr(0, std::string(what.what()).find('\n'));
      throw Error(config.source_of("name") + ": " + kind_ + " '" + name +
                  "' cannot be built from [" + config.prefix() + "]: " + first);
    }
    if (!object) throw Error(kind_ + " '" + name + "': its factory returned nothing");
    std::shared_ptr<Component> held = detail::adopt(std::move(object), e.library);
    return std::shared_ptr<T>(held, static_cast<T*>(held.get()));
  }

  // The component named by table.name, built from that table; an unknown
  // name fails at that key ("FILE: model.name: unknown model 'x' ...").
  std::shared_ptr<T> create_named(const Config& table, const BuildContext& context) const {
    const std::string name = table.get_string("name");
    if (!has(name)) {
      try {
        entry(name);
      } catch (const Error& e) {
        table.fail("name", e.what());
      }
    }
    return create(name, table, context);
  }

  std::map<std::string, Entry>& entries() { return entries_; }
  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::string kind_;
  std::map<std::string, Entry> entries_;
};

// Registers the component class T (a Model, Encoder, ... of `registry`'s
// kind) under `name`, with the schema it declares once, T::schema(). T is
// built as T(config, context), T(config, context.window) or T(config),
// whichever constructor it has; what it needs of the data (lane slots, road
// context) it refuses in that constructor (WindowSpec::require_*).
//
//   zoo::add_component<VanillaLstmModel>(r.models, "vlstm", "V-LSTM: ...");
template <class T, class Kind>
void add_component(Registry<Kind>& registry, const std::string& name, std::string description) {
  static_assert(std::is_base_of_v<Kind, T>, "T must derive from the registry's kind");
  registry.add(
      name,
      [](const Config& config, const BuildContext& context) -> std::unique_ptr<Kind> {
        if constexpr (std::is_constructible_v<T, const Config&, const BuildContext&>) {
          return std::make_unique<T>(config, context);
        } else if constexpr (std::is_constructible_v<T, const Config&, const WindowSpec&>) {
          return std::make_unique<T>(config, context.window);
        } else {
          static_assert(std::is_constructible_v<T, const Config&>,
                        "T needs a constructor from (Config, BuildContext), (Config, WindowSpec) "
                        "or (Config)");
          return std::make_unique<T>(config);
        }
      },
      std::move(description), T::schema());
}

struct Registries {
  Registry<GraphBuilder> graph_builders{"graph builder"};
  Registry<Encoder> encoders{"encoder"};
  Registry<Generator> generators{"generator"};
  Registry<Metric> metrics{"metric"};
  Registry<Model> models{"model"};
  Registry<Reader> readers{"reader"};           // dataset formats (dataset.format)
  Registry<Optimizer> optimizers{"optimizer"};  // [train.optimizer] (zoo/optimizer.h)
  Registry<LrSchedule> schedules{"schedule"};   // [train.schedule]

  // Calls f(registry) for each kind, in the order above.
  template <class F>
  void for_each(F&& f) {
    f(graph_builders), f(encoders), f(generators), f(metrics), f(models), f(readers);
    f(optimizers), f(schedules);
  }
  template <class F>
  void for_each(F&& f) const {
    f(graph_builders), f(encoders), f(generators), f(metrics), f(models), f(readers);
    f(optimizers), f(schedules);
  }

  // Moves every entry of `other` in, all or nothing: a name already present
  // throws before anything is added.
  void merge(Registries&& other);

  // Builds the model named by config.table("model").get_string("name"),
  // for windows of `window`.
  std::shared_ptr<Model> create_model(const Config& root, const WindowSpec& window);
};

// Self-registration: a component's own .cpp registers it, so that adding a
// model to a plugin touches the model's files and the plugin's source list,
// never a central list:
//
//   ZOO_REGISTER(models, VanillaLstmModel, "vlstm", "V-LSTM: ...");
//
// Each line adds a call of add_component to this shared library's list at
// load time; ZOO_PLUGIN's registration runs the list after the plugin's own
// function. The list is hidden, so every plugin has its own. A registering
// .cpp must be linked whole into the plugin: one of its SOURCES, or of a
// zoo_add_plugin_library (linked whole-archive), not of another archive.
namespace detail {
using RegisterFunction = void (*)(Registries& registries);
[[gnu::visibility("hidden")]] inline std::vector<RegisterFunction>& self_registered() {
  static std::vector<RegisterFunction> functions;
  return functions;
}
struct SelfRegistration {
  explicit SelfRegistration(RegisterFunction f) { self_registered().push_back(f); }
};
}  // namespace detail

// The register function of a plugin whose components all use ZOO_REGISTER.
inline void no_other_components(Registries&) {}

}  // namespace zoo

#define ZOO_DETAIL_CONCAT2(a, b) a##b
#define ZOO_DETAIL_CONCAT(a, b) ZOO_DETAIL_CONCAT2(a, b)
#define ZOO_REGISTER(REGISTRY, CLASS, NAME, HELP)                         \
  static const ::zoo::detail::SelfRegistration ZOO_DETAIL_CONCAT(         \
      zoo_registration_, __COUNTER__)([](::zoo::Registries& registries) { \
    ::zoo::add_component<CLASS>(registries.REGISTRY, NAME, HELP);         \
  })
