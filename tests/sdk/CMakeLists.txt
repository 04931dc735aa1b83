# The third-party path: install zoo, build the plugin template out of tree
# against it, and run it with the installed `zoo`.
add_test(NAME sdk.InstallAndBuildTemplate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_template.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(sdk.InstallAndBuildTemplate PROPERTIES TIMEOUT 600)
