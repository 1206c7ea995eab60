# falsification/: `ecpd falsify` — the class of pushes, its sampling (Sobol / LHS, Boost), the
# Clopper–Pearson bound (Boost.Math), the search (NLopt), the run database (SQLite), Open MPI
# when found, and the report (reports/).
find_package(NLopt REQUIRED)          # libnlopt-cxx-dev
find_package(SQLite3 REQUIRED)        # libsqlite3-dev
find_package(Boost 1.74 REQUIRED)     # libboost-math-dev (header-only: math, random's Sobol)
set(MPI_CXX_SKIP_MPICXX ON)       # the C API only (Open MPI's C++ bindings are deprecated)
find_package(MPI COMPONENTS CXX QUIET)  # libopenmpi-dev: mpirun -n N build/ecpd falsify ...
add_library(ecpd_falsification falsify_spec.cpp design.cpp run_store.cpp distributed.cpp falsify.cpp
            falsify_output.cpp)
target_link_libraries(ecpd_falsification
  PUBLIC ecpd_simulation ecpd_reports yaml-cpp SQLite::SQLite3 nlohmann_json::nlohmann_json
  PRIVATE NLopt::nlopt Boost::headers fmt::fmt)
if(MPI_CXX_FOUND)
  target_link_libraries(ecpd_falsification PRIVATE MPI::MPI_CXX)
  target_compile_definitions(ecpd_falsification PRIVATE ECPD_HAVE_MPI)
  message(STATUS "ecpd falsify: Open MPI found (mpirun -n N build/ecpd falsify ...)")
else()
  message(STATUS "ecpd falsify: no MPI found; falsify runs on the threads of one machine")
endif()
set(ECPD_HAVE_MPI ${MPI_CXX_FOUND} PARENT_SCOPE)
