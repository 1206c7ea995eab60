add_library(ecpd_controller adaptive_pd_law.cpp controller.cpp)
target_include_directories(ecpd_controller PUBLIC ${CMAKE_SOURCE_DIR})
# The controller sees joint vectors and model/dynamics.h only: no Simbody here.
target_link_libraries(ecpd_controller PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
ecpd_hot_path(adaptive_pd_law.cpp controller.cpp)
