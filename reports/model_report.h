#pragma once
// `ecpd model`: the chain and its dynamics at one state, as text for a person and as JSON
// (CONTRACT.md: joints, M, G, coriolis, C) for scripts.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "model/body_regions.h"
#include "model/robot_model.h"

namespace ecpd::reports {

nlohmann::json modelReportJson(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd);
std::string modelReportText(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd);

// `ecpd model --contact`: the effective mass m_R = 1/(uᵀ J M⁻¹ Jᵀ u) at a point of a link along
// a world direction u (M with the armature), and per body region of the table the permissible
// speed F/√(μ k), μ = (1/m_R + 1/m_H)⁻¹, with F for transient contact (2 × quasi-static) where
// the table allows it, else the quasi-static force. JSON: {"effective_mass_kg": m,
// "permissible_speed_m_s": {region: v}, ...}.
nlohmann::json contactReportJson(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
                                 const std::string& link, const Eigen::Vector3d& point,
                                 const Eigen::Vector3d& direction, const model::BodyModel& table);
std::string contactReportText(model::RobotWorkspace& robot, const Eigen::VectorXd& q,
                              const std::string& link, const Eigen::Vector3d& point,
                              const Eigen::Vector3d& direction, const model::BodyModel& table);

}  // namespace ecpd::reports
