# ctest's package test (tests/CMakeLists.txt): `cmake --install` the build into a fresh prefix,
# then configure and build tests/package (a consumer) against it with find_package(ecpd CONFIG)
# in Release (-DNDEBUG), run it and compare with `ecpd simulate` on the same scenario; import
# the installed Python module; and check that the Simbody header is refused under NDEBUG.
# Arguments: -DBUILD= -DSOURCE= (tests/package) -DWORK= -DECPD= -DSCENARIO= -DECPD_SOURCE_DIR=
#            -DPYTHON= -DPYTHON_DIR= (empty: no Python module)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(f lib/cmake/ecpd/ecpdConfig.cmake lib/libecpd_integrators.a include/ecpd/model/robot_model.h bin/ecpd)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
if(EXISTS ${prefix}/include/ecpd/model/simbody_system.h)
  message(FATAL_ERROR "the Simbody system header is installed")
endif()

run(${CMAKE_COMMAND} -S ${SOURCE} -B ${WORK}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix} -DECPD_SOURCE_DIR=${ECPD_SOURCE_DIR})
run(${CMAKE_COMMAND} --build ${WORK}/build -j2)
run(${WORK}/build/consumer ${SCENARIO})
set(consumer "${out}")
message(STATUS "consumer:\n${consumer}")
if(NOT consumer MATCHES "dof 7\n" OR NOT consumer MATCHES "failure ''")
  message(FATAL_ERROR "unexpected consumer output")
endif()
file(READ ${WORK}/build/CMakeFiles/consumer.dir/flags.make flags)
if(NOT flags MATCHES "-DNDEBUG")
  message(FATAL_ERROR "the consumer was not built with -DNDEBUG: ${flags}")
endif()

run(${ECPD} simulate ${SCENARIO} --out ${WORK}/cli)
file(READ ${WORK}/cli/summary.json summary)
# The number as written (string(JSON) would re-print it with 17 digits, not round-trip shortest).
string(REGEX MATCH "\"peak_energy_J\": *([^,}]*)" _ "${summary}")
set(peak "${CMAKE_MATCH_1}")
string(REGEX MATCH "peak_energy_J ([^\n]*)" _ "${consumer}")
if(NOT CMAKE_MATCH_1 STREQUAL peak)
  message(FATAL_ERROR "consumer peak_energy_J ${CMAKE_MATCH_1}, ecpd simulate ${peak}")
endif()

if(PYTHON)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON} -c
      # (no semicolons: they would split the CMake argument)
      "import ecpd, sys\nassert ecpd.__file__.startswith(sys.argv[1]), ecpd.__file__\nprint(ecpd.Model().dof)" ${prefix})
  if(NOT out STREQUAL "7\n")
    message(FATAL_ERROR "installed Python module: ${out}")
  endif()
endif()

# The negative twin: under the consumer's -DNDEBUG the Simbody header stops the build.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build --target guard_check
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(rc EQUAL 0 OR NOT "${out}${err}" MATCHES "must not be compiled with NDEBUG")
  message(FATAL_ERROR "model/simbody_system.h compiled under NDEBUG (${rc}):\n${out}\n${err}")
endif()
file(REMOVE_RECURSE ${WORK})
message(STATUS "package test passed")
