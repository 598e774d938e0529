cmake_minimum_required(VERSION 3.21)
# Release means -O2 here (the benchmarks' documented configuration) unless the user says otherwise.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags for Release builds")
project(backsub VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(BACKSUB_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(BACKSUB_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(BACKSUB_BUILD_APPS "Build the backsub command" ${PROJECT_IS_TOP_LEVEL})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)

include(BacksubWarnings)
include(BacksubSanitize)
include(BacksubPython)

add_subdirectory(generated)
add_subdirectory(runtime)
if(BACKSUB_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(BACKSUB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
include(BacksubInstall)

if(BACKSUB_BUILD_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
