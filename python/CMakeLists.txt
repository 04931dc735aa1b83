# zoo's Python module (python/README.md): `import zoo` with
# PYTHONPATH=build/python. On when an interpreter with Debian's
# python3-torch (the same build as libtorch-dev) and pybind11 is found:
# ZOO_PYTHON_EXECUTABLE, else /usr/bin/python3, else python3 on the PATH (a
# pyenv or venv python3 first on the PATH has no Debian torch). Off, the
# rest of zoo builds as before and the pytest suite is not registered.
option(ZOO_PYTHON "Build the Python module when Python, torch and pybind11 are found" ON)
set(ZOO_PYTHON_EXECUTABLE "" CACHE FILEPATH "The Python whose torch the module is built for")
if(NOT ZOO_PYTHON)
  return()
endif()

set(candidates ${ZOO_PYTHON_EXECUTABLE} /usr/bin/python3)
find_program(ZOO_PATH_PYTHON python3)
if(ZOO_PATH_PYTHON)
  list(APPEND candidates ${ZOO_PATH_PYTHON})
endif()
string(REGEX MATCH "^[0-9]+\\.[0-9]+" torch_minor "${Torch_VERSION}")
set(chosen "")
foreach(py ${candidates})
  if(NOT EXISTS ${py})
    continue()
  endif()
  execute_process(COMMAND ${py} -c
    "import torch, pybind11; print(torch.__version__); print(pybind11.get_cmake_dir())"
    OUTPUT_VARIABLE probe RESULT_VARIABLE failed ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(failed)
    continue()
  endif()
  string(REPLACE "\n" ";" probe "${probe}")
  list(GET probe 0 py_torch)
  list(GET probe 1 py_pybind11_dir)
  # LibTorch's tensors are handed to Python's torch as they are: the two
  # must be one build (Debian's 1.13.1 reports itself as 1.13.0a0).
  if(NOT py_torch MATCHES "^${torch_minor}\\.")
    message(STATUS "zoo Python module: ${py} has torch ${py_torch}, LibTorch is ${Torch_VERSION}")
    continue()
  endif()
  set(chosen ${py})
  break()
endforeach()
if(NOT chosen)
  message(STATUS "zoo Python module: off (no python3 with torch ${torch_minor} and pybind11; "
    "scripts/install-packages.sh installs Debian's python3-torch and python3-pybind11)")
  return()
endif()
set(Python_EXECUTABLE ${chosen})
find_package(Python COMPONENTS Interpreter Development.Module)
if(NOT Python_Development.Module_FOUND)
  message(STATUS "zoo Python module: off (${chosen} has no development headers: python3-dev)")
  return()
endif()
set(pybind11_DIR ${py_pybind11_dir})
find_package(pybind11 CONFIG REQUIRED)
find_library(ZOO_TORCH_PYTHON torch_python HINTS ${TORCH_INSTALL_PREFIX}/lib REQUIRED)
message(STATUS "zoo Python module: ${chosen} (torch ${py_torch}, pybind11 ${pybind11_VERSION})")

set(ZOO_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
# A Python extension leaves libpython's symbols to the interpreter that
# loads it, so -Wl,--no-undefined (zoo's plugins) does not apply here.
# NO_EXTRAS: without pybind11's LTO (a minute more to link, nothing measured to gain).
pybind11_add_module(zoo_python MODULE NO_EXTRAS src/module.cpp src/bind_data.cpp src/bind_models.cpp)
set_target_properties(zoo_python PROPERTIES
  OUTPUT_NAME _zoo
  LIBRARY_OUTPUT_DIRECTORY ${ZOO_PYTHON_DIR}/zoo
  BUILD_RPATH "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(zoo_python PRIVATE zoo_pipeline zoo_report ${ZOO_TORCH_PYTHON})

# The package's Python files beside the extension, refreshed on each build.
file(GLOB zoo_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/zoo/*.py)
set(copied "")
foreach(src ${zoo_python_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${ZOO_PYTHON_DIR}/zoo/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${ZOO_PYTHON_DIR}/zoo/${name}
    DEPENDS ${src})
  list(APPEND copied ${ZOO_PYTHON_DIR}/zoo/${name})
endforeach()
add_custom_target(zoo_python_package ALL DEPENDS ${copied})
add_dependencies(zoo_python zoo_python_package)
set(ZOO_PYTHON_EXECUTABLE_CHOSEN ${chosen} PARENT_SCOPE)
set(ZOO_PYTHON_DIR ${ZOO_PYTHON_DIR} PARENT_SCOPE)
