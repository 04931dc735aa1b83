# The eval suite: every *_test.cpp here (the CLI end to end, metrics, ...).
file(GLOB ZOO_EVAL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The command's own code (sweep, bootstrap, svg, scene figures, the op
# profile, ...) comes with zoo_command, which the zoo executable is main()
# of, and the libraries it links (eval/README.md).
add_executable(zoo_eval_tests ${ZOO_EVAL_TEST_SOURCES})
target_include_directories(zoo_eval_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)
find_package(ZLIB REQUIRED)  # cv_reference_test reads the shipped sample itself
target_link_libraries(zoo_eval_tests PRIVATE zoo_command zoo::core zoo_metrics zoo_testing fmt::fmt GTest::gtest_main
  ZLIB::ZLIB)
target_compile_definitions(zoo_eval_tests PRIVATE
  ZOO_BINARY="$<TARGET_FILE:zoo>"
  ZOO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ZOO_TEST_FIXTURES="${PROJECT_BINARY_DIR}/tests/core/fixtures")
set_target_properties(zoo_eval_tests PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests
  BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
add_dependencies(zoo_eval_tests zoo baselines fixture_good fixture_flawed fixture_extension)
zoo_add_test_suites(zoo_eval_tests "eval.")

# Every shipped model config passes zoo check (DESIGN §8) in its quick
# profile, on each layout it takes (--layout all: a layout its components
# refuse when built is reported as not taken). The configs are found, not
# listed: a new configs/models/*.toml is checked without an edit here.
file(GLOB zoo_model_configs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/models/*.toml)
foreach(config ${zoo_model_configs})
  get_filename_component(model ${config} NAME_WE)
  add_test(NAME check.${model} COMMAND zoo check ${config} --profile quick --threads 1)
endforeach()
# PiP reads its plan vehicle's recorded future (the paper's setting): zoo
# check must name that as the one declared exception, and pass everything
# with the causal plan.
set_tests_properties(check.pip PROPERTIES
  PASS_REGULAR_EXPRESSION "pip: 7 of 8 properties passed, 1 declared exceptions")
add_test(NAME check.pip-causal
  COMMAND zoo check ${PROJECT_SOURCE_DIR}/configs/models/pip.toml --profile quick --threads 1
    --set [=[model.plan_source="constant-velocity"]=])
set_tests_properties(check.pip-causal PROPERTIES
  PASS_REGULAR_EXPRESSION "pip: 8 of 8 properties passed")

