# Independent-derivation tests: Kane's method in sympy.physics.mechanics against the runtime's mass
# matrix, forcing, accelerations and diagnostics, dumped by oracle_dump.
#   oracle.kanes_method.spec_hinged_slosh  test_kanes_method.py: hand-written SPEC model (hub, 2 hinged
#                                          rigid bodies, 2 spring-mass-dampers), checks the model files
#                                          against SPEC
#   oracle.kanes_method.<type_name>        test_generic_kanes_method.py: hub + 2 effectors of the type,
#                                          built from its model file by model_bridge.py
#   oracle.kanes_method.mixed              the same with one effector of every type
#   oracle.kanes_method.linearize          test_linearize_kane.py: KanesMethod.linearize vs `backsub linearize`
add_executable(oracle_dump oracle_dump.cpp "${PROJECT_SOURCE_DIR}/apps/method_names.cpp")
target_include_directories(oracle_dump PRIVATE "${PROJECT_SOURCE_DIR}/apps")
target_link_libraries(oracle_dump PRIVATE backsub::backsub nlohmann_json::nlohmann_json)
backsub_strict_warnings(oracle_dump)

# The registered effector types, discovered at configure time from the generated headers: the
# class names in registry.h's EffectorTypes list, mapped to each header's kTypeName.  The glob and
# the header contents are configure dependencies, so regenerating generated/ with a new type adds
# its test at the next build (or ctest after `cmake .`).
set(_oracle_gen_dir "${PROJECT_SOURCE_DIR}/generated/include/backsub/generated")
file(GLOB _oracle_headers CONFIGURE_DEPENDS "${_oracle_gen_dir}/*.h")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_oracle_headers})
file(READ "${_oracle_gen_dir}/registry.h" _oracle_registry)
if(NOT _oracle_registry MATCHES "using EffectorTypes = EffectorTypeList<([^>]*)>;")
  message(FATAL_ERROR "tests/oracle: no `using EffectorTypes = EffectorTypeList<...>;` in "
                      "${_oracle_gen_dir}/registry.h (template changed? update this parser)")
endif()
string(REGEX REPLACE "[ \t\r\n]" "" _oracle_classes "${CMAKE_MATCH_1}")
string(REPLACE "," ";" _oracle_classes "${_oracle_classes}")
set(BACKSUB_ORACLE_TYPES "")
foreach(_header IN LISTS _oracle_headers)
  file(STRINGS "${_header}" _lines REGEX "^struct [A-Za-z0-9_]+ {|kTypeName = \"")
  set(_class "")
  set(_type "")
  foreach(_line IN LISTS _lines)
    if(NOT _class AND _line MATCHES "^struct ([A-Za-z0-9_]+) {")
      set(_class "${CMAKE_MATCH_1}")
    elseif(NOT _type AND _line MATCHES "kTypeName = \"([A-Za-z0-9_]+)\"")
      set(_type "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  if(_class AND _type AND _class IN_LIST _oracle_classes)
    list(APPEND BACKSUB_ORACLE_TYPES "${_type}")
    list(REMOVE_ITEM _oracle_classes "${_class}")
  endif()
endforeach()
if(_oracle_classes)
  message(FATAL_ERROR "tests/oracle: no generated header defines the registered type(s) "
                      "${_oracle_classes} with a kTypeName")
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
