#include "model/robot_model.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "model/simbody_system.h"
#include "model/spatial.h"
#include "model/urdf_chain.h"

namespace ecpd::model {
namespace {

SimTK::Transform toSimTK(const Eigen::Isometry3d& X) {
  SimTK::Mat33 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = X.linear()(r, c);
  const auto& p = X.translation();
  return SimTK::Transform(SimTK::Rotation(R, true), SimTK::Vec3(p.x(), p.y(), p.z()));
}

SimTK::Vec3 toVec3(const Eigen::Vector3d& v) { return SimTK::Vec3(v.x(), v.y(), v.z()); }

Eigen::Vector3d toEigen3(const SimTK::Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

SimTK::MassProperties toSimTK(const MassProperties& mp) {
  const Eigen::Matrix3d I = mp.inertiaAboutOrigin();
  // Simbody wants the inertia about the body origin, in the body frame.
  const SimTK::Inertia inertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  return SimTK::MassProperties(mp.mass, toVec3(mp.com), inertia);
}

// Gravity and RobotWorkspace::Simbody::applied_forces as a Simbody force element, for
// Simbody's own integrators (which realize the whole system).
class AppliedForceElement : public SimTK::Force::Custom::Implementation {
 public:
  explicit AppliedForceElement(const RobotWorkspace::Simbody& impl) : impl_(impl) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobility_forces) const override {
    SimTK::Vector_<SimTK::SpatialVec> gravity;
    impl_.gravityForces(s, gravity);
    body_forces += gravity;
    if (!impl_.applied_forces) return;
    const int n = static_cast<int>(impl_.bodies.size());
    Eigen::VectorXd q(n), qd(n), tau = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      q[i] = s.getQ()[i];
      qd[i] = s.getU()[i];
    }
    std::vector<PointForce> forces;
    impl_.applied_forces(s.getTime(), q, qd, tau, forces);
    for (int i = 0; i < n; ++i) mobility_forces[i] += tau[i];
    for (const PointForce& f : forces) {
      if (f.body < 0) continue;
      const SimTK::MobilizedBody& b = impl_.bodies[f.body];
      const SimTK::Vec3 r_G = b.getBodyRotation(s) * toVec3(f.point_in_body);
      const SimTK::Vec3 F = toVec3(f.force_world);
      body_forces[b.getMobilizedBodyIndex()] += SimTK::SpatialVec(r_G % F, F);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  const RobotWorkspace::Simbody& impl_;
};

}  // namespace

SimTK::Vector toSimTK(const Eigen::VectorXd& v) {
  SimTK::Vector out(static_cast<int>(v.size()));
  for (int i = 0; i < v.size(); ++i) out[i] = v[i];
  return out;
}

Eigen::VectorXd toEigen(const SimTK::Vector& v) {
  Eigen::VectorXd out(v.size());
  for (int i = 0; i < v.size(); ++i) out[i] = v[i];
  return out;
}

RobotWorkspace::Simbody::Simbody(const Chain& chain_)
    : chain(chain_), matter(system), forces(system), gravity(toVec3(chain_.gravity)) {
  for (const ChainJoint& joint : chain.joints) {
    const int k = static_cast<int>(bodies.size());
    const ChainBody& body = chain.bodies[k];
    SimTK::MobilizedBody& parent =
        joint.parent_body < 0 ? matter.updGround() : bodies[joint.parent_body];
    // Simbody's Pin turns about the mobilizer frames' z axis and its Slider slides along x:
    // align that axis with the URDF joint axis in both the inboard frame F (on the parent)
    // and the outboard frame M (on this body), so that q = 0 is the URDF's zero pose.
    const SimTK::Rotation R_joint_M =
        joint.type == JointType::Prismatic
            ? SimTK::Rotation(SimTK::UnitVec3(toVec3(joint.axis)), SimTK::XAxis)
            : SimTK::Rotation(SimTK::UnitVec3(toVec3(joint.axis)), SimTK::ZAxis);
    const SimTK::Transform X_BM(R_joint_M, SimTK::Vec3(0));
    const SimTK::Transform X_PF = toSimTK(joint.X_parentbody_joint) * X_BM;
    const SimTK::Body::Rigid rigid(toSimTK(body.mass));
    if (joint.type == JointType::Prismatic)
      bodies.push_back(SimTK::MobilizedBody::Slider(parent, X_PF, rigid, X_BM));
    else
      bodies.push_back(SimTK::MobilizedBody::Pin(parent, X_PF, rigid, X_BM));
    mass_.push_back(body.mass.mass);
    mass_times_com_.push_back(body.mass.mass * toVec3(body.mass.com));
  }
  SimTK::Force::Custom(forces, new AppliedForceElement(*this));
  system.setUseUniformBackground(true);
  state = system.realizeTopology();
  system.realize(state, SimTK::Stage::Instance);
}

SimTK::MobilizedBodyIndex RobotWorkspace::Simbody::bodyIndexOf(int chain_body) const {
  return chain_body < 0 ? SimTK::GroundIndex : bodies[chain_body].getMobilizedBodyIndex();
}

namespace {
// Writes v into a state vector only if it differs: updQ()/updU() invalidate every stage and
// cache that depends on them even when the values are the same, and the closed loop asks for
// the same q several times per right-hand side (controller, plant, event function).
void assignIfChanged(const Eigen::VectorXd& v, const SimTK::Vector& current,
                     SimTK::Vector& (SimTK::State::*upd)(), SimTK::State& state) {
  bool same = current.size() == v.size();
  for (int i = 0; same && i < v.size(); ++i) same = current[i] == v[i];
  if (same) return;
  SimTK::Vector& target = (state.*upd)();
  for (int i = 0; i < v.size(); ++i) target[i] = v[i];
}
}  // namespace

void RobotWorkspace::Simbody::setPosition(const Eigen::VectorXd& q, SimTK::Stage stage) {
  assignIfChanged(q, state.getQ(), &SimTK::State::updQ, state);
  system.realize(state, stage);
}

void RobotWorkspace::Simbody::setPositionAndVelocity(const Eigen::VectorXd& q,
                                                     const Eigen::VectorXd& qd,
                                                     SimTK::Stage stage) {
  assignIfChanged(q, state.getQ(), &SimTK::State::updQ, state);
  assignIfChanged(qd, state.getU(), &SimTK::State::updU, state);
  system.realize(state, stage);
}

void RobotWorkspace::Simbody::gravityForces(const SimTK::State& s,
                                            SimTK::Vector_<SimTK::SpatialVec>& forces_G) const {
  if (forces_G.size() != matter.getNumBodies()) forces_G.resize(matter.getNumBodies());
  forces_G[0] = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const SimTK::Rotation& R_GB = bodies[k].getBodyRotation(s);
    // m g at the centre of mass c: moment about the body origin is (R c) × m g.
    const SimTK::Vec3 moment = (R_GB * mass_times_com_[k]) % gravity;
    forces_G[bodies[k].getMobilizedBodyIndex()] = SimTK::SpatialVec(moment, mass_[k] * gravity);
  }
}

namespace {
bool anyArmature(const Chain& chain) {
  for (const ChainJoint& j : chain.joints)
    if (j.armature != 0.0) return true;
  return false;
}

// Simbody's messages run over several lines ("SimTK Exception thrown at FILE:LINE:", the
// reason, a request to file a bug): the reason.
std::string simbodyReason(const std::exception& e) {
  std::string why = e.what();
  if (why.rfind("SimTK Exception thrown at", 0) == 0) {
    const auto from = why.find('\n');
    why = from == std::string::npos ? why : why.substr(from + 1);
    why = why.substr(0, why.find('\n'));
    why.erase(0, why.find_first_not_of(' '));
  }
  return why;
}

Chain checkedArmature(Chain chain) {
  for (const ChainJoint& j : chain.joints)
    if (!(std::isfinite(j.armature) && j.armature >= 0.0))
      throw InputError(
          fmt::format("{}: joint '{}': armature {} kg·m², expected a finite number ≥ 0",
                      chain.source, j.name, j.armature));
  return chain;
}
}  // namespace

RobotModel::RobotModel(Chain chain)
    : chain_(checkedArmature(std::move(chain))), tree_(chain_), has_armature_(anyArmature(chain_)) {
  RobotWorkspace ws(*this);
  try {
    ws.simbody();
  } catch (const std::exception& e) {
    throw InputError(
        fmt::format("{}: Simbody cannot build the chain: {}", chain_.source, simbodyReason(e)));
  }
  // A massless or inertia-free end of the chain leaves M singular: refuse it now, naming
  // the joint, rather than fail later inside an integrator. Checked at the middle of the
  // joint range (0 where unlimited), where no alignment of axes is special.
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i) {
    const auto& lim = chain_.joints[i].limits;
    q[i] =
        std::isfinite(lim.lower) && std::isfinite(lim.upper) ? 0.5 * (lim.lower + lim.upper) : 0.0;
  }
  const Eigen::MatrixXd M = ws.massMatrix(q);
  for (int i = 0; i < dof(); ++i)
    if (!(M(i, i) > 1e-12 * M.diagonal().maxCoeff()))
      throw InputError(fmt::format(
          "{}: joint '{}' moves no mass or inertia (M[{}][{}] = {} at the middle of the joint "
          "ranges): the mass matrix is singular",
          chain_.source, chain_.joints[i].name, i, i, M(i, i)));
  if (Eigen::LLT<Eigen::MatrixXd>(M).info() != Eigen::Success)
    throw InputError(
        fmt::format("{}: the mass matrix is not positive definite at the middle "
                    "of the joint ranges",
                    chain_.source));
}

void RobotModel::checkJointVector(const Eigen::VectorXd& v, const char* what) const {
  if (v.size() != dof()) {
    std::string names;
    for (const auto& j : chain_.joints) names += (names.empty() ? "" : ", ") + j.name;
    throw InputError(fmt::format("{} has {} value(s), expected {} (one per joint: {})", what,
                                 v.size(), dof(), names));
  }
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(fmt::format("{}[{}] ({}) is {}, expected a finite number", what, i,
                                   chain_.joints[i].name, v[i]));
}

void RobotModel::checkState(const Eigen::VectorXd& v, const char* what) const {
  if (v.size() != dof()) checkJointVector(v, what);  // the length message
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw NumericalError(fmt::format("{}[{}] ({}) became {}", what, i, chain_.joints[i].name,
                                       std::isnan(v[i]) ? "nan"
                                       : v[i] > 0       ? "inf"
                                                        : "-inf"));
}

double RobotModel::armatureEnergy(const Eigen::VectorXd& qd) const {
  return has_armature_ ? 0.5 * qd.dot(armature().cwiseProduct(qd)) : 0.0;
}

namespace {
const LinkPlacement& placementOf(const Chain& chain, const std::string& link) {
  const auto it = chain.links.find(link);
  if (it == chain.links.end())
    throw InputError(
        fmt::format("unknown link '{}': not on the chain from '{}' to '{}' nor "
                    "rigidly attached to it",
                    link, chain.base, chain.tip));
  return it->second;
}
}  // namespace

PointForce RobotModel::pointOnBody(const std::string& link,
                                   const Eigen::Vector3d& point_in_link) const {
  const LinkPlacement& at = placementOf(chain_, link);
  PointForce f;
  f.body = at.body;
  f.point_in_body = at.X_body_link * point_in_link;
  return f;
}

// --- RobotWorkspace ----------------------------------------------------------------------

RobotWorkspace::RobotWorkspace(const RobotModel& model) : model_(model), tree_ws_(model.dof()) {}

RobotWorkspace::~RobotWorkspace() = default;

RobotWorkspace::Simbody& RobotWorkspace::simbody() {
  if (!simbody_) simbody_ = std::make_unique<Simbody>(model_.chain());
  return *simbody_;
}

Eigen::MatrixXd RobotWorkspace::massMatrix(const Eigen::VectorXd& q) {
  model_.checkState(q, "q");
  Simbody& sb = simbody();
  sb.setPosition(q);
  SimTK::Matrix M;
  sb.matter.calcM(sb.state, M);
  Eigen::MatrixXd out(dof(), dof());
  for (int r = 0; r < dof(); ++r)
    for (int c = 0; c < dof(); ++c) out(r, c) = M(r, c);
  if (model_.hasArmature()) out.diagonal() += model_.armature();
  return out;
}

double RobotWorkspace::effectiveMass(const Eigen::VectorXd& q, const std::string& link,
                                     const Eigen::Vector3d& point_in_link,
                                     const Eigen::Vector3d& direction) {
  if (!(direction.allFinite() && direction.norm() > 0.0))
    throw InputError("the direction of the effective mass is the zero vector (or not finite)");
  const Eigen::Vector3d u = direction.normalized();
  const Eigen::VectorXd Jtu = pointJacobian(q, link, point_in_link).transpose() * u;
  const Eigen::MatrixXd M = massMatrix(q);
  // 1/m_R = uᵀ J M⁻¹ Jᵀ u; 0 where the point cannot move along u (infinite effective mass).
  const double inverse = Jtu.dot(M.llt().solve(Jtu));
  return inverse > 0.0 ? 1.0 / inverse : std::numeric_limits<double>::infinity();
}

Eigen::VectorXd RobotWorkspace::gravity(const Eigen::VectorXd& q) {
  model_.checkState(q, "q");
  Eigen::VectorXd G(dof());
  model_.tree().gravityAndKineticEnergy(q.data(), nullptr, tree_ws_, G.data(), nullptr);
  return G.array() + 0.0;  // + 0.0: a joint gravity cannot turn prints as 0, not -0
}

double RobotWorkspace::kineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  model_.checkState(q, "q");
  model_.checkState(qd, "qd");
  double T = 0.0;
  model_.tree().gravityAndKineticEnergy(q.data(), qd.data(), tree_ws_, nullptr, &T);
  return T;
}

void RobotWorkspace::gravityAndKineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                             Eigen::VectorXd& G, double& T) {
  model_.checkState(q, "q");
  model_.checkState(qd, "qd");
  G.resize(dof());
  model_.tree().gravityAndKineticEnergy(q.data(), qd.data(), tree_ws_, G.data(), &T);
}

void RobotWorkspace::gravityInto(const Eigen::VectorXd& q, Eigen::VectorXd& G) {
  model_.checkState(q, "q");
  G.resize(dof());
  model_.tree().gravityAndKineticEnergy(q.data(), nullptr, tree_ws_, G.data(), nullptr);
}

Eigen::VectorXd RobotWorkspace::coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  model_.checkState(q, "q");
  model_.checkState(qd, "qd");
  Simbody& sb = simbody();
  sb.setPositionAndVelocity(q, qd);
  SimTK::Vector residual;
  // With no applied force and q̈ = 0 the residual of M q̈ + c − f is c(q, q̇) itself.
  sb.matter.calcResidualForceIgnoringConstraints(
      sb.state, SimTK::Vector(), SimTK::Vector_<SimTK::SpatialVec>(), SimTK::Vector(), residual);
  return toEigen(residual);
}

std::vector<Eigen::MatrixXd> RobotWorkspace::massMatrixPartials(const Eigen::VectorXd& q) {
  model_.checkState(q, "q");
  model_.tree().kinematics(q.data(), tree_ws_);
  return massMatrixPartialsOfSerialChain(tree_ws_.S, tree_ws_.I);
}

Eigen::MatrixXd RobotWorkspace::massMatrixDerivative(const Eigen::VectorXd& q,
                                                     const Eigen::VectorXd& qd) {
  model_.checkState(qd, "qd");
  const auto dM = massMatrixPartials(q);
  Eigen::MatrixXd Mdot = Eigen::MatrixXd::Zero(dof(), dof());
  for (int k = 0; k < dof(); ++k) Mdot += dM[k] * qd[k];
  return Mdot;
}

Eigen::MatrixXd RobotWorkspace::coriolisMatrix(const Eigen::VectorXd& q,
                                               const Eigen::VectorXd& qd) {
  model_.checkState(qd, "qd");
  return christoffelCoriolisMatrix(massMatrixPartials(q), qd);
}

Eigen::VectorXd RobotWorkspace::forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                                const Eigen::VectorXd& tau,
                                                const std::vector<PointForce>& forces) {
  Eigen::VectorXd qdd(dof());
  forwardDynamics(q, qd, tau, forces, qdd);
  return qdd;
}

void RobotWorkspace::forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                     const Eigen::VectorXd& tau,
                                     const std::vector<PointForce>& forces, Eigen::VectorXd& qdd) {
  model_.checkState(q, "q");
  model_.checkState(qd, "qd");
  model_.checkState(tau, "tau");
  qdd.resize(dof());
  const Motion* external = nullptr;
  if (!forces.empty()) {
    externalSpatialForces(q, forces);
    external = external_.data();
  }
  model_.tree().forwardDynamics(q.data(), qd.data(), tau.data(), external, tree_ws_, qdd.data());
}

void RobotWorkspace::externalSpatialForces(const Eigen::VectorXd& q,
                                           const std::vector<PointForce>& forces) {
  external_.assign(static_cast<std::size_t>(dof()), Motion::Zero());
  for (const PointForce& f : forces) {
    if (f.body < 0) continue;  // on the fixed base
    const Eigen::Vector3d p =
        model_.tree().pointInWorld(q.data(), f.body, f.point_in_body, tree_ws_);
    Motion F;
    F << p.cross(f.force_world), f.force_world;  // moment about the world origin; force
    external_[f.body] += F;
  }
}

Eigen::MatrixXd RobotWorkspace::pointJacobian(const Eigen::VectorXd& q, const std::string& link,
                                              const Eigen::Vector3d& point_in_link) {
  model_.checkState(q, "q");
  const LinkPlacement& at = placementOf(chain(), link);
  if (at.body < 0) return Eigen::MatrixXd::Zero(3, dof());  // on the fixed base
  Simbody& sb = simbody();
  sb.setPosition(q);
  SimTK::Matrix JS;
  sb.matter.calcStationJacobian(sb.state, sb.bodyIndexOf(at.body),
                                toVec3(at.X_body_link * point_in_link), JS);
  Eigen::MatrixXd out(3, dof());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < dof(); ++c) out(r, c) = JS(r, c);
  return out;
}

Eigen::Vector3d RobotWorkspace::pointPosition(const Eigen::VectorXd& q, const std::string& link,
                                              const Eigen::Vector3d& point_in_link) {
  model_.checkState(q, "q");
  const LinkPlacement& at = placementOf(chain(), link);
  const Eigen::Vector3d in_body = at.X_body_link * point_in_link;
  if (at.body < 0) return in_body;
  Simbody& sb = simbody();
  sb.setPosition(q);
  return toEigen3(sb.bodies[at.body].findStationLocationInGround(sb.state, toVec3(in_body)));
}

Eigen::VectorXd RobotWorkspace::generalizedForce(const Eigen::VectorXd& q,
                                                 const std::vector<PointForce>& forces) {
  model_.checkState(q, "q");
  externalSpatialForces(q, forces);
  Eigen::VectorXd tau(dof());
  model_.tree().jointTorques(q.data(), external_.data(), tree_ws_, tau.data());
  return tau;
}

std::shared_ptr<const RobotModel> loadRobotModel(const std::string& urdf_path,
                                                 const ChainOptions& options) {
  return std::make_shared<const RobotModel>(loadUrdfChain(urdf_path, options));
}

}  // namespace ecpd::model
