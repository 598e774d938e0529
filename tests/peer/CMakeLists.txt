# MuJoCo as a peer engine: its accelerations against backsub's (docs/mujoco-peer.md).
if(NOT TARGET backsub_mujoco_peer)
  add_subdirectory(${PROJECT_SOURCE_DIR}/bench/peer ${PROJECT_BINARY_DIR}/bench/peer)
endif()

add_executable(peer_tests test_mujoco_agreement.cpp)
target_include_directories(peer_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(peer_tests PRIVATE backsub_mujoco_peer GTest::gtest_main)
backsub_strict_warnings(peer_tests)
gtest_discover_tests(peer_tests TEST_PREFIX "peer." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
