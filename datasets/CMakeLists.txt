# zoo_datasets: the recording abstraction, the window builder, its cache,
# the loader and the dataset configs. The synthetic highway simulator is its
# own torch-free library in synthetic/.
add_subdirectory(synthetic)

add_library(zoo_datasets SHARED
  src/collate.cpp
  src/csv.cpp
  src/dataset.cpp
  src/dataset_schema.cpp
  src/ethucy_reader.cpp
  src/highd_reader.cpp
  src/highd_resample.cpp
  src/labels.cpp
  src/loader.cpp
  src/neighbours.cpp
  src/ngsim_reader.cpp
  src/ngsim_tracks.cpp
  src/readers.cpp
  src/road.cpp
  src/stats.cpp
  src/synthetic_source.cpp
  src/window_builder.cpp
  src/window_cache.cpp)
target_include_directories(zoo_datasets PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
find_package(ZLIB REQUIRED)
target_link_libraries(zoo_datasets PUBLIC zoo::core fmt::fmt PRIVATE zoo_synthetic ZLIB::ZLIB)
target_link_options(zoo_datasets PRIVATE ${ZOO_NO_UNDEFINED})
set_target_properties(zoo_datasets PROPERTIES BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN")
# Exported (not its headers) because zoo::testing links it.
install(TARGETS zoo_datasets EXPORT zooTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
