# cmake -P script: backsub's -Werror is its own. In the project's build (OPTIONS: the backsub
# target's COMPILE_OPTIONS, evaluated by ctest) it is on; in a consumer's add_subdirectory build it
# is off, and the consumer's own warning stays a warning.
include(${CMAKE_CURRENT_LIST_DIR}/run.cmake)

foreach(flag -Wall -Wextra -Werror)
  if(NOT "${OPTIONS}" MATCHES "(^|;)${flag}(;|$)")
    message(FATAL_ERROR "the project's own backsub target lacks ${flag}: ${OPTIONS}")
  endif()
endforeach()

file(REMOVE_RECURSE "${WORK_DIR}")
run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/warnings" -B "${WORK_DIR}"
    -DBACKSUB_SOURCE_DIR=${SOURCE_DIR} -DCMAKE_BUILD_TYPE=Release)
file(READ "${WORK_DIR}/backsub_options.txt" consumer_options)
if(NOT consumer_options MATCHES "-Wall" OR consumer_options MATCHES "-Werror")
  message(FATAL_ERROR "in a subdirectory build backsub should warn without -Werror: ${consumer_options}")
endif()
run(${CMAKE_COMMAND} --build "${WORK_DIR}" --target consumer)
if(NOT "${run_output}${run_errors}" MATCHES "Wunused-variable")
  message(FATAL_ERROR "the consumer's own warning was not reported, so this test proves nothing:\n${run_output}${run_errors}")
endif()
if(EXISTS "${WORK_DIR}/backsub/runtime/libbacksub.a")
  message(FATAL_ERROR "building the consumer's objects built the backsub library (slow test)")
endif()
