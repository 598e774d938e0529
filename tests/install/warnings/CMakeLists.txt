# A user project that vendors backsub with add_subdirectory and compiles, with warnings on but not
# as errors, a file that includes backsub's headers and has a warning of its own.
cmake_minimum_required(VERSION 3.21)
project(backsub_warnings_consumer LANGUAGES CXX)
add_subdirectory(${BACKSUB_SOURCE_DIR} backsub)

# What backsub compiles its own library with here (the test checks it warns without -Werror); the
# consumer's build below fails if backsub passed -Werror on to its users.
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/backsub_options.txt
     CONTENT "$<TARGET_PROPERTY:backsub,COMPILE_OPTIONS>")

add_library(consumer OBJECT consumer.cpp)
target_link_libraries(consumer PRIVATE backsub::backsub)
target_compile_options(consumer PRIVATE -Wall -Wextra)
# An object library needs backsub's headers and usage requirements, not the built library.
set_target_properties(consumer PROPERTIES OPTIMIZE_DEPENDENCIES ON)
