# The pytest suite of the Python module (python/README.md), when it is built.
if(NOT TARGET zoo_python)
  return()
endif()
add_test(NAME python.pytest
  COMMAND ${ZOO_PYTHON_EXECUTABLE_CHOSEN} -m pytest -q -p no:cacheprovider
    ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES
  ENVIRONMENT "PYTHONPATH=${ZOO_PYTHON_DIR};ZOO_BIN=$<TARGET_FILE:zoo>;ZOO_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  TIMEOUT 600)
