# SUNDIALS 6.4 must stay invisible to the rest of the process (ARCHITECTURE.md, pitfall 2):
# libSimTKmath exports an older SUNDIALS's N_V*/Dense* functions under the same names.
# Measured here: with the 6.4 archives linked after libSimTKmath.so (the order CMake gives
# any executable that links ecpd_model first), ld binds N_VNew_Serial to Simbody's copy and
# N_VClone to 6.4's, and CVODE segfaults; exported from the executable, 6.4's symbols would
# instead interpose on Simbody's and break CPodes. -Wl,--exclude-libs,ALL fixes the second
# but not the first, which depends on link order.
#
# So the SUNDIALS wrappers are pre-linked (ld -r) with the SUNDIALS static archives into one
# object in which every symbol the archives define is local: its references to SUNDIALS are
# resolved inside it, before any executable's link line, and nothing of SUNDIALS is exported.
# That object goes into the static library like any other; nothing is left for consumers.
set(ECPD_SUNDIALS_ARCHIVES)
foreach(part cvode arkode nvecserial sunmatrixdense sunlinsoldense sunnonlinsolnewton
             sunnonlinsolfixedpoint generic)
  find_library(ECPD_SUNDIALS_${part}_ARCHIVE NAMES libsundials_${part}.a REQUIRED)
  list(APPEND ECPD_SUNDIALS_ARCHIVES ${ECPD_SUNDIALS_${part}_ARCHIVE})
endforeach()

# The only code that includes SUNDIALS headers.
add_library(ecpd_integrators_sundials OBJECT
  sundials_support.cpp
  cvode_integrator.cpp
  arkode_integrator.cpp)
target_include_directories(ecpd_integrators_sundials PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(ecpd_integrators_sundials PRIVATE Eigen3::Eigen)  # second_order_newton.h

set(ECPD_SUNDIALS_PRELINKED ${CMAKE_CURRENT_BINARY_DIR}/sundials_private.o)
add_custom_command(
  OUTPUT ${ECPD_SUNDIALS_PRELINKED}
  COMMAND ${CMAKE_COMMAND}
          -DLD=${CMAKE_LINKER} -DNM=${CMAKE_NM} -DOBJCOPY=${CMAKE_OBJCOPY}
          -DOUTPUT=${ECPD_SUNDIALS_PRELINKED}
          "-DOBJECTS=$<TARGET_OBJECTS:ecpd_integrators_sundials>"
          "-DARCHIVES=${ECPD_SUNDIALS_ARCHIVES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/prelink_sundials.cmake
  DEPENDS ecpd_integrators_sundials $<TARGET_OBJECTS:ecpd_integrators_sundials>
          ${ECPD_SUNDIALS_ARCHIVES} ${CMAKE_CURRENT_SOURCE_DIR}/prelink_sundials.cmake
  COMMENT "Pre-linking the SUNDIALS wrappers with SUNDIALS 6.4, its symbols made local"
  VERBATIM)

add_library(ecpd_integrators STATIC
  integrator.cpp
  rk4_integrator.cpp
  second_order_newton.cpp
  simbody_integrator.cpp
  ${ECPD_SUNDIALS_PRELINKED})
target_include_directories(ecpd_integrators PUBLIC ${CMAKE_SOURCE_DIR})
# Simbody's own integrators drive the model's Simbody system.
target_link_libraries(ecpd_integrators PUBLIC ecpd_model PRIVATE fmt::fmt)
