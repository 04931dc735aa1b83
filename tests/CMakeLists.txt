# One GoogleTest suite per top-level folder; fixtures are built or written by
# the tests themselves.
find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(core)
add_subdirectory(datasets)
add_subdirectory(plugins)
add_subdirectory(eval)
add_subdirectory(sdk)
