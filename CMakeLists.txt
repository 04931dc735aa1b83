cmake_minimum_required(VERSION 3.18)
project(zoo VERSION 0.1.0 DESCRIPTION "Interaction-aware vehicle trajectory prediction" LANGUAGES CXX)

option(ZOO_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ZOO_BUILD_BENCH "Build the Google Benchmark binaries" OFF)
option(ZOO_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz.sh)" OFF)
option(ZOO_SANITIZE
  "Build with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/test.sh --sanitize)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Precompiled <torch/torch.h> per target was measured and dropped (issue
# 18): each 570 MB PCH took about 50 s to build; with it the torch-heavy
# files took 16-18 s instead of 21-25 s, but the torch-free ones 12 s
# instead of 0.3-1.5 s (loading the PCH), a net loss. A PCH of a smaller set
# of headers, for the heavy files only, is what to try next (issue 19).
find_program(ZOO_CCACHE ccache)
if(ZOO_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${ZOO_CCACHE})
endif()

include(GNUInstallDirs)
# The build tree mirrors the install tree (bin/, lib/, lib/zoo/plugins/), so
# the plugin folder is found next to libzoo_core in both.
set(ZOO_PLUGIN_SUBDIR "${CMAKE_INSTALL_LIBDIR}/zoo/plugins")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(ZOO_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/${ZOO_PLUGIN_SUBDIR})

find_package(Torch REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

add_compile_definitions(BOOST_DLL_USE_STD_FS)
add_compile_options(-Wall -Wextra)

# Libraries and plugins are linked with -Wl,--no-undefined (a missing symbol
# fails the build, not a user's dlopen). The fuzz build (clang) instruments
# them for coverage and AddressSanitizer, whose runtime only executables
# link: there, and only there, the check is off.
set(ZOO_NO_UNDEFINED -Wl,--no-undefined)
if(ZOO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ZOO_FUZZ needs clang (libFuzzer): CXX=clang++ (scripts/fuzz.sh)")
  endif()
  set(ZOO_NO_UNDEFINED)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ZOO_SANITIZE)
  # LibTorch itself is not instrumented (Debian's build): ASan sees zoo's
  # own code and what it hands LibTorch; scripts/sanitize.supp lists what
  # is suppressed and why.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(ZOO_IN_TREE ON)
include(cmake/ZooPlugin.cmake)

add_subdirectory(core)
add_subdirectory(datasets)
add_subdirectory(eval)
add_subdirectory(plugins)
add_subdirectory(python)

if(ZOO_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(ZOO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# find_package(zoo) for out-of-tree plugins.
include(CMakePackageConfigHelpers)
set(ZOO_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/zoo)
install(EXPORT zooTargets NAMESPACE zoo:: DESTINATION ${ZOO_CMAKE_DIR})
# ZOO_CONFIG_DIR in zooConfig.cmake: the installed configs (models/, datasets/,
# experiments/), which out-of-tree plugins' experiments name.
set(ZOO_CONFIG_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/zoo/configs)
configure_package_config_file(cmake/zooConfig.cmake.in ${PROJECT_BINARY_DIR}/zooConfig.cmake
  INSTALL_DESTINATION ${ZOO_CMAKE_DIR} PATH_VARS ZOO_CONFIG_INSTALL_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/zooConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/zooConfig.cmake ${PROJECT_BINARY_DIR}/zooConfigVersion.cmake
  cmake/ZooPlugin.cmake DESTINATION ${ZOO_CMAKE_DIR})
install(DIRECTORY configs/ DESTINATION ${ZOO_CONFIG_INSTALL_DIR})
# The US-101 sample, where the installed ngsim-us101-sample.toml finds it
# (../../datasets/samples from configs/datasets).
install(FILES datasets/samples/us101_sample.csv.gz
  DESTINATION ${CMAKE_INSTALL_DATADIR}/zoo/datasets/samples)
