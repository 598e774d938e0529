# Independent-derivation tests: Kane's method in sympy.physics.mechanics against the runtime's mass
# matrix, forcing, accelerations and diagnostics, dumped by oracle_dump.
#   oracle.kanes_method.spec_hinged_slosh  test_kanes_method.py: hand-written SPEC model (hub, 2 hinged
#                                          rigid bodies, 2 spring-mass-dampers), checks the model files
#                                          against SPEC
#   oracle.kanes_method.<type_name>        test_generic_kanes_method.py: hub + 2 effectors of the type,
#                                          built from its model file by model_bridge.py
#   oracle.kanes_method.mixed              the same with one effector of every type
#   oracle.kanes_method.linearize          test_linearize_kane.py: KanesMethod.linearize vs `backsub linearize`
add_executable(oracle_dump oracle_dump.cpp)
target_link_libraries(oracle_dump PRIVATE backsub::backsub nlohmann_json::nlohmann_json)
backsub_strict_warnings(oracle_dump)

# The registered effector types, read at configure time from the generator's manifest
# (generated/manifest.json: "effectors", in registry.h's EffectorTypes order). It is a configure
# dependency, so regenerating generated/ with a new type adds its test at the next build (or ctest
# after `cmake .`).
set(_oracle_manifest "${PROJECT_SOURCE_DIR}/generated/manifest.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_oracle_manifest}")
file(READ "${_oracle_manifest}" _oracle_json)
string(JSON _oracle_count ERROR_VARIABLE _oracle_error LENGTH "${_oracle_json}" effectors)
if(_oracle_error)
  message(FATAL_ERROR "tests/oracle: ${_oracle_manifest} has no \"effectors\" list "
                      "(${_oracle_error}): regenerate generated/")
endif()
set(BACKSUB_ORACLE_TYPES "")
if(_oracle_count GREATER 0)
  math(EXPR _oracle_last "${_oracle_count} - 1")
  foreach(_i RANGE ${_oracle_last})
    string(JSON _type GET "${_oracle_json}" effectors ${_i} type_name)
    list(APPEND BACKSUB_ORACLE_TYPES "${_type}")
  endforeach()
endif()
list(SORT BACKSUB_ORACLE_TYPES)

if(BACKSUB_PYTHON)
  set(_oracle_env BACKSUB_ORACLE_DUMP=$<TARGET_FILE:oracle_dump> PYTHONDONTWRITEBYTECODE=1)
  set(_oracle_pytest ${BACKSUB_PYTHON} -m pytest -q -p no:cacheprovider)

  add_test(NAME oracle.kanes_method.spec_hinged_slosh
           COMMAND ${CMAKE_COMMAND} -E env ${_oracle_env}
                   ${_oracle_pytest} ${CMAKE_CURRENT_SOURCE_DIR}/test_kanes_method.py)
  set(_oracle_tests oracle.kanes_method.spec_hinged_slosh)

  string(REPLACE ";" "," _oracle_type_csv "${BACKSUB_ORACLE_TYPES}")
  foreach(_system IN LISTS BACKSUB_ORACLE_TYPES ITEMS mixed)
    add_test(NAME oracle.kanes_method.${_system}
             COMMAND ${CMAKE_COMMAND} -E env ${_oracle_env} BACKSUB_ORACLE_SYSTEM=${_system}
                     BACKSUB_ORACLE_CTEST_TYPES=${_oracle_type_csv}
                     ${_oracle_pytest} ${CMAKE_CURRENT_SOURCE_DIR}/test_generic_kanes_method.py)
    list(APPEND _oracle_tests oracle.kanes_method.${_system})
  endforeach()
  # oracle.kanes_method.linearize  test_linearize_kane.py: KanesMethod.linearize of a hub with one
  #                                hinged rigid body and one spring-mass-damper vs `backsub linearize`
  if(TARGET backsub_cli)
    add_test(NAME oracle.kanes_method.linearize
             COMMAND ${CMAKE_COMMAND} -E env ${_oracle_env} BACKSUB_EXE=$<TARGET_FILE:backsub_cli>
                     ${_oracle_pytest} ${CMAKE_CURRENT_SOURCE_DIR}/test_linearize_kane.py)
    list(APPEND _oracle_tests oracle.kanes_method.linearize)
  endif()
  set_tests_properties(${_oracle_tests} PROPERTIES TIMEOUT 300 LABELS "oracle")
  if(TARGET backsub_cli)
    # SymPy's Linearizer differentiates the whole symbolic system: about a minute on an idle core.
    set_tests_properties(oracle.kanes_method.linearize PROPERTIES TIMEOUT 900)
  endif()
endif()
