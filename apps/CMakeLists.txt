add_library(ecpd_cli_values cli_values.cpp)
target_link_libraries(ecpd_cli_values PUBLIC ecpd_model PRIVATE fmt::fmt)

add_executable(ecpd ecpd.cpp)
target_link_libraries(ecpd PRIVATE ecpd_falsification ecpd_cli_values ecpd_reports ecpd_scenario_tuning ecpd_verification ecpd_model CLI11::CLI11 fmt::fmt)
# The program sits at build/ecpd (CONTRACT.md).
set_target_properties(ecpd PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
