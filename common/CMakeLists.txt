# common/: what every stage shares: the two kinds of error, where the bundled data is, the YAML
# reader with file-and-field messages, parallelFor.
find_package(yaml-cpp REQUIRED)
add_library(ecpd_common paths.cpp progress.cpp input_file.cpp yaml_reader.cpp names.cpp cleanup.cpp)
target_include_directories(ecpd_common PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(ecpd_common PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt)
