# MuJoCo as a peer engine (docs/mujoco-peer.md): used by the benchmark and by tests/peer only.
# Nothing here is installed or exported; the backsub library does not depend on MuJoCo.
# Added from bench/ or from tests/peer, whichever comes first.
find_package(mujoco REQUIRED)

add_library(backsub_mujoco_peer STATIC mjcf.cpp)
target_include_directories(backsub_mujoco_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(backsub_mujoco_peer PUBLIC backsub::backsub mujoco::mujoco)
backsub_strict_warnings(backsub_mujoco_peer)

add_executable(scenario_to_mjcf scenario_to_mjcf.cpp)
target_link_libraries(scenario_to_mjcf PRIVATE backsub_mujoco_peer)
backsub_strict_warnings(scenario_to_mjcf)
