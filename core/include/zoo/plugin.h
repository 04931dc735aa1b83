#pragma once
// What a plugin exports: one Boost.DLL alias, `zoo_plugin`, to a function
// returning its manifest. A plugin's source says
//
//   ZOO_PLUGIN("baselines", "0.1.0", "classic highway baselines", zoo::no_other_components)
//
// and each component's .cpp registers itself (ZOO_REGISTER, zoo/registry.h);
// a function in place of zoo::no_other_components registers more by hand
// (zoo::add_component). The manifest records the ABI and LibTorch versions
// the plugin was built against; the loader checks both before it calls the
// registration: that function, then every ZOO_REGISTER line of the plugin.
#include <torch/version.h>
#include <boost/dll/alias.hpp>

#include "zoo/registry.h"
#include "zoo/version.h"

namespace zoo {

// Plain data with a fixed layout: abi_version comes first so that a loader
// of any version can read it before trusting the rest.
struct PluginManifest {
  int abi_version;
  const char* name;
  const char* version;
  const char* torch_version;
  const char* description;
  void (*register_components)(Registries& registries);
};

using PluginEntry = const PluginManifest*();

inline constexpr const char* kPluginEntryName = "zoo_plugin";

}  // namespace zoo

// Internal form with explicit versions (the tests build mismatched plugins).
#define ZOO_DETAIL_PLUGIN(NAME, VERSION, DESCRIPTION, REGISTER, ABI, TORCH)               \
  namespace {                                                                             \
  void zoo_plugin_register(::zoo::Registries& registries) {                               \
    REGISTER(registries);                                                                 \
    for (::zoo::detail::RegisterFunction f : ::zoo::detail::self_registered())            \
      f(registries);                                                                      \
  }                                                                                       \
  const ::zoo::PluginManifest* zoo_plugin_manifest() {                                    \
    static const ::zoo::PluginManifest manifest{ABI,   NAME,        VERSION,              \
                                                TORCH, DESCRIPTION, zoo_plugin_register}; \
    return &manifest;                                                                     \
  }                                                                                       \
  }                                                                                       \
  BOOST_DLL_ALIAS(zoo_plugin_manifest, zoo_plugin)

#define ZOO_PLUGIN(NAME, VERSION, DESCRIPTION, REGISTER) \
  ZOO_DETAIL_PLUGIN(NAME, VERSION, DESCRIPTION, REGISTER, ZOO_PLUGIN_ABI_VERSION, TORCH_VERSION)
