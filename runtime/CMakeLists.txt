file(GLOB BACKSUB_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(backsub ${BACKSUB_RUNTIME_SOURCES})
add_library(backsub::backsub ALIAS backsub)
target_include_directories(backsub PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(backsub PUBLIC backsub::generated Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_features(backsub PUBLIC cxx_std_17)
set_target_properties(backsub PROPERTIES POSITION_INDEPENDENT_CODE ON)
backsub_strict_warnings(backsub)
set_target_properties(backsub PROPERTIES EXPORT_NAME backsub)
