# GoogleTest suites of the runtime library. Helpers shared with benchmarks live in tests/support.
set(BACKSUB_TEST_SUPPORT_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../support)

function(backsub_runtime_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${BACKSUB_TEST_SUPPORT_DIR})
  target_link_libraries(${name} PRIVATE backsub::backsub GTest::gtest_main)
  backsub_strict_warnings(${name})
  # NO_PRETTY_VALUES: ctest names end in the case, e.g. Equivalence.Test/HingedRigidBody.
  gtest_discover_tests(${name} NO_PRETTY_VALUES DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

backsub_runtime_test(runtime_tests
  test_api.cpp
  test_analytic.cpp
  test_analytic_spinning_body.cpp
  test_analytic_translating_body.cpp
  test_analytic_dual_hinged_rigid_body.cpp
  test_analytic_hinged_rigid_body_chain.cpp
  test_analytic_spherical_pendulum.cpp
  test_analytic_spinning_body_two_dof.cpp
  test_analytic_vscmg.cpp
  test_analytic_kinematics.cpp
  test_conservation.cpp
  test_equivalence.cpp
  test_integrators.cpp
  test_mrp.cpp
  test_scalar_types.cpp
  test_batch.cpp
  test_effector_lanes.cpp
  test_method_names.cpp)
# test_effector_lanes.cpp reads the kernel tables (runtime/src/simd/kernel.h).
target_include_directories(runtime_tests PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
find_package(Threads REQUIRED)
target_link_libraries(runtime_tests PRIVATE Threads::Threads)

# Its own executable: it replaces the global allocation functions.
backsub_runtime_test(runtime_no_allocation_test test_no_allocation.cpp)

# Linear models: finite differences, closed forms, simulated frequencies of the default scenario;
# the inputs u of the derivative path and the closed loop, single and batch.
backsub_runtime_test(linearize_tests test_linearize.cpp test_inputs.cpp test_control.cpp test_batch_control.cpp
  test_batch_metrics.cpp)
target_compile_definitions(linearize_tests PRIVATE BACKSUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Every kernel object shares no VEX-encoded (AVX) code with generic files (docs/simd-dispatch.md).
get_property(_simd_kernel_targets GLOBAL PROPERTY BACKSUB_SIMD_KERNEL_TARGETS)
get_property(_simd_kernel_objects GLOBAL PROPERTY BACKSUB_SIMD_KERNEL_OBJECTS)
foreach(arch ${_simd_kernel_objects})
  add_test(NAME runtime.simd_kernel_isolation_${arch}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_kernel_isolation.sh
                   $<TARGET_OBJECTS:backsub_simd_${arch}> backsub_xsimd_${arch})
endforeach()

# The scenario loader, validator, writer and their documentation, in process.
add_executable(backsub_scenario_tests test_scenario_loader.cpp test_scenario_generic.cpp
                                      test_every_type_scenario.cpp test_scenario_docs.cpp test_poses.cpp
                                      test_paths.cpp)
target_include_directories(backsub_scenario_tests PRIVATE ${BACKSUB_TEST_SUPPORT_DIR})
target_link_libraries(backsub_scenario_tests PRIVATE backsub::backsub nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(backsub_scenario_tests PRIVATE
  BACKSUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
backsub_strict_warnings(backsub_scenario_tests)
# A hang guard: the free runs of every scenario take seconds, close to a minute sanitized.
if(BACKSUB_SANITIZE)
  set(_scenario_timeout 300)
else()
  set(_scenario_timeout 60)
endif()
gtest_discover_tests(backsub_scenario_tests TEST_PREFIX "scenario." PROPERTIES TIMEOUT ${_scenario_timeout})


# The equivalence suite on every SIMD path of the derivative path, forced through BACKSUB_SIMD
# (docs/simd-dispatch.md; test_equivalence.cpp reads it); a path this CPU cannot run is reported
# as skipped. The targets are runtime/CMakeLists.txt's kernels and the scalar template.
foreach(target scalar ${_simd_kernel_targets})
  add_test(NAME runtime.equivalence_on_${target}
           COMMAND runtime_tests --gtest_filter=Equivalence.*:MassMatrix.*:EffectorLanes.*)
  set_tests_properties(runtime.equivalence_on_${target} PROPERTIES
    ENVIRONMENT BACKSUB_SIMD=${target} TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "this CPU does not support")
endforeach()

# The headers most files include name no generated type: adding a type rebuilds only the files
# that include one of these (effector_types.h is where the type list enters the runtime).
get_target_property(_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
add_test(NAME runtime.type_free_headers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_type_free_headers.sh ${CMAKE_CXX_COMPILER}
                 ${PROJECT_SOURCE_DIR}/runtime/include ${PROJECT_SOURCE_DIR}/generated/include ${_eigen_include}
                 -- backsub/backsub.h backsub/batch.h backsub/dynamics.h backsub/effector_types.h
                    backsub/full_matrix.h backsub/model.h backsub/scenario.h)
