add_executable(zoo_cli_tests cli_test.cpp)
target_include_directories(zoo_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
target_link_libraries(zoo_cli_tests PRIVATE zoo::core GTest::gtest_main)
target_compile_definitions(zoo_cli_tests PRIVATE
  ZOO_BINARY="$<TARGET_FILE:zoo>"
  ZOO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ZOO_TEST_FIXTURES="${PROJECT_BINARY_DIR}/tests/core/fixtures")
set_target_properties(zoo_cli_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
add_dependencies(zoo_cli_tests zoo baselines fixture_good)
gtest_discover_tests(zoo_cli_tests TEST_PREFIX "eval." DISCOVERY_TIMEOUT 60)
