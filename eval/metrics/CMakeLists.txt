# zoo_metrics: RMSE per horizon, ADE/FDE, miss rate and NLL over the target
# agent, as Metric components and as the Evaluation behind `zoo eval`.
# Definitions: README.md next to this file.
add_library(zoo_metrics SHARED
  src/displacement.cpp
  src/evaluation.cpp
  src/horizons.cpp
  src/intention.cpp
  src/metrics.cpp
  src/nll.cpp
  src/protocol.cpp
  src/smoothness.cpp
  src/target.cpp
  src/window_errors.cpp)
add_library(zoo::metrics ALIAS zoo_metrics)
target_include_directories(zoo_metrics PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(zoo_metrics PUBLIC zoo::core PRIVATE fmt::fmt)
target_link_options(zoo_metrics PRIVATE ${ZOO_NO_UNDEFINED})
set_target_properties(zoo_metrics PROPERTIES
  BUILD_RPATH "$ORIGIN" INSTALL_RPATH "$ORIGIN")

install(TARGETS zoo_metrics LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/zoo/eval DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/zoo
  FILES_MATCHING PATTERN "*.h")
