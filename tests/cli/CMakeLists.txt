# End-to-end tests of the `backsub` command (the scenario loader's own tests are in tests/runtime).

if(TARGET backsub_cli)
  add_executable(backsub_cli_tests cli_runner.cpp test_all_scenarios.cpp test_cli_bad_input.cpp
                                   test_cli_runs.cpp test_cli_control.cpp test_cli_reliability.cpp)
  target_include_directories(backsub_cli_tests PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
  target_link_libraries(backsub_cli_tests PRIVATE backsub::backsub nlohmann_json::nlohmann_json
                        GTest::gtest_main)
  target_compile_definitions(backsub_cli_tests PRIVATE
    BACKSUB_EXE="$<TARGET_FILE:backsub_cli>"
    BACKSUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(backsub_cli_tests backsub_cli)
  backsub_strict_warnings(backsub_cli_tests)
  gtest_discover_tests(backsub_cli_tests TEST_PREFIX "cli." PROPERTIES TIMEOUT 120)
endif()

# `cmake --build <dir> --target backsub_cli_all` builds just this part of the project.
add_custom_target(backsub_cli_all)
add_dependencies(backsub_cli_all backsub_scenario_tests)
if(TARGET backsub_cli)
  add_dependencies(backsub_cli_all backsub_cli backsub_cli_tests)
endif()

# `backsub linearize`: docs/linearization.md JSON, .npz / .mat exports read back by NumPy and scipy.io.
if(TARGET backsub_cli AND BACKSUB_PYTHON)
  add_test(NAME cli.linearize.export
           COMMAND ${CMAKE_COMMAND} -E env BACKSUB_EXE=$<TARGET_FILE:backsub_cli>
                   BACKSUB_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1
                   ${BACKSUB_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_linearize_export.py)
  set_tests_properties(cli.linearize.export PROPERTIES TIMEOUT 120)
endif()

# `backsub batch`: the NetCDF-4 file read by xarray, each instance against `backsub simulate`.
if(TARGET backsub_cli AND BACKSUB_PYTHON)
  add_test(NAME cli.batch
           COMMAND ${CMAKE_COMMAND} -E env BACKSUB_EXE=$<TARGET_FILE:backsub_cli>
                   BACKSUB_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1
                   ${BACKSUB_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_batch_cli.py)
  set_tests_properties(cli.batch PROPERTIES TIMEOUT 120)
endif()

# Round two of hostile input: outputs that are inputs, override files, result sizes, seeds, coarse steps.
if(TARGET backsub_cli AND BACKSUB_PYTHON)
  add_test(NAME cli.reliability_inputs
           COMMAND ${CMAKE_COMMAND} -E env BACKSUB_EXE=$<TARGET_FILE:backsub_cli>
                   BACKSUB_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1
                   ${BACKSUB_PYTHON} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_reliability_inputs.py)
  set_tests_properties(cli.reliability_inputs PROPERTIES TIMEOUT 300)
endif()
