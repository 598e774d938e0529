# Header-only library of the generated effector terms.
add_library(backsub_generated INTERFACE)
add_library(backsub::generated ALIAS backsub_generated)
target_include_directories(backsub_generated INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(backsub_generated INTERFACE Eigen3::Eigen)
target_compile_features(backsub_generated INTERFACE cxx_std_17)
set_target_properties(backsub_generated PROPERTIES EXPORT_NAME generated)

if(BACKSUB_PYTHON)
  add_custom_target(regenerate
    COMMAND ${CMAKE_COMMAND} -E env PYTHONHASHSEED=0
            ${BACKSUB_PYTHON} -m generator --out ${CMAKE_CURRENT_SOURCE_DIR}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    COMMENT "Regenerating generated/ from generator/models"
    VERBATIM)
endif()
