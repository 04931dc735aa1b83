# Fuzz targets of zoo's readers (README.md). Each targets/NAME.cpp defines
# LLVMFuzzerTestOneInput and is built twice:
# - zoo_fuzz_replay_NAME (always, with the project's compiler): runs the
#   corpus and the regressions once, as the ctest fuzz.NAME, so CI replays
#   every input that ever found something on every change;
# - zoo_fuzz_NAME (-DZOO_FUZZ=ON, clang): the libFuzzer binary that
#   scripts/fuzz.sh runs, the whole project then built with coverage
#   instrumentation and AddressSanitizer + UndefinedBehaviorSanitizer.
set(ZOO_FUZZ_TARGETS csv ngsim highd ethucy config json window_cache checkpoint published)

function(zoo_fuzz_link target name)
  if(name STREQUAL "published")
    target_link_libraries(${target} PRIVATE zoo_report)
  endif()
  target_link_libraries(${target} PRIVATE zoo::core zoo_datasets fmt::fmt)
  set_target_properties(${target} PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/fuzz
    BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
endfunction()

foreach(name IN LISTS ZOO_FUZZ_TARGETS)
  add_executable(zoo_fuzz_replay_${name} targets/${name}.cpp replay_main.cpp)
  zoo_fuzz_link(zoo_fuzz_replay_${name} ${name})
  add_test(NAME fuzz.${name} COMMAND zoo_fuzz_replay_${name}
    ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(ZOO_FUZZ)
    add_executable(zoo_fuzz_${name} targets/${name}.cpp)
    zoo_fuzz_link(zoo_fuzz_${name} ${name})
    target_link_options(zoo_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

# The generator of the binary and synthetic seeds (make_seeds.cpp).
add_executable(zoo_fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(zoo_fuzz_make_seeds PRIVATE zoo::core zoo_datasets zoo_synthetic)
set_target_properties(zoo_fuzz_make_seeds PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/fuzz
  BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
