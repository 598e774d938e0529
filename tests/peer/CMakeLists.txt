# MuJoCo as a peer engine: its accelerations against backsub's (docs/mujoco-peer.md).
if(NOT TARGET backsub_mujoco_peer)
  add_subdirectory(${PROJECT_SOURCE_DIR}/bench/peer ${PROJECT_BINARY_DIR}/bench/peer)
endif()

add_executable(peer_tests test_mujoco_agreement.cpp)
target_include_directories(peer_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(peer_tests PRIVATE backsub_mujoco_peer GTest::gtest_main)
target_compile_definitions(peer_tests PRIVATE BACKSUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
backsub_strict_warnings(peer_tests)
gtest_discover_tests(peer_tests TEST_PREFIX "peer." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The command: a scenario of panels and particles is translated (and compiled by MuJoCo before
# anything is printed); another type is refused by name, with exit code 2.
add_test(NAME peer.scenario_to_mjcf.default
         COMMAND scenario_to_mjcf ${PROJECT_SOURCE_DIR}/scenarios/default.json)
set_tests_properties(peer.scenario_to_mjcf.default PROPERTIES
  PASS_REGULAR_EXPRESSION "<freejoint name=\"hub_free\"/>.*name=\"linear_spring_mass_dampers_9_rho\" type=\"slide\"")
add_test(NAME peer.scenario_to_mjcf.refuses_other_types
         COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:scenario_to_mjcf>
                 -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/spinning_body.json
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_refusal.cmake)
