#pragma once
// The small dynamics interface the controller sees: joint vectors in, joint quantities out.
// It knows nothing of Simbody, so the same law can run on a simulated plant or on a robot.
// A Dynamics is one thread's evaluator (model::RobotWorkspace, or a robot's own): its queries
// may write scratch space, so they are not const.
// Equation of motion (thesis eq. 2.5): M(q) q̈ + C(q, q̇) q̇ + G(q) = τ.
#include <Eigen/Core>

namespace ecpd::model {

class Dynamics {
 public:
  virtual ~Dynamics() = default;
  virtual int dof() const = 0;
  // M(q), n×n, kg·m² (or kg for prismatic joints).
  virtual Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q) = 0;
  // G(q): the joint torques that hold the arm still against gravity (N·m); τ = G(q) is
  // exact gravity compensation.
  virtual Eigen::VectorXd gravity(const Eigen::VectorXd& q) = 0;
  // T = ½ q̇ᵀ M(q) q̇, joules.
  virtual double kineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) = 0;
  // Both at once, as the controller needs them every tick; a model may share the work.
  virtual void gravityAndKineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                       Eigen::VectorXd& G, double& T) {
    G = gravity(q);
    T = kineticEnergy(q, qd);
  }
};

}  // namespace ecpd::model
