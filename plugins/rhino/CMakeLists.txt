# The RHINO modules as a static library, linked into the plugin and into the
# plugins test suite (which checks internals such as the Gumbel softmax).
add_library(zoo_rhino_parts STATIC
  src/generator.cpp
  src/hypergraph.cpp
  src/topology.cpp)
target_link_libraries(zoo_rhino_parts PUBLIC zoo::core PRIVATE fmt::fmt)
target_include_directories(zoo_rhino_parts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(zoo_rhino_parts PRIVATE -fno-gnu-unique)
set_target_properties(zoo_rhino_parts PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

zoo_add_plugin(rhino
  SOURCES
    src/plugin.cpp
    src/rhino.cpp
  LIBRARIES zoo_rhino_parts fmt::fmt)
