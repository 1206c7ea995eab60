# A project outside ecpd that uses its installed CMake package (tests/CMakeLists.txt builds it
# against an install into a temporary prefix). Built as Release, so with -DNDEBUG.
cmake_minimum_required(VERSION 3.18)
project(ecpd_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ecpd 0.1 REQUIRED CONFIG)

add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE ecpd::ecpd nlohmann_json::nlohmann_json)

# Every installed header in one translation unit, under the consumer's Release flags.
get_target_property(ECPD_HEADERS ecpd::common INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE headers RELATIVE ${ECPD_HEADERS} ${ECPD_HEADERS}/*.h)
set(text "")
foreach(h ${headers})
  string(APPEND text "#include \"${h}\"\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/all_headers.cpp "${text}int allHeadersIncluded() { return 1; }\n")
add_library(all_headers STATIC ${CMAKE_BINARY_DIR}/all_headers.cpp)
target_link_libraries(all_headers PRIVATE ecpd::ecpd)

# The negative twin: the Simbody system header (not installed) under the same flags is refused
# at compile time by model/simbody_guard.h. Built only on request, expected to fail.
if(ECPD_SOURCE_DIR)
  file(WRITE ${CMAKE_BINARY_DIR}/guard_check.cpp "#include \"model/simbody_system.h\"\n")
  add_library(guard_check STATIC EXCLUDE_FROM_ALL ${CMAKE_BINARY_DIR}/guard_check.cpp)
  target_include_directories(guard_check PRIVATE ${ECPD_SOURCE_DIR})
  target_link_libraries(guard_check PRIVATE ecpd::ecpd)
endif()
