// Uses the installed ecpd: the bundled arm's mass matrix, then a short scenario integrated by
// CVODE (SUNDIALS inside libecpd_integrators.a) and Simbody in one process. Prints what the
// test compares with the command line: dof, M(q0)'s diagonal, the run's peak energy.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "common/errors.h"
#include "common/paths.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"
#include "simulation/closed_loop.h"
#include "simulation/scenario.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer SCENARIO.yaml\n");
    return 2;
  }
  try {
    const auto arm = ecpd::model::loadRobotModel(ecpd::bundledFile(ecpd::kBundledUrdf), {});
    ecpd::model::RobotWorkspace workspace(*arm);
    const Eigen::MatrixXd M = workspace.massMatrix(Eigen::VectorXd::Zero(arm->dof()));
    std::printf("dof %d\nM_diag", arm->dof());
    for (int i = 0; i < M.rows(); ++i) std::printf(" %.10g", M(i, i));
    const auto scenario = ecpd::simulation::loadScenario(argv[1]);
    const auto run = ecpd::simulation::runScenario(scenario);
    // As summary.json writes it (nlohmann's shortest round-trip form), to compare as text.
    std::printf("\npeak_energy_J %s\nfailure '%s'\n",
                nlohmann::json(run.summary.peak_energy_J).dump().c_str(),
                run.summary.failure.c_str());
    return run.summary.failure.empty() ? 0 : 3;
  } catch (const ecpd::InputError& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  }
}
