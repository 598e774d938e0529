# The scenario loader's fuzz target. Every build replays the regression corpus (corpus/: every
# finding so far, and the hostile inputs of issue 17) and the shipped scenarios through it as a
# plain program; BACKSUB_FUZZ (clang) also builds the libFuzzer binary and a bounded smoke run.

add_executable(fuzz_replay replay_main.cpp fuzz_scenario_loader.cpp)
target_link_libraries(fuzz_replay PRIVATE backsub::backsub)
backsub_strict_warnings(fuzz_replay)
add_test(NAME fuzz.replay_corpus
  COMMAND fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus ${PROJECT_SOURCE_DIR}/scenarios)
set_tests_properties(fuzz.replay_corpus PROPERTIES TIMEOUT 120)

if(BACKSUB_FUZZ)
  add_executable(fuzz_scenario_loader fuzz_scenario_loader.cpp)
  target_link_libraries(fuzz_scenario_loader PRIVATE backsub::backsub)
  target_link_options(fuzz_scenario_loader PRIVATE -fsanitize=fuzzer)
  backsub_strict_warnings(fuzz_scenario_loader)
  # Open-ended fuzzing is for people (README); CI gets a bounded run from the seeds. libFuzzer
  # writes new inputs into the first folder: the build tree's, never the committed corpus.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/smoke-corpus)
  add_test(NAME fuzz.smoke
    COMMAND fuzz_scenario_loader -runs=20000 -max_len=8192 -timeout=10 -rss_limit_mb=2048
            -dict=${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict ${CMAKE_CURRENT_BINARY_DIR}/smoke-corpus
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus ${PROJECT_SOURCE_DIR}/scenarios)
  set_tests_properties(fuzz.smoke PROPERTIES TIMEOUT 600)
endif()

# The overrides file of `backsub batch` (and the Python module's override objects), the same way.
add_executable(fuzz_overrides_replay replay_main.cpp fuzz_overrides.cpp)
target_link_libraries(fuzz_overrides_replay PRIVATE backsub::backsub nlohmann_json::nlohmann_json)
target_compile_definitions(fuzz_overrides_replay PRIVATE
  BACKSUB_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/scenarios/default.json")
backsub_strict_warnings(fuzz_overrides_replay)
add_test(NAME fuzz.replay_overrides_corpus
  COMMAND fuzz_overrides_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus-overrides)
set_tests_properties(fuzz.replay_overrides_corpus PROPERTIES TIMEOUT 120)

if(BACKSUB_FUZZ)
  add_executable(fuzz_overrides fuzz_overrides.cpp)
  target_link_libraries(fuzz_overrides PRIVATE backsub::backsub nlohmann_json::nlohmann_json)
  target_compile_definitions(fuzz_overrides PRIVATE
    BACKSUB_DEFAULT_SCENARIO="${PROJECT_SOURCE_DIR}/scenarios/default.json")
  target_link_options(fuzz_overrides PRIVATE -fsanitize=fuzzer)
  backsub_strict_warnings(fuzz_overrides)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/smoke-corpus-overrides)
  add_test(NAME fuzz.smoke_overrides
    COMMAND fuzz_overrides -runs=5000 -max_len=4096 -timeout=10 -rss_limit_mb=2048
            -dict=${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict ${CMAKE_CURRENT_BINARY_DIR}/smoke-corpus-overrides
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus-overrides)
  set_tests_properties(fuzz.smoke_overrides PROPERTIES TIMEOUT 600)
endif()

# Campaign files (read by the Python package): a bounded mutation fuzzer over corpus-campaign/,
# seeded, so every build replays the same inputs; any exception but InputError is a finding.
# In the sanitizer build the interpreter preloads the sanitizer runtime (BacksubSanitize.cmake).
if(TARGET backsub_python AND BACKSUB_PYTHON)
  add_test(NAME fuzz.campaign_files
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
            BACKSUB_SCENARIOS=${PROJECT_SOURCE_DIR}/scenarios ${BACKSUB_SANITIZER_PYTHON_ENV}
            ${BACKSUB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_campaign.py
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus-campaign 400)
  set_tests_properties(fuzz.campaign_files PROPERTIES TIMEOUT 300)
endif()
