# The `backsub` command. The target is backsub_cli because `backsub` names the runtime library;
# the executable is still called backsub, in ${CMAKE_BINARY_DIR}/apps.

# The built-in default scenario is scenarios/default.json, embedded at configure time so that the
# binary runs without any file and the two can never differ.
set(BACKSUB_DEFAULT_SCENARIO_FILE "${PROJECT_SOURCE_DIR}/scenarios/default.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${BACKSUB_DEFAULT_SCENARIO_FILE}")
file(READ "${BACKSUB_DEFAULT_SCENARIO_FILE}" BACKSUB_DEFAULT_SCENARIO_JSON)
configure_file(default_scenario.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp" @ONLY)

add_executable(backsub_cli
  main.cpp
  args.cpp
  method_names.cpp
  simulate.cpp
  report.cpp
  inspect.cpp
  linearize.cpp
  batch.cpp
  batch_file.cpp
  matrix_export.cpp
  input.cpp
  json_text.cpp
  progress.cpp
  runnable.cpp
  view.cpp
  "${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp")
target_include_directories(backsub_cli PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
# The batch results file (docs/batch-file.md).
find_package(netCDF REQUIRED)
target_link_libraries(backsub_cli PRIVATE backsub::backsub backsub_frontend backsub_view_page nlohmann_json::nlohmann_json netCDF::netcdf)
set_target_properties(backsub_cli PROPERTIES
  OUTPUT_NAME backsub
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/apps")
backsub_strict_warnings(backsub_cli)
backsub_shared_sanitizer_runtime(backsub_cli)  # started by the Python tests
