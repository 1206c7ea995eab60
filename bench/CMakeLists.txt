add_executable(model_bench model_bench.cpp)
target_link_libraries(model_bench PRIVATE ecpd_model benchmark::benchmark)

add_executable(closed_loop_bench closed_loop_bench.cpp)
target_link_libraries(closed_loop_bench PRIVATE ecpd_verification ecpd_controller ecpd_model benchmark::benchmark)

add_executable(tuning_bench tuning_bench.cpp)
target_link_libraries(tuning_bench PRIVATE ecpd_scenario_tuning ecpd_verification ecpd_model benchmark::benchmark fmt::fmt)

add_executable(falsify_bench falsify_bench.cpp)
target_link_libraries(falsify_bench PRIVATE ecpd_falsification benchmark::benchmark)

# The MuJoCo peer (issue 11): a benchmark dependency only, never the product's. Built when
# Debian's libmujoco-dev (MuJoCo 2.2) is installed.
find_path(ECPD_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(ECPD_MUJOCO_LIBRARY mujoco)
if(ECPD_MUJOCO_INCLUDE_DIR AND ECPD_MUJOCO_LIBRARY)
  add_executable(mujoco_bench mujoco_bench.cpp)
  target_include_directories(mujoco_bench PRIVATE ${ECPD_MUJOCO_INCLUDE_DIR} ${ECPD_TINYXML_INCLUDE_DIR})
  target_link_libraries(mujoco_bench PRIVATE ecpd_simulation ecpd_controller ecpd_model benchmark::benchmark fmt::fmt
                        ${ECPD_MUJOCO_LIBRARY} ${ECPD_TINYXML_LIBRARY})
else()
  message(STATUS "MuJoCo not found (Debian: libmujoco-dev): bench/mujoco_bench is not built")
endif()
