add_executable(model_bench model_bench.cpp)
target_link_libraries(model_bench PRIVATE ecpd_model benchmark::benchmark)

add_executable(closed_loop_bench closed_loop_bench.cpp)
target_link_libraries(closed_loop_bench PRIVATE ecpd_verification ecpd_controller ecpd_model benchmark::benchmark)

add_executable(tuning_bench tuning_bench.cpp)
target_link_libraries(tuning_bench PRIVATE ecpd_scenario_tuning ecpd_verification ecpd_model benchmark::benchmark fmt::fmt)

add_executable(falsify_bench falsify_bench.cpp)
target_link_libraries(falsify_bench PRIVATE ecpd_falsification benchmark::benchmark)
