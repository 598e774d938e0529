# cmake -P script: install, check the tree is relocatable, build and run the example against it;
# then the same example with backsub as a subdirectory.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

include(${CMAKE_CURRENT_LIST_DIR}/run.cmake)

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")

# Relocatable: nothing in the install tree may point into the build or source folder.
file(GLOB_RECURSE installed "${prefix}/*.cmake" "${prefix}/*.h" "${prefix}/*.py" "${prefix}/*.pyi")
foreach(f IN LISTS installed)
  file(READ "${f}" text)
  foreach(forbidden "${BUILD_DIR}" "${SOURCE_DIR}")
    string(FIND "${text}" "${forbidden}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "${f} refers to ${forbidden}: the package is not relocatable")
    endif()
  endforeach()
endforeach()

# Move the prefix before use, so any hidden absolute path would break the build.
file(RENAME "${prefix}" "${WORK_DIR}/moved-prefix")

# The example as flight software is built: plain, for this CPU, and for AVX2 (Eigen's alignment
# would differ from the library's without the target's definitions: a crash in a destructor).
foreach(flags "" "-march=native" "-mavx2")
  string(MAKE_C_IDENTIFIER "example${flags}" dir)
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples" -B "${WORK_DIR}/${dir}"
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/moved-prefix -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${flags}")
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/${dir}")
  run("${WORK_DIR}/${dir}/panel_and_slosh")
  message("[${flags}]\n${run_output}")
  # The example prints a table that ends at t = 10 and a back-substitution/QR agreement line.
  if(NOT run_output MATCHES "\n 10\\.00 ")
    message(FATAL_ERROR "example (${flags}) output has no row for t = 10 s")
  endif()
  string(REGEX MATCH "relative difference ([0-9.e+-]+)" _ "${run_output}")
  if(NOT CMAKE_MATCH_1 OR CMAKE_MATCH_1 GREATER 1e-10)
    message(FATAL_ERROR "back-substitution and QR disagree (${flags}): ${CMAKE_MATCH_1}")
  endif()
endforeach()

# Headers used without the target (bare include paths) under another alignment: a compile error
# naming the problem, never a build that crashes at run time.
execute_process(COMMAND ${CMAKE_CXX_COMPILER} -std=c++17 -mavx2 -fsyntax-only
                        -I${WORK_DIR}/moved-prefix/include -I${EIGEN_INCLUDE_DIR}
                        ${SOURCE_DIR}/examples/panel_and_slosh.cpp
                RESULT_VARIABLE code ERROR_VARIABLE errors OUTPUT_QUIET)
if(code EQUAL 0 OR NOT errors MATCHES "Eigen's alignment or allocation settings differ from the library's")
  message(FATAL_ERROR "an AVX2 build that bypasses the target was not refused at compile time:\n${errors}")
endif()

# Flight software in the loop: the example's own controller and backsub::Stepper give the CLI's
# closed-loop run of the same scenario, column for column and bit for bit.
run("${WORK_DIR}/example/closed_loop_slew" "${SOURCE_DIR}/examples/slew.json" "${WORK_DIR}/slew_log.csv")
message("${run_output}")
run("${BUILD_DIR}/apps/backsub" simulate "${SOURCE_DIR}/examples/slew.json" --out "${WORK_DIR}/slew_cli.csv")
run(${PYTHON} "${SOURCE_DIR}/tests/install/compare_logs.py" "${WORK_DIR}/slew_log.csv" "${WORK_DIR}/slew_cli.csv")
message("${run_output}")

# The Python package from the moved prefix's site-packages path, with no build tree in sight.
if(PYTHON_INSTALL_DIR)
  set(pydir "${WORK_DIR}/moved-prefix/${PYTHON_INSTALL_DIR}")
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${pydir} PYTHONDONTWRITEBYTECODE=1
      ${PYTHON} ${SOURCE_DIR}/tests/install/import_installed.py ${SCENARIO})
  string(REPLACE "\n" ";" lines "${run_output}")
  list(GET lines 0 imported_from)
  list(GET lines 1 qr_difference)
  if(NOT imported_from STREQUAL "${pydir}/backsub")
    message(FATAL_ERROR "backsub was imported from '${imported_from}', not the moved prefix ${pydir}\n${run_output}")
  endif()
  if(NOT EXISTS "${pydir}/backsub/__init__.pyi")
    message(FATAL_ERROR "the .pyi stub is not installed")
  endif()
  if(NOT EXISTS "${pydir}/backsub/manifest.json")
    message(FATAL_ERROR "the effector types' manifest.json is not installed")
  endif()
  if(qr_difference GREATER 1e-12)
    message(FATAL_ERROR "Python: back-substitution and QR disagree by ${qr_difference}")
  endif()
endif()

# add_subdirectory of the source tree, as a vendored dependency; tests, benchmarks and the CLI
# must stay off there.
# The library is built for this CPU there (-march=native) and the example plainly.
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/subdirectory" -B "${WORK_DIR}/subdir-build"
    -DBACKSUB_SOURCE_DIR=${SOURCE_DIR} -DCMAKE_BUILD_TYPE=Release -DBACKSUB_LIBRARY_FLAGS=-march=native)
if(EXISTS "${WORK_DIR}/subdir-build/backsub/tests" OR EXISTS "${WORK_DIR}/subdir-build/backsub/bench")
  message(FATAL_ERROR "add_subdirectory(backsub) built its tests or benchmarks")
endif()
run(${CMAKE_COMMAND} --build "${WORK_DIR}/subdir-build" -j 2)
run("${WORK_DIR}/subdir-build/panel_and_slosh")
if(NOT run_output MATCHES "\n 10\\.00 ")
  message(FATAL_ERROR "subdirectory build of the example printed no row for t = 10 s")
endif()
