# scenario_to_mjcf on a scenario with a type MuJoCo is not given: exit code 2, one line naming
# the list, nothing on stdout.
execute_process(COMMAND ${COMMAND} ${SCENARIO} RESULT_VARIABLE code OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT code EQUAL 2)
  message(FATAL_ERROR "exit code ${code}, expected 2 (stderr: ${err})")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "wrote to stdout: ${out}")
endif()
if(NOT err MATCHES "^scenario_to_mjcf: spinning_bodies: the MuJoCo translation has no spinning_body")
  message(FATAL_ERROR "unexpected message: ${err}")
endif()
