# Google Benchmark binaries (ZOO_BUILD_BENCH=ON): figures to report, never
# asserted. Run: build/bench/zoo_datasets_bench
find_package(benchmark REQUIRED)
find_package(ZLIB REQUIRED)
add_executable(zoo_datasets_bench datasets_bench.cpp)
target_link_libraries(zoo_datasets_bench PRIVATE zoo_datasets zoo_synthetic benchmark::benchmark ZLIB::ZLIB)
target_compile_definitions(zoo_datasets_bench PRIVATE ZOO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(zoo_datasets_bench PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench
  BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

# The matrix-product ceiling of this machine (fp32 and bf16), for the models'
# profiles: build/bench/zoo_gemm_bench --threads 2
# at::parallel_for is a header template: its OpenMP pragma takes effect only
# in code compiled with -fopenmp, as libzoo_core is. Without it the packed
# rows below ran on one thread whatever --threads said.
find_package(Torch REQUIRED)
find_package(OpenMP REQUIRED)
add_executable(zoo_gemm_bench gemm_bench.cpp)
target_link_libraries(zoo_gemm_bench PRIVATE zoo::core ${TORCH_LIBRARIES} benchmark::benchmark
  OpenMP::OpenMP_CXX)
set_target_properties(zoo_gemm_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench
  BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

# oneDNN's matmul and GRU primitives beside zoo's kernels at the models'
# shapes (docs/kernels.md): build/bench/zoo_dnnl_bench --threads 2
find_package(dnnl CONFIG REQUIRED)
add_executable(zoo_dnnl_bench dnnl_bench.cpp)
target_link_libraries(zoo_dnnl_bench PRIVATE zoo::core ${TORCH_LIBRARIES} DNNL::dnnl
  benchmark::benchmark OpenMP::OpenMP_CXX)
set_target_properties(zoo_dnnl_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench
  BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
