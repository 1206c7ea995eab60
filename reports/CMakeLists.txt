add_library(ecpd_reports model_report.cpp atomic_file.cpp simulation_output.cpp verification_output.cpp
            verification_report.cpp numeric_csv.cpp plots.cpp tuning_output.cpp browser.cpp)
find_package(OpenSSL REQUIRED)  # SHA-256 of the inputs, for provenance
target_link_libraries(ecpd_reports PUBLIC ecpd_verification ecpd_scenario_tuning ecpd_model nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt yaml-cpp OpenSSL::Crypto)
