# python: the Python package (python/, docs/PYTHON.md) against this build's
# libtaxis.so and command, with Debian's python3 and NumPy, pytest,
# nbconvert (tools/deps.sh). Each file of python/tests is a test
# (python_scene, python_sim, ...); python_venv installs the package offline
# into a fresh virtual environment and runs the README's "From Python"
# lines there; python_install imports the package install_layout installed
# (cmake --install) with nothing else set; python_notebook executes
# examples/taxis.ipynb with jupyter nbconvert. Not in a sanitized build
# (python3 itself is not built with ASan).
if(TARGET taxis AND NOT TAXIS_SANITIZE)
  # Debian's interpreter first: its NumPy is the one tools/deps.sh installs
  find_program(TAXIS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(TAXIS_PYTHON NAMES python3)
  find_program(TAXIS_JUPYTER NAMES jupyter PATHS /usr/bin NO_DEFAULT_PATH)
  find_program(TAXIS_JUPYTER NAMES jupyter)
  set(_py_env "TAXIS_LIBRARY=$<TARGET_FILE:taxis_shared>" "TAXIS_COMMAND=$<TARGET_FILE:taxis>"
    "PYTHONPATH=${CMAKE_SOURCE_DIR}/python" "PYTHONDONTWRITEBYTECODE=1")
  file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/tests/test_*.py)
  foreach(f ${_py_tests})
    get_filename_component(n ${f} NAME_WE)
    string(REGEX REPLACE "^test_" "python_" n ${n})
    add_test(NAME ${n} COMMAND ${TAXIS_PYTHON} -m pytest -q -p no:cacheprovider
      --basetemp=${CMAKE_BINARY_DIR}/pytest-${n} ${f})
    set_tests_properties(${n} PROPERTIES LABELS python TIMEOUT 1200 ENVIRONMENT "${_py_env}")
  endforeach()
  set(_pyt ${CMAKE_CURRENT_LIST_DIR}/python_test.sh)
  add_test(NAME python_venv COMMAND bash ${_pyt} venv ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${TAXIS_PYTHON})
  set_tests_properties(python_venv PROPERTIES LABELS python TIMEOUT 600
    ENVIRONMENT "TAXIS_LIBRARY=$<TARGET_FILE:taxis_shared>;TAXIS_COMMAND=$<TARGET_FILE:taxis>")
  add_test(NAME python_install COMMAND bash ${_pyt} install ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}
    ${TAXIS_PYTHON} ${TAXIS_PYTHON_DIR})
  set_tests_properties(python_install PROPERTIES LABELS "python;install" TIMEOUT 300
    FIXTURES_REQUIRED taxis_installed)
  add_test(NAME python_notebook COMMAND bash ${_pyt} notebook ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}
    ${TAXIS_JUPYTER})
  set_tests_properties(python_notebook PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT "${_py_env}")
endif()
