# zoo_synthetic: the synthetic highway microsimulation (IDM + MOBIL) and its
# HighD / NGSIM writers; zoo's embedded default dataset. Torch-free code; it
# links zoo::core only for zoo::Error.
add_library(zoo_synthetic STATIC
  src/drivers.cpp
  src/highd_writer.cpp
  src/idm.cpp
  src/lane_change.cpp
  src/mobil.cpp
  src/neighbours.cpp
  src/ngsim_writer.cpp
  src/options.cpp
  src/recording_index.cpp
  src/simulator.cpp
  src/slow_zone.cpp
  src/traffic.cpp)
add_library(zoo::synthetic ALIAS zoo_synthetic)
target_include_directories(zoo_synthetic
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/../include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(zoo_synthetic PUBLIC zoo::core)
