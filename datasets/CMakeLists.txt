# zoo_datasets: the recording abstraction, the window builder and batching.
# The synthetic highway simulator is its own torch-free library in synthetic/.
add_library(zoo_datasets SHARED
  src/collate.cpp
  src/labels.cpp
  src/neighbours.cpp
  src/window_builder.cpp)
target_include_directories(zoo_datasets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(zoo_datasets PUBLIC zoo::core fmt::fmt)
target_link_options(zoo_datasets PRIVATE -Wl,--no-undefined)
set_target_properties(zoo_datasets PROPERTIES
  BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN")
install(TARGETS zoo_datasets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

add_subdirectory(synthetic)
