# `cmake --install build --prefix P`: the libraries (lib/), their headers (include/ecpd/, used
# as in the source tree: "model/robot_model.h"), the program (bin/ecpd) and the CMake package
# (lib/cmake/ecpd: ecpdConfig.cmake, ecpd::ecpd). Included last by the top-level CMakeLists.txt.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ECPD_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/ecpd)
set(ECPD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ecpd)

# Every library, by its exported name (ecpd::<name>). A new library is added here.
set(ECPD_PACKAGE_LIBRARIES
  ecpd_common:common ecpd_model:model ecpd_controller:controller ecpd_integrators:integrators
  ecpd_simulation:simulation ecpd_verification:verification ecpd_tuning:tuning
  ecpd_scenario_tuning:scenario_tuning ecpd_reports:reports)

add_library(ecpd_package INTERFACE)
set_target_properties(ecpd_package PROPERTIES EXPORT_NAME ecpd)
set(targets ecpd_package)
foreach(entry ${ECPD_PACKAGE_LIBRARIES})
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 target)
  list(GET entry 1 name)
  # The libraries give the source tree (and build/generated) as their include folders: in the
  # build tree only; installed, the headers' folder.
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT dirs)
    set(dirs)  # none of its own (it has its dependencies')
  endif()
  set(interface_dirs)
  foreach(dir ${dirs})
    list(APPEND interface_dirs "$<BUILD_INTERFACE:${dir}>")
  endforeach()
  list(APPEND interface_dirs "$<INSTALL_INTERFACE:${ECPD_INSTALL_INCLUDEDIR}>")
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${interface_dirs}" EXPORT_NAME ${name})
  target_link_libraries(ecpd_package INTERFACE ${target})
  list(APPEND targets ${target})
endforeach()

install(TARGETS ${targets} EXPORT ecpdTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ecpd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The headers of the libraries. model/simbody_system.h and model/simbody_guard.h include
# Simbody, whose headers must not see NDEBUG (ARCHITECTURE.md, pitfall 1): they stay private to
# the library, so a consumer's Release flags cannot break it.
foreach(folder common model controller integrators simulation verification tuning reports)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${folder} DESTINATION ${ECPD_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.h"
          PATTERN "simbody_system.h" EXCLUDE PATTERN "simbody_guard.h" EXCLUDE PATTERN "talos" EXCLUDE)
endforeach()
install(FILES ${CMAKE_BINARY_DIR}/generated/ecpd/version.h DESTINATION ${ECPD_INSTALL_INCLUDEDIR}/ecpd)

install(EXPORT ecpdTargets NAMESPACE ecpd:: DESTINATION ${ECPD_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/ecpdConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/ecpdConfig.cmake
                              INSTALL_DESTINATION ${ECPD_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/ecpdConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/ecpdConfig.cmake ${CMAKE_BINARY_DIR}/cmake/ecpdConfigVersion.cmake
        DESTINATION ${ECPD_INSTALL_CMAKEDIR})

# The package's test: a consumer configured and built against an install into a temporary
# prefix (tests/package/run.cmake).
set(ECPD_PACKAGE_TEST_PYTHON)
if(ECPD_PYTHON)
  set(ECPD_PACKAGE_TEST_PYTHON -DPYTHON=${Python3_EXECUTABLE} -DPYTHON_DIR=${ECPD_PYTHON_INSTALL_DIR})
endif()
add_test(NAME package.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_SOURCE_DIR}/tests/package
                 -DWORK=${CMAKE_BINARY_DIR}/tests/package_test -DECPD=$<TARGET_FILE:ecpd>
                 -DSCENARIO=${CMAKE_SOURCE_DIR}/tests/package/short.yaml -DECPD_SOURCE_DIR=${CMAKE_SOURCE_DIR}
                 ${ECPD_PACKAGE_TEST_PYTHON} -P ${CMAKE_SOURCE_DIR}/tests/package/run.cmake)
