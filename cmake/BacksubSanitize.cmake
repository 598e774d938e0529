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
  # The Python module is loaded by an uninstrumented interpreter, which must preload the shared ASan
  # runtime (BACKSUB_SANITIZER_PRELOAD); the processes a Python test starts inherit that preload,
  # and a program linked with the static runtime refuses it ("incompatible ASan runtimes"). So the
  # programs Python starts link the shared one (backsub_shared_sanitizer_runtime); the others keep
  # the static runtime (libFuzzer needs it first in the library list; and it is faster).
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so
                  OUTPUT_VARIABLE BACKSUB_SANITIZER_PRELOAD OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT IS_ABSOLUTE "${BACKSUB_SANITIZER_PRELOAD}" OR NOT EXISTS "${BACKSUB_SANITIZER_PRELOAD}")
    message(FATAL_ERROR "BACKSUB_SANITIZE: ${CMAKE_CXX_COMPILER} has no shared ASan runtime "
                        "(libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so; Debian: apt-get install libclang-rt-14-dev)")
  endif()
  get_filename_component(BACKSUB_SANITIZER_RUNTIME_DIR "${BACKSUB_SANITIZER_PRELOAD}" DIRECTORY)
  # What a test runs an uninstrumented interpreter with: leak checking off, since CPython and NumPy
  # keep their allocations to the end by design (the C++ suites keep it on).
  set(BACKSUB_SANITIZER_PYTHON_ENV "LD_PRELOAD=${BACKSUB_SANITIZER_PRELOAD}"
      "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  if(BACKSUB_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for the fuzzer, in every target
  endif()
endif()

# A program or module that runs inside, or is started by, a sanitized Python process: the shared
# sanitizer runtime, found by rpath. Nothing without BACKSUB_SANITIZE.
function(backsub_shared_sanitizer_runtime target)
  if(BACKSUB_SANITIZE)
    target_link_options(${target} PRIVATE -shared-libsan "LINKER:-rpath,${BACKSUB_SANITIZER_RUNTIME_DIR}")
  endif()
endfunction()
