# The generator needs a Python that imports sympy and jinja2. The first python3 on PATH may be a
# private build that cannot see Debian's packages, so /usr/bin/python3 is tried first.
if(NOT BACKSUB_PYTHON)
  foreach(candidate /usr/bin/python3 python3 python)
    find_program(_backsub_py_${candidate} NAMES ${candidate} NO_CACHE)
    set(_py "${_backsub_py_${candidate}}")
    if(_py)
      execute_process(COMMAND "${_py}" -c "import sympy, jinja2"
                      RESULT_VARIABLE _ok OUTPUT_QUIET ERROR_QUIET)
      if(_ok EQUAL 0)
        set(BACKSUB_PYTHON "${_py}" CACHE FILEPATH "Python interpreter with sympy and jinja2")
        break()
      endif()
    endif()
  endforeach()
endif()
if(BACKSUB_PYTHON)
  message(STATUS "backsub: generator Python: ${BACKSUB_PYTHON}")
else()
  message(WARNING "backsub: no Python interpreter that imports sympy and jinja2 was found "
                  "(tried /usr/bin/python3, python3, python). Install python3-sympy and python3-jinja2 "
                  "(Debian: apt-get install python3-sympy python3-jinja2) or pass -DBACKSUB_PYTHON=... "
                  "The committed generated/ code still builds; the regenerate target and the "
                  "generator tests are disabled.")
endif()
