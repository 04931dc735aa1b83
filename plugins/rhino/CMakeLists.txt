# The RHINO modules as a static library, linked into the plugin and into the
# plugins test suite (which checks internals such as the Gumbel softmax).
zoo_add_plugin_library(zoo_rhino_parts
  SOURCES
    src/generator.cpp
    src/hypergraph.cpp
    src/schema.cpp
    src/topology.cpp
  INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(zoo_rhino_parts PRIVATE fmt::fmt)

zoo_add_plugin(rhino
  SOURCES
    src/plugin.cpp
    src/rhino.cpp
  LIBRARIES zoo_rhino_parts fmt::fmt)
