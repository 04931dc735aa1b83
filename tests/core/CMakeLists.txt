# Fixture plugins for the loader tests, each in its own folder.
function(zoo_test_plugin name source)
  zoo_add_plugin(${name} SOURCES ${source})
  set_target_properties(${name} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixtures/${name})
  # Test fixtures are not installed.
  set_property(TARGET ${name} PROPERTY EXCLUDE_FROM_ALL OFF)
endfunction()

add_library(fixture_no_entry MODULE fixtures/no_entry.cpp)
set_target_properties(fixture_no_entry PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixtures/no_entry)

set(ZOO_IN_TREE_SAVED ${ZOO_IN_TREE})
set(ZOO_IN_TREE OFF)  # fixtures: no install rule, output set below
zoo_test_plugin(fixture_good fixtures/good_plugin.cpp)
zoo_test_plugin(fixture_twin fixtures/twin_plugin.cpp)
zoo_test_plugin(fixture_wrong_abi fixtures/wrong_abi_plugin.cpp)
zoo_test_plugin(fixture_wrong_torch fixtures/wrong_torch_plugin.cpp)
zoo_test_plugin(fixture_flawed fixtures/flawed_plugin.cpp)  # zoo check's tests (eval suite)
zoo_test_plugin(fixture_extension fixtures/extension_plugin.cpp)  # a reader and a metric (eval suite)
set(ZOO_IN_TREE ${ZOO_IN_TREE_SAVED})

add_executable(zoo_core_tests
  batch_test.cpp
  checksum_test.cpp
  config_test.cpp
  cpu_test.cpp
  distributed_test.cpp
  gru_sequence_test.cpp
  gru_test.cpp
  linear_test.cpp
  loader_test.cpp
  nn_test.cpp
  optimizer_test.cpp
  packed_gemm_test.cpp
  precision_test.cpp
  prefetch_test.cpp
  registry_test.cpp
  small_bmm_test.cpp
  schema_test.cpp
  text_test.cpp
  trainer_test.cpp)
target_include_directories(zoo_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(zoo_core_tests PRIVATE zoo::core GTest::gtest_main ${CMAKE_DL_LIBS})
target_compile_definitions(zoo_core_tests PRIVATE
  ZOO_TEST_FIXTURES="${CMAKE_CURRENT_BINARY_DIR}/fixtures")
set_target_properties(zoo_core_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
add_dependencies(zoo_core_tests fixture_no_entry fixture_good fixture_twin fixture_wrong_abi
  fixture_wrong_torch)
zoo_add_test_suites(zoo_core_tests "core.")
