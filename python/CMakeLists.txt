# The Python package: backsub/ (pure Python) plus the _core extension, assembled in
# ${CMAKE_BINARY_DIR}/python/backsub so that PYTHONPATH=build/python imports it from the build tree.
# pybind11 finds the headers of BACKSUB_PYTHON's interpreter, the one the tests and README use.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE "${BACKSUB_PYTHON}")
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND OR NOT BACKSUB_PYTHON)
  message(WARNING "backsub: the Python package is not built: it needs pybind11 (Debian: apt-get "
                  "install pybind11-dev python3-pybind11) and BACKSUB_PYTHON")
  return()
endif()

set(BACKSUB_PYTHON_PACKAGE_DIR "${CMAKE_BINARY_DIR}/python/backsub")
pybind11_add_module(backsub_python MODULE
  src/module.cpp src/registry.cpp src/system.cpp src/batch.cpp src/linear.cpp src/view.cpp)
target_link_libraries(backsub_python PRIVATE backsub::backsub backsub_frontend backsub_view_page
                      nlohmann_json::nlohmann_json)
set_target_properties(backsub_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${BACKSUB_PYTHON_PACKAGE_DIR}")
backsub_strict_warnings(backsub_python)
backsub_shared_sanitizer_runtime(backsub_python)

# The pure-Python sources, the PEP 561 marker (the package has types: the stub below) and the
# generator's manifest of the effector types (their fields' meanings and units, which
# effector_types() joins to _core's registry), copied (re-copied when they change) next to the
# extension.
file(GLOB BACKSUB_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/backsub/*.py")
list(APPEND BACKSUB_PYTHON_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/backsub/py.typed"
                                   "${PROJECT_SOURCE_DIR}/generated/manifest.json")
set(BACKSUB_PYTHON_COPIES "")
foreach(src IN LISTS BACKSUB_PYTHON_SOURCES)
  get_filename_component(name "${src}" NAME)
  configure_file("${src}" "${BACKSUB_PYTHON_PACKAGE_DIR}/${name}" COPYONLY)
  list(APPEND BACKSUB_PYTHON_COPIES "${BACKSUB_PYTHON_PACKAGE_DIR}/${name}")
endforeach()

# The .pyi stub, generated from the built module's registry and the package (backsub/_stubgen.py).
set(BACKSUB_PYTHON_STUB "${BACKSUB_PYTHON_PACKAGE_DIR}/__init__.pyi")
add_custom_command(OUTPUT "${BACKSUB_PYTHON_STUB}"
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
          ${BACKSUB_SANITIZER_PYTHON_ENV} ${BACKSUB_PYTHON} -m backsub._stubgen --out "${BACKSUB_PYTHON_STUB}"
  DEPENDS backsub_python ${BACKSUB_PYTHON_COPIES}
  COMMENT "Generating backsub/__init__.pyi from the registry"
  VERBATIM)
add_custom_target(backsub_python_stub ALL DEPENDS "${BACKSUB_PYTHON_STUB}")

# Installed under the prefix's site-packages path (relative, so the tree stays relocatable).
if(NOT BACKSUB_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${BACKSUB_PYTHON} -c
    "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'base': '', 'platbase': ''}).lstrip('/'))"
    OUTPUT_VARIABLE _pydir OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(BACKSUB_PYTHON_INSTALL_DIR "${_pydir}" CACHE STRING
      "Where `cmake --install` puts the backsub Python package, relative to the prefix")
endif()
install(TARGETS backsub_python LIBRARY DESTINATION "${BACKSUB_PYTHON_INSTALL_DIR}/backsub")
install(FILES ${BACKSUB_PYTHON_SOURCES} "${BACKSUB_PYTHON_STUB}"
  DESTINATION "${BACKSUB_PYTHON_INSTALL_DIR}/backsub")
