# Independent-derivation test: Kane's method in sympy.physics.mechanics (test_kanes_method.py)
# against the runtime's mass matrix, accelerations and diagnostics, dumped by oracle_dump.
add_executable(oracle_dump oracle_dump.cpp)
target_link_libraries(oracle_dump PRIVATE backsub::backsub nlohmann_json::nlohmann_json)
backsub_strict_warnings(oracle_dump)

if(BACKSUB_PYTHON)
  add_test(NAME oracle.kanes_method
           COMMAND ${CMAKE_COMMAND} -E env BACKSUB_ORACLE_DUMP=$<TARGET_FILE:oracle_dump>
                   PYTHONDONTWRITEBYTECODE=1 ${BACKSUB_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(oracle.kanes_method PROPERTIES TIMEOUT 300 LABELS "oracle")
endif()
