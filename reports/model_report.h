#pragma once
// `ecpd model`: the chain and its dynamics at one state, as text for a person and as JSON
// (CONTRACT.md: joints, M, G, coriolis, C) for scripts.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "model/robot_model.h"

namespace ecpd::reports {

nlohmann::json modelReportJson(const model::RobotModel& robot, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd);
std::string modelReportText(const model::RobotModel& robot, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd);

}  // namespace ecpd::reports
