include(GoogleTest)

function(ecpd_test name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ecpd_verification ecpd_model GTest::gtest_main fmt::fmt
                                        nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    ECPD_BINARY="$<TARGET_FILE:ecpd>" ECPD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

ecpd_test(test_simbody_build)
ecpd_test(test_mass_properties)
ecpd_test(test_two_link_closed_form)
ecpd_test(test_random_chain_properties)
ecpd_test(test_talos_model)
ecpd_test(test_urdf_chain)
ecpd_test(test_forward_dynamics)
target_link_libraries(test_urdf_chain PRIVATE ${urdfdom_LIBRARIES})
target_include_directories(test_urdf_chain PRIVATE ${urdfdom_INCLUDE_DIRS})
ecpd_test(test_bad_input)
add_dependencies(test_bad_input ecpd)
