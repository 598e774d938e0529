# The Python package through pytest, importing it from the build tree (PYTHONPATH=build/python).
#   python.api      derivatives and simulate against the CLI to the bit, closed forms
#   python.errors   bad input raises InputError with the CLI's message
#   python.threads  the GIL is released (two runs overlap in time), Ctrl-C stops a run
#   python.memory   refcounts and memory flat over 10,000 calls
#   python.stub     the generated .pyi matches the module
#   python.plot     plots render to a non-trivial image
#   python.default_scenario  scenarios/default.json is what scenarios/make_default.py writes
#   python.campaign       batch binding vs `backsub batch`, dispersions read back, LocalCluster == serial
#   python.campaign_dask  a real scheduler and workers (one killed), a killed campaign resumed
#   python.campaign_reliability  loopback sockets, failed runs, checks before the first run,
#                         damaged results folders, locks, a full disk
#   python.campaign_metrics  requirement pass counts and intervals, metrics from the rollout,
#                         closed-loop LocalCluster == serial, refusals before any run
#   python.control  derivatives(x, u), callbacks vs the built-in feedback to the bit, K files
if(NOT TARGET backsub_python OR NOT TARGET backsub_cli)
  return()
endif()
set(_suites api errors threads memory stub plot default_scenario campaign campaign_dask campaign_reliability
            campaign_metrics control)
if(BACKSUB_SANITIZE)
  # Two suites measure what ASan changes by design: memory's flat resident size (its quarantine
  # keeps freed blocks) and threads' order of finishing (instrumented code raced against the
  # uninstrumented interpreter's own loop). The default build runs them.
  list(REMOVE_ITEM _suites memory threads)
endif()
foreach(name IN LISTS _suites)
  add_test(NAME python.${name}
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
            BACKSUB_CLI=$<TARGET_FILE:backsub_cli> BACKSUB_SCENARIOS=${PROJECT_SOURCE_DIR}/scenarios
            MPLBACKEND=Agg ${BACKSUB_SANITIZER_PYTHON_ENV}
            ${BACKSUB_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 300 LABELS python)
endforeach()
# Each well under a minute; the Dask ones start processes that must not outlive a hung test.
if(BACKSUB_SANITIZE)
  set(_dask_timeout 900)  # every worker process runs the sanitized module: several times slower
else()
  set(_dask_timeout 200)
endif()
set_tests_properties(python.campaign python.campaign_dask python.campaign_reliability python.campaign_metrics
                     PROPERTIES TIMEOUT ${_dask_timeout})
