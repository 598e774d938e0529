# Installs backsub into a temporary prefix and builds examples/ against it, as a user would.
add_test(NAME install.example
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DPYTHON=${BACKSUB_PYTHON} -DPYTHON_INSTALL_DIR=${BACKSUB_PYTHON_INSTALL_DIR}
    -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/one_panel.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_example.cmake)
set_tests_properties(install.example PROPERTIES TIMEOUT 600 RESOURCE_LOCK build_tree)
