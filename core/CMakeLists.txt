configure_file(include/zoo/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/zoo/version.h @ONLY)

find_package(dnnl CONFIG REQUIRED)  # oneDNN: zoo::nn::linear's products (src/nn/onednn_matmul.h)
find_package(ZLIB REQUIRED)  # CRC-32 of checksummed files (zoo/checksum.h)
add_library(zoo_core SHARED
  src/atomic_file.cpp
  src/batch.cpp
  src/checksum.cpp
  src/components.cpp
  src/config.cpp
  src/config_checked.cpp
  src/config_edit.cpp
  src/cpu.cpp
  src/data_parallel.cpp
  src/distributed.cpp
  src/error.cpp
  src/json.cpp
  src/nn/attention.cpp
  src/nn/gaussian.cpp
  src/nn/gru.cpp
  src/nn/gru_cell_kernel.cpp
  src/nn/gru_grad_kernel.cpp
  src/nn/packed_gemm.cpp
  src/nn/packed_step.cpp
  src/nn/gru_sequence.cpp
  src/nn/gru_projected.cpp
  src/nn/linear.cpp
  src/nn/lstm.cpp
  src/nn/onednn_matmul.cpp
  src/nn/rollout.cpp
  src/nn/small_bmm.cpp
  src/plugin_loader.cpp
  src/precision.cpp
  src/prefetch.cpp
  src/progress.cpp
  src/runtime.cpp
  src/schema.cpp
  src/window_spec.cpp
  src/text.cpp
  src/train/checkpoint.cpp
  src/train/hooks.cpp
  src/train/interrupt.cpp
  src/train/optimizers.cpp
  src/train/options.cpp
  src/train/schedules.cpp
  src/train/step.cpp
  src/train/trainer.cpp
  src/zip_check.cpp)
add_library(zoo::core ALIAS zoo_core)
# The fused GRU cell's loops vectorise only when float comparisons may not
# trap (the clamps in its exp become vector min / max); this file only.
set_source_files_properties(src/nn/gru_cell_kernel.cpp src/nn/gru_grad_kernel.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
target_include_directories(zoo_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(zoo_core PUBLIC BOOST_DLL_USE_STD_FS)
# Boost.DLL is header-only; its headers come with the SDK's plugin.h.
target_link_libraries(zoo_core
  PUBLIC ${TORCH_LIBRARIES} fmt::fmt ${CMAKE_DL_LIBS}
  PRIVATE tomlplusplus::tomlplusplus ZLIB::ZLIB DNNL::dnnl)
target_link_options(zoo_core PRIVATE ${ZOO_NO_UNDEFINED})
# omp_set_num_threads (src/nn/gru.cpp): the OpenMP runtime LibTorch and
# OpenBLAS already use.
find_package(OpenMP REQUIRED)
target_link_libraries(zoo_core PRIVATE OpenMP::OpenMP_CXX)
set_target_properties(zoo_core PROPERTIES
  OUTPUT_NAME zoo_core
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  EXPORT_NAME core)

install(TARGETS zoo_core EXPORT zooTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/zoo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/zoo/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/zoo)
