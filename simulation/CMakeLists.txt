# simulation/: the scenario file, scenario lists, the closed-loop plant and its runner.
add_library(ecpd_simulation scenario.cpp scenario_list.cpp closed_loop.cpp trace.cpp)
target_link_libraries(ecpd_simulation
  PUBLIC ecpd_common ecpd_model ecpd_controller ecpd_integrators Eigen3::Eigen yaml-cpp
  PRIVATE fmt::fmt)
ecpd_hot_path(closed_loop.cpp)
