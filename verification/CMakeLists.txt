find_package(yaml-cpp REQUIRED)
add_library(ecpd_verification dynamics_properties.cpp properties.cpp campaign.cpp findings.cpp)
target_link_libraries(ecpd_verification
  PUBLIC ecpd_simulation ecpd_model ecpd_controller ecpd_integrators Eigen3::Eigen
  PUBLIC yaml-cpp PRIVATE fmt::fmt)
