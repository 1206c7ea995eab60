# python/: the Python package `ecpd` (CONTRACT.md, "Python"), built into build/python/ecpd so
# that `PYTHONPATH=build/python /usr/bin/python3 -c "import ecpd"` works, and installed by
# `cmake --install` into ${ECPD_PYTHON_INSTALL_DIR} under the prefix.
#
# Debian's numpy and pybind11 belong to /usr/bin/python3, and another python3 may come first on
# PATH (pyenv): the module is built for /usr/bin/python3 unless Python3_EXECUTABLE says otherwise.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the ecpd module is built for")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)  # after Python3: pybind11 then uses its targets

set(ECPD_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
set(ECPD_PYTHON_INSTALL_DIR "lib/python3/dist-packages"
    CACHE STRING "Where `cmake --install` puts the ecpd package, relative to the prefix")

# NO_EXTRAS: no LTO or stripping (the libraries are not LTO objects); visibility stays hidden.
pybind11_add_module(ecpd_python NO_EXTRAS module.cpp)
target_link_libraries(ecpd_python PRIVATE ecpd_falsification ecpd_reports ecpd_scenario_tuning ecpd_verification ecpd_simulation
                                          ecpd_model fmt::fmt)
set_target_properties(ecpd_python PROPERTIES
  OUTPUT_NAME _ecpd
  LIBRARY_OUTPUT_DIRECTORY ${ECPD_PYTHON_DIR}/ecpd)

# The pure-Python half, copied beside the extension whenever it changes.
set(ECPD_PYTHON_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/ecpd/__init__.py)
add_custom_command(OUTPUT ${ECPD_PYTHON_DIR}/ecpd/__init__.py
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${ECPD_PYTHON_SOURCES} ${ECPD_PYTHON_DIR}/ecpd/
  DEPENDS ${ECPD_PYTHON_SOURCES}
  COMMENT "Copying the ecpd Python package to ${ECPD_PYTHON_DIR}/ecpd"
  VERBATIM)
add_custom_target(ecpd_python_files ALL DEPENDS ${ECPD_PYTHON_DIR}/ecpd/__init__.py)
add_dependencies(ecpd_python ecpd_python_files)

install(TARGETS ecpd_python LIBRARY DESTINATION ${ECPD_PYTHON_INSTALL_DIR}/ecpd COMPONENT python)
install(FILES ${ECPD_PYTHON_SOURCES} DESTINATION ${ECPD_PYTHON_INSTALL_DIR}/ecpd COMPONENT python)

# Tests (pytest, python3-pytest): each file one ctest test, run with the built package first
# on the path and the command line they compare with.
set(ECPD_PYTEST_ENVIRONMENT
  "PYTHONPATH=${ECPD_PYTHON_DIR}"
  "ECPD_BINARY=$<TARGET_FILE:ecpd>"
  "ECPD_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  "MPLBACKEND=Agg"
  "PYTHONDONTWRITEBYTECODE=1")  # nothing written into the source tree
if(ECPD_BUILD_TESTS)
foreach(name bindings simulate verify_tune falsify threads example)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_BINARY_DIR}/tests/pytest-${name}  # one per test: they run in parallel
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${ECPD_PYTEST_ENVIRONMENT}" LABELS end-to-end)
endforeach()
endif()
