add_library(ecpd_model
  mass_properties.cpp
  urdf_chain.cpp
  spatial.cpp
  kinematic_tree.cpp
  model_cache.cpp
  robot_model.cpp
  armature.cpp
  body_regions.cpp)
target_include_directories(ecpd_model PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ecpd_model
  PUBLIC ecpd_common Eigen3::Eigen SimTKsimbody SimTKmath SimTKcommon
  PRIVATE ${urdfdom_LIBRARIES} fmt::fmt)
target_include_directories(ecpd_model PRIVATE ${urdfdom_INCLUDE_DIRS})
# TinyXML (the XML parser urdfdom itself is built on) for the SRDF's <rotor_params>.
find_path(ECPD_TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(ECPD_TINYXML_LIBRARY tinyxml REQUIRED)
target_include_directories(ecpd_model PRIVATE ${ECPD_TINYXML_INCLUDE_DIR})
target_link_libraries(ecpd_model PRIVATE ${ECPD_TINYXML_LIBRARY})
ecpd_hot_path(kinematic_tree.cpp spatial.cpp)
