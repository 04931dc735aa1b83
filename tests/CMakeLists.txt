# One GoogleTest suite per top-level folder; fixtures are built or written by
# the tests themselves.
find_package(GTest REQUIRED)

# One ctest test per GoogleTest suite (every TEST(Suite, ...) of it runs in
# one process) rather than per test: each process pays about a second of
# LibTorch start-up, which over 300 tests was a third of the suite's time.
# The suites are listed after each build of the binary, as
# gtest_discover_tests does for tests (cmake/ZooTestSuites.cmake). One test
# alone: `build/tests/zoo_core_tests --gtest_filter=Batch.ValidBatchPasses`.
function(zoo_add_test_suites target prefix)
  set(suites "${CMAKE_CURRENT_BINARY_DIR}/${target}_suites.cmake")
  set(include "${CMAKE_CURRENT_BINARY_DIR}/${target}_include.cmake")
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D EXE=$<TARGET_FILE:${target}> -D PREFIX=${prefix}
      -D OUT=${suites} -D WORKDIR=${CMAKE_CURRENT_BINARY_DIR}
      -P ${PROJECT_SOURCE_DIR}/cmake/ZooTestSuites.cmake
    BYPRODUCTS ${suites}
    VERBATIM)
  file(WRITE ${include}
    "if(EXISTS \"${suites}\")\n  include(\"${suites}\")\nelse()\n"
    "  add_test(${prefix}NOT_BUILT ${prefix}NOT_BUILT)\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include})
endfunction()
add_subdirectory(core)
add_subdirectory(datasets)
add_subdirectory(plugins)
add_subdirectory(eval)
add_subdirectory(sdk)
add_subdirectory(fuzz)
add_subdirectory(python)

# Every relative link of the Markdown files resolves (a moved page or a
# renamed heading fails here, not in a reader's browser).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME docs.links
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-doc-links.py ${PROJECT_SOURCE_DIR})

# The key tables of the plugin READMEs and docs/config-keys.md are the
# declared schemas (scripts/update-readme-schemas.sh rewrites them).
add_test(NAME docs.schemas
  COMMAND ${CMAKE_COMMAND} -E env ZOO=$<TARGET_FILE:zoo>
    bash ${PROJECT_SOURCE_DIR}/scripts/update-readme-schemas.sh --check)

# eval/'s libraries include one another only down the arrows of the table
# in eval/README.md, and the table has no cycle.
add_test(NAME docs.layers
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check-layers.py)
