# BACKSUB_SANITIZE: the whole project (library, command, tests) under clang's AddressSanitizer
# and UndefinedBehaviorSanitizer, float-cast-overflow included (which g++'s UBSan lacks), any
# report being fatal. BACKSUB_FUZZ adds the scenario loader's libFuzzer target (tests/fuzz).
# Both need clang: the "sanitize" preset (CMakePresets.json) configures clang++-14 with both.
option(BACKSUB_SANITIZE "Build with -fsanitize=address,undefined,float-cast-overflow (clang)" OFF)
option(BACKSUB_FUZZ "Build the libFuzzer target of the scenario loader (clang; implies BACKSUB_SANITIZE)" OFF)
if(BACKSUB_FUZZ)
  set(BACKSUB_SANITIZE ON)
endif()
if(BACKSUB_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BACKSUB_SANITIZE and BACKSUB_FUZZ need clang (float-cast-overflow, libFuzzer): "
                        "configure with -DCMAKE_CXX_COMPILER=clang++-14 or --preset sanitize "
                        "(Debian: apt-get install clang-14 libclang-rt-14-dev)")
  endif()
  set(BACKSUB_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${BACKSUB_SANITIZER_FLAGS})
  add_link_options(${BACKSUB_SANITIZER_FLAGS})
  if(BACKSUB_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzer, in every target
  endif()
endif()
