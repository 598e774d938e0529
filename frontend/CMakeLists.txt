# What the `backsub` command and the Python module share about running as a program, not about
# the dynamics: the output files that appear only when complete (output_file.h), the SIGINT and
# SIGTERM guard that stops a run between steps (interrupt.h) and UsageError. A static library of
# its own, not installed: backsub::backsub itself writes no file and installs no signal handler.
add_library(backsub_frontend STATIC interrupt.cpp output_file.cpp)
target_include_directories(backsub_frontend PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(backsub_frontend PUBLIC backsub::backsub)
set_target_properties(backsub_frontend PROPERTIES POSITION_INDEPENDENT_CODE ON)
backsub_strict_warnings(backsub_frontend)
