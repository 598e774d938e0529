find_package(benchmark REQUIRED)

# MuJoCo as a peer engine (docs/mujoco-peer.md); tests/peer may have added it already.
if(NOT TARGET backsub_mujoco_peer)
  add_subdirectory(peer)
endif()

add_executable(backsub_bench backsub_bench.cpp batch_bench.cpp mujoco_bench.cpp)
target_include_directories(backsub_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(backsub_bench PRIVATE backsub::backsub backsub_mujoco_peer benchmark::benchmark)
backsub_strict_warnings(backsub_bench)
# Instructions per evaluation under valgrind (count_instructions.sh).
add_executable(count_derivatives count_derivatives.cpp)
target_link_libraries(count_derivatives PRIVATE backsub::backsub backsub_mujoco_peer)
backsub_strict_warnings(count_derivatives)

string(TOUPPER "${CMAKE_BUILD_TYPE}" _bench_config)
target_compile_definitions(backsub_bench PRIVATE
  BACKSUB_BUILD_INFO="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bench_config}}")

if(BACKSUB_PYTHON)
  add_custom_target(fig4
    COMMAND ${BACKSUB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fig4.py
            --bench $<TARGET_FILE:backsub_bench> --out ${CMAKE_CURRENT_SOURCE_DIR}/results
    DEPENDS backsub_bench USES_TERMINAL
    COMMENT "Running the Fig. 4 benchmark grid (several minutes)")
endif()

# `backsub view` of the default run: the page writer's own work (docs/viewer.md).
if(TARGET backsub_view_page AND TARGET backsub_cli)
  add_executable(view_bench view_bench.cpp)
  target_link_libraries(view_bench PRIVATE backsub_view_page benchmark::benchmark)
  target_compile_definitions(view_bench PRIVATE BACKSUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             BACKSUB_EXE="$<TARGET_FILE:backsub_cli>")
  add_dependencies(view_bench backsub_cli)
  backsub_strict_warnings(view_bench)
endif()
