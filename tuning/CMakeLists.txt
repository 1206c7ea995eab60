# Generic Ipopt black-box tuner: depends on Ipopt only, nothing else in the project, so the
# scenario wiring can be layered on top of it without the core knowing about robots.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(ecpd_tuning black_box_tuner.cpp)
target_include_directories(ecpd_tuning PUBLIC ${CMAKE_SOURCE_DIR})
# Ipopt's headers trip -Wunused-parameter under -Werror. They are included only by
# black_box_tuner.cpp (the public header keeps them out), so mark them SYSTEM there.
target_include_directories(ecpd_tuning SYSTEM PRIVATE ${IPOPT_INCLUDE_DIRS})
find_package(Threads REQUIRED)
target_link_libraries(ecpd_tuning PRIVATE PkgConfig::IPOPT PUBLIC Threads::Threads)
