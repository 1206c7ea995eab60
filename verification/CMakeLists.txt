add_library(ecpd_verification dynamics_properties.cpp)
target_link_libraries(ecpd_verification PUBLIC ecpd_model Eigen3::Eigen)
