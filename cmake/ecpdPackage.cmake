# `cmake --install build --prefix P`: the libraries (lib/), their headers (include/ecpd/, used
# as in the source tree: "model/robot_model.h"), the program (bin/ecpd) and the CMake package
# (lib/cmake/ecpd: ecpdConfig.cmake, ecpd::ecpd). Included last by the top-level CMakeLists.txt.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(ECPD_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/ecpd)
set(ECPD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ecpd)

# Every library of the stages (the folders added by the top-level CMakeLists.txt, not apps/,
# tests/, bench/ or python/), exported as ecpd::<name without ecpd_>; a new stage's library
# is picked up without an edit here.
function(ecpd_stage_libraries out)
  set(found)
  get_property(folders DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTY SUBDIRECTORIES)
  foreach(folder ${folders})
    get_filename_component(name ${folder} NAME)
    if(name MATCHES "^(apps|tests|bench|python)$")
      continue()
    endif()
    get_property(targets DIRECTORY ${folder} PROPERTY BUILDSYSTEM_TARGETS)
    foreach(target ${targets})
      get_target_property(type ${target} TYPE)
      if(type MATCHES "^(STATIC|SHARED)_LIBRARY$" AND target MATCHES "^ecpd_")
        list(APPEND found ${target})
      endif()
    endforeach()
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()
ecpd_stage_libraries(ECPD_PACKAGE_LIBRARIES)

add_library(ecpd_package INTERFACE)
set_target_properties(ecpd_package PROPERTIES EXPORT_NAME ecpd)
set(targets ecpd_package)
set(ECPD_HEADER_FOLDERS)
foreach(target ${ECPD_PACKAGE_LIBRARIES})
  string(REGEX REPLACE "^ecpd_" "" name ${target})
  get_target_property(folder ${target} SOURCE_DIR)
  list(APPEND ECPD_HEADER_FOLDERS ${folder})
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

# The headers of the libraries' folders. model/simbody_system.h and model/simbody_guard.h include
# Simbody, whose headers must not see NDEBUG (ARCHITECTURE.md, pitfall 1): they stay private to
# the library, so a consumer's Release flags cannot break it.
list(REMOVE_DUPLICATES ECPD_HEADER_FOLDERS)
foreach(folder ${ECPD_HEADER_FOLDERS})
  install(DIRECTORY ${folder} DESTINATION ${ECPD_INSTALL_INCLUDEDIR}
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
if(ECPD_BUILD_TESTS)
add_test(NAME package.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_SOURCE_DIR}/tests/package
                 -DWORK=${CMAKE_BINARY_DIR}/tests/package_test -DECPD=$<TARGET_FILE:ecpd>
                 -DSCENARIO=${CMAKE_SOURCE_DIR}/tests/package/short.yaml -DECPD_SOURCE_DIR=${CMAKE_SOURCE_DIR}
                 ${ECPD_PACKAGE_TEST_PYTHON} -P ${CMAKE_SOURCE_DIR}/tests/package/run.cmake)
set_tests_properties(package.consumer PROPERTIES LABELS end-to-end)
endif()
