# A zoo model plugin built out of tree against an installed zoo (README.md):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<zoo prefix> && cmake --build build -j2
#   ZOO_PLUGIN_PATH=$PWD/build zoo run build/compare.toml
cmake_minimum_required(VERSION 3.18)

# The model's name, the one place it is set: it names the registered model,
# the plugin (libzoo_NAME.so) and the generated configs build/model.toml and
# build/compare.toml. Change it when you copy this folder.
set(ZOO_MODEL_NAME "template-linear")

project(zoo_model_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(zoo 0.1 REQUIRED)

zoo_add_plugin(${ZOO_MODEL_NAME} SOURCES src/model.cpp src/plugin.cpp)
target_compile_definitions(${ZOO_MODEL_NAME} PRIVATE ZOO_MODEL_NAME="${ZOO_MODEL_NAME}")
target_compile_options(${ZOO_MODEL_NAME} PRIVATE -Wall -Wextra)

# The model's config and an experiment comparing it with constant velocity
# on the US-101 sample installed with zoo (ZOO_CONFIG_DIR).
configure_file(config/model.toml.in ${CMAKE_BINARY_DIR}/model.toml @ONLY)
configure_file(config/compare.toml.in ${CMAKE_BINARY_DIR}/compare.toml @ONLY)

# The model's tests: GoogleTest and zoo's test helpers (zoo::testing).
find_package(GTest)
if(GTest_FOUND)
  enable_testing()
  add_executable(model_test test/model_test.cpp src/model.cpp)
  target_compile_definitions(model_test PRIVATE ZOO_MODEL_NAME="${ZOO_MODEL_NAME}")
  target_link_libraries(model_test PRIVATE zoo::testing GTest::gtest_main)
  add_test(NAME model_test COMMAND model_test)
endif()
