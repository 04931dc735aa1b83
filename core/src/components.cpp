// Out-of-line destructors of the exported interfaces (so their vtables and
// the registry's deleter live in libzoo_core) and the registry helpers.
#include <fmt/format.h>

#include "zoo/registry.h"
#include "zoo/text.h"

namespace zoo {

Component::~Component() = default;
GraphBuilder::~GraphBuilder() = default;
Encoder::~Encoder() = default;
Generator::~Generator() = default;
Metric::~Metric() = default;
Model::~Model() = default;
Reader::~Reader() = default;

LossTerms Model::loss(const Batch&) {
  throw Error(fmt::format("model '{}' has no parameters and cannot be trained", name()));
}

namespace detail {

std::shared_ptr<Component> adopt(std::unique_ptr<Component> object, std::shared_ptr<void> library) {
  // The lambda is core code; it deletes through Component's virtual
  // destructor, then its captured `library` is released.
  return std::shared_ptr<Component>(object.release(),
                                    [library = std::move(library)](Component* p) { delete p; });
}

void throw_unknown(const std::string& kind, const std::string& name,
                   const std::vector<std::string>& known) {
  std::string suggestion = closest_match(name, known);
  std::string hint = suggestion.empty() ? "" : fmt::format("did you mean '{}'? ", suggestion);
  throw Error(fmt::format("unknown {} '{}' ({}known: {})", kind, name, hint,
                          known.empty() ? "none" : join(known, ", ")));
}

void throw_duplicate(const std::string& kind, const std::string& name,
                     const std::string& new_origin, const std::string& old_origin) {
  throw Error(fmt::format("{} registers {} '{}', which {} already registered", new_origin, kind,
                          name, old_origin));
}

}  // namespace detail

void Registries::merge(Registries&& other) {
  // Check every kind first so that a conflict adds nothing.
  auto check = [this](auto& theirs) {
    using R = std::decay_t<decltype(theirs)>;
    R* mine = nullptr;
    for_each([&](auto& r) {
      if constexpr (std::is_same_v<std::decay_t<decltype(r)>, R>) mine = &r;
    });
    for (auto& [name, entry] : theirs.entries()) {
      if (mine->has(name))
        detail::throw_duplicate(theirs.kind(), name, entry.origin, mine->entry(name).origin);
    }
  };
  other.for_each(check);
  auto move_in = [this](auto& theirs) {
    using R = std::decay_t<decltype(theirs)>;
    for_each([&](auto& r) {
      if constexpr (std::is_same_v<std::decay_t<decltype(r)>, R>) {
        for (auto& [name, entry] : theirs.entries())
          r.add_entry(name, std::move(entry));
      }
    });
    theirs.entries().clear();
  };
  other.for_each(move_in);
}

std::shared_ptr<Model> Registries::create_model(const Config& root, const WindowSpec& window) {
  return models.create_named(root.table("model"), BuildContext{*this, window});
}

}  // namespace zoo
