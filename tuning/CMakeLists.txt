# tuning/: the generic Ipopt black-box tuner (black_box_tuner: Ipopt only, nothing of the
# project), and on top of it the tuning problem on closed-loop scenarios (verification's runs).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
find_package(Threads REQUIRED)

add_library(ecpd_tuning black_box_tuner.cpp)
target_include_directories(ecpd_tuning PUBLIC ${CMAKE_SOURCE_DIR})
# Ipopt's headers trip -Wunused-parameter under -Werror. They are included only by
# black_box_tuner.cpp (the public header keeps them out), so mark them SYSTEM there.
target_include_directories(ecpd_tuning SYSTEM PRIVATE ${IPOPT_INCLUDE_DIRS})
target_link_libraries(ecpd_tuning PRIVATE PkgConfig::IPOPT PUBLIC Threads::Threads)

add_library(ecpd_scenario_tuning tuning_spec.cpp feasibility.cpp scenario_problem.cpp tune_run.cpp)
target_link_libraries(ecpd_scenario_tuning PUBLIC ecpd_tuning ecpd_verification PRIVATE fmt::fmt yaml-cpp)
