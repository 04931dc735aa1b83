# Pieces the baselines share, as a static library linked into the plugin and
# into the plugins test suite (which checks them directly).
add_library(zoo_baselines_parts STATIC src/social_grid.cpp)
target_link_libraries(zoo_baselines_parts PUBLIC zoo::core)
target_include_directories(zoo_baselines_parts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(zoo_baselines_parts PRIVATE -fno-gnu-unique)
set_target_properties(zoo_baselines_parts PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

zoo_add_plugin(baselines
  SOURCES
    src/constant_velocity.cpp
    src/plugin.cpp
    src/vlstm.cpp
  LIBRARIES zoo_baselines_parts)
