// The MuJoCo peer (issue 11): the same arm, the same law and the same scenarios on MuJoCo 2.2
// (Debian's libmujoco-dev), in the same run as ecpd, so that the figures are ratios from one run.
//   BM_MjForward / BM_EcpdForwardDynamics: mj_forward against RobotModel::forwardDynamics on
//     the TALOS right arm at the same random states.
//   ClosedLoop/<scenario>/...: one 8 s run of the sampled loop, MuJoCo RK4 with 4 sub-steps per
//     tick (and 16, for its cost at a smaller error) against ecpd's runScenario (its method as
//     written, and arkode-erk; without the power budget, which MuJoCo does not integrate); each with its
//     largest joint error against two tight references (ecpd arkode-erk at rtol 1e-12 / atol
//     1e-14, MuJoCo RK4 with 64 sub-steps per tick), whose mutual difference is its own row.
// On MuJoCo only the plant and its integration are MuJoCo's: the law is ecpd's
// controller::Controller, fed by a model::Dynamics over MuJoCo (G = qfrc_bias at q̇ = 0,
// T = ½ q̇ᵀ M q̇ with MuJoCo's M), the torque held over the tick in qfrc_applied; the joint-limit
// stops, optional friction and the pushes act in mjcb_passive, so within every RK4 stage.
// MuJoCo is a benchmark dependency only. Nothing here is asserted; the model's agreement is
// checked at start-up (the program stops if MuJoCo's arm is not ecpd's).
// Run: build/bench/mujoco_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <tinyxml.h>
#include <unistd.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include "bench/random_states.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/paths.h"
#include "controller/controller.h"
#include "model/mass_properties.h"
#include "model/robot_model.h"
#include "model/urdf_chain.h"
#include "simulation/closed_loop.h"
#include "simulation/scenario.h"

namespace {

using namespace ecpd;

// ------------------------------------------------------------------------------------------
// The URDF as MuJoCo reads it
// ------------------------------------------------------------------------------------------

Eigen::Vector3d triple(const TiXmlElement* e, const char* attribute) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (const char* s = e ? e->Attribute(attribute) : nullptr)
    if (std::sscanf(s, "%lf %lf %lf", &v[0], &v[1], &v[2]) != 3)
      throw std::runtime_error(fmt::format("URDF: bad {}='{}'", attribute, s));
  return v;
}

// URDF <origin xyz rpy>: the pose of the child frame in the parent's (R = Rz(y) Ry(p) Rx(r)).
Eigen::Isometry3d origin(const TiXmlElement* parent) {
  const TiXmlElement* o = parent->FirstChildElement("origin");
  const Eigen::Vector3d xyz = triple(o, "xyz"), rpy = triple(o, "rpy");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

// A link's <inertial> in the link's frame (zero mass without one).
model::MassProperties inertial(const TiXmlElement* link) {
  model::MassProperties mp;
  const TiXmlElement* in = link->FirstChildElement("inertial");
  if (!in) return mp;
  const TiXmlElement* mass = in->FirstChildElement("mass");
  const TiXmlElement* i = in->FirstChildElement("inertia");
  if (!mass || !i)
    throw std::runtime_error(fmt::format("URDF link {}: <inertial> without <mass> or <inertia>",
                                         link->Attribute("name")));
  mass->QueryDoubleAttribute("value", &mp.mass);
  auto get = [i](const char* a) {
    double v = 0;
    i->QueryDoubleAttribute(a, &v);
    return v;
  };
  Eigen::Matrix3d I;
  I << get("ixx"), get("ixy"), get("ixz"), get("ixy"), get("iyy"), get("iyz"), get("ixz"),
      get("iyz"), get("izz");
  const Eigen::Isometry3d X = origin(in);
  mp.com = X.translation();
  mp.inertia_about_com = X.linear() * I * X.linear().transpose();
  return mp;
}

// Writes a link's <inertial> in its principal axes (rpy of the axes, diagonal inertia): MuJoCo
// diagonalises a full inertia itself to about 1e-7 relative, which alone parts its M from
// ecpd's by 1e-8; a diagonal one it takes as it is.
void setInertial(TiXmlElement* link, const model::MassProperties& mp) {
  if (TiXmlElement* old = link->FirstChildElement("inertial")) link->RemoveChild(old);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mp.inertia_about_com);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  const Eigen::Vector3d ypr = R.eulerAngles(2, 1, 0);  // R = Rz(y) Ry(p) Rx(r), URDF's rpy
  const Eigen::Vector3d moments = eig.eigenvalues();
  TiXmlElement in("inertial"), o("origin"), mass("mass"), inertia("inertia");
  o.SetAttribute("xyz", fmt::format("{:.17g} {:.17g} {:.17g}", mp.com[0], mp.com[1], mp.com[2]));
  o.SetAttribute("rpy", fmt::format("{:.17g} {:.17g} {:.17g}", ypr[2], ypr[1], ypr[0]));
  mass.SetAttribute("value", fmt::format("{:.17g}", mp.mass));
  inertia.SetAttribute("ixx", fmt::format("{:.17g}", moments[0]));
  inertia.SetAttribute("iyy", fmt::format("{:.17g}", moments[1]));
  inertia.SetAttribute("izz", fmt::format("{:.17g}", moments[2]));
  for (const char* a : {"ixy", "ixz", "iyz"}) inertia.SetAttribute(a, "0");
  in.InsertEndChild(o);
  in.InsertEndChild(mass);
  in.InsertEndChild(inertia);
  link->InsertEndChild(in);
}

// A temporary copy of the URDF that MuJoCo's importer turns into ecpd's chain, and what was
// changed for it (for the report):
//  - <mujoco><compiler discardvisual fusestatic="false" balanceinertia="false"/></mujoco>: every
//    link a body (welded ones are summed by MuJoCo's composite-rigid-body pass, as ecpd lumps
//    them) and no inertia altered;
//  - joints off the chain become fixed (ecpd holds them at 0);
//  - MuJoCo checks each link's inertia before fusing, ecpd only the lumped body's: a link whose
//    own inertia breaks the triangle inequality is merged, exactly, into its fixed parent link.
std::string mujocoUrdf(const std::string& urdf, const model::Chain& chain,
                       std::vector<std::string>& changes) {
  TiXmlDocument doc;
  if (!doc.LoadFile(urdf.c_str())) throw std::runtime_error("cannot read " + urdf);
  TiXmlElement* robot = doc.RootElement();
  TiXmlElement mujoco("mujoco"), compiler("compiler");
  compiler.SetAttribute("discardvisual", "true");
  compiler.SetAttribute("fusestatic", "false");
  compiler.SetAttribute("balanceinertia", "false");
  mujoco.InsertEndChild(compiler);
  robot->InsertBeforeChild(robot->FirstChild(), mujoco);

  const std::vector<std::string> names = chain.jointNames();
  std::map<std::string, TiXmlElement*> links, parent_joint;
  for (TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link"))
    links[l->Attribute("name")] = l;
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    parent_joint[j->FirstChildElement("child")->Attribute("link")] = j;
    const std::string type = j->Attribute("type");
    if (type != "fixed" &&
        std::find(names.begin(), names.end(), j->Attribute("name")) == names.end()) {
      j->SetAttribute("type", "fixed");
      changes.push_back(fmt::format("joint {} ({}) made fixed: off the chain, held at 0",
                                    j->Attribute("name"), type));
    }
  }
  for (bool merged = true; merged;) {
    merged = false;
    for (auto& [name, link] : links) {
      const model::MassProperties mp = inertial(link);
      if (mp.mass == 0.0 || model::checkCentralInertia(mp.inertia_about_com).valid) continue;
      TiXmlElement* j = parent_joint.count(name) ? parent_joint[name] : nullptr;
      if (!j || std::string(j->Attribute("type")) != "fixed")
        throw std::runtime_error("link " + name + ": non-physical inertia on a moving link");
      TiXmlElement* parent = links.at(j->FirstChildElement("parent")->Attribute("link"));
      setInertial(parent, model::combine(inertial(parent), mp.expressedIn(origin(j))));
      link->RemoveChild(link->FirstChildElement("inertial"));
      changes.push_back(
          fmt::format("link {}'s inertial merged into {} (its own inertia breaks the "
                      "triangle inequality; the lumped body's does not)",
                      name, parent->Attribute("name")));
      merged = true;
      break;
    }
  }
  for (auto& [name, link] : links)
    if (link->FirstChildElement("inertial")) setInertial(link, inertial(link));
  changes.push_back("every <inertial> rewritten in its principal axes (the same inertia)");
  const auto dir =
      std::filesystem::temp_directory_path() / fmt::format("ecpd-mujoco-bench-{}", ::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "arm.urdf").string();
  if (!doc.SaveFile(path.c_str())) throw std::runtime_error("cannot write " + path);
  return path;
}

// ------------------------------------------------------------------------------------------
// The MuJoCo model of a chain, and the Dynamics the controller sees over it
// ------------------------------------------------------------------------------------------

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

struct MjArm {
  MjModelPtr m;
  std::vector<int> qadr, dadr;  // chain joint i -> qpos / dof address
  std::vector<int> body;        // chain body k -> MuJoCo body id
  std::vector<std::string> changes;
};

// The pure rigid-body arm: contacts, MuJoCo's joint limits, damping, friction loss and joint
// springs off; armature as the scenario's; gravity as the chain's.
MjArm loadArm(const std::string& urdf, const model::Chain& chain) {
  MjArm arm;
  const std::string path = mujocoUrdf(urdf, chain, arm.changes);
  char error[1000] = "";
  arm.m.reset(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
  if (!arm.m) throw std::runtime_error(std::string("mj_loadXML: ") + error);
  mjModel* m = arm.m.get();
  const int n = chain.dof();
  if (m->nq != n || m->nv != n || m->njnt != n)
    throw std::runtime_error(
        fmt::format("MuJoCo built {} joints ({} dof), the chain has {}", m->njnt, m->nv, n));
  for (int i = 0; i < n; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, chain.joints[i].name.c_str());
    if (j < 0 || m->jnt_type[j] != mjJNT_HINGE)
      throw std::runtime_error("MuJoCo has no hinge " + chain.joints[i].name);
    arm.qadr.push_back(m->jnt_qposadr[j]);
    arm.dadr.push_back(m->jnt_dofadr[j]);
    const int b = mj_name2id(m, mjOBJ_BODY, chain.bodies[i].name.c_str());
    if (b < 0 || m->jnt_bodyid[j] != b)
      throw std::runtime_error("MuJoCo body " + chain.bodies[i].name + " differs");
    arm.body.push_back(b);
    double mass = 0.0;  // the body and every body welded to it
    for (int w = 0; w < m->nbody; ++w)
      if (m->body_weldid[w] == b) mass += m->body_mass[w];
    if (std::abs(mass - chain.bodies[i].mass.mass) > 1e-12 * chain.bodies[i].mass.mass)
      throw std::runtime_error(fmt::format("body {}: MuJoCo mass {} kg, ecpd {} kg",
                                           chain.bodies[i].name, mass, chain.bodies[i].mass.mass));
    m->dof_damping[arm.dadr[i]] = 0;
    m->dof_frictionloss[arm.dadr[i]] = 0;
    m->dof_armature[arm.dadr[i]] = chain.joints[i].armature;
    m->jnt_stiffness[j] = 0;
    m->jnt_limited[j] = 0;
  }
  m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_FRICTIONLOSS;
  for (int k = 0; k < 3; ++k) m->opt.gravity[k] = chain.gravity[k];
  m->opt.integrator = mjINT_RK4;
  return arm;
}

// model::Dynamics on MuJoCo's functions, with a data of its own (a workspace: not shared).
class MjDynamics : public model::Dynamics {
 public:
  explicit MjDynamics(const MjArm& arm)
      : arm_(arm), m_(arm.m.get()), d_(mj_makeData(m_)), n_(static_cast<int>(arm.qadr.size())) {}
  int dof() const override { return n_; }

  Eigen::MatrixXd massMatrix(const Eigen::VectorXd& q) override {
    position(q);
    mj_crb(m_, d_.get());
    std::vector<mjtNum> full(m_->nv * m_->nv);
    mj_fullM(m_, full.data(), d_->qM);
    Eigen::MatrixXd M(n_, n_);
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) M(i, j) = full[arm_.dadr[i] * m_->nv + arm_.dadr[j]];
    return M;
  }
  Eigen::VectorXd gravity(const Eigen::VectorXd& q) override {
    position(q);
    return bias();
  }
  double kineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) override {
    position(q);
    return energy(qd);
  }
  void gravityAndKineticEnergy(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               Eigen::VectorXd& G, double& T) override {
    position(q);
    T = energy(qd);
    G = bias();
  }
  // The world point of a body-fixed point and the unit direction in which it moves for a
  // positive velocity of one joint (the tangent of `tangent_of`, CONTRACT.md).
  Eigen::Vector3d tangent(const Eigen::VectorXd& q, int body, const Eigen::Vector3d& point_in_body,
                          int joint) const {
    position(q);
    const Eigen::Vector3d p = worldPoint(m_, d_.get(), body, point_in_body);
    std::vector<mjtNum> jacp(3 * m_->nv);
    mj_jac(m_, d_.get(), jacp.data(), nullptr, p.data(), body);
    const int c = arm_.dadr[joint];
    const Eigen::Vector3d col(jacp[c], jacp[m_->nv + c], jacp[2 * m_->nv + c]);
    if (col.norm() < 1e-9) throw std::runtime_error("the push acts on the joint's axis");
    return col.normalized();
  }
  static Eigen::Vector3d worldPoint(const mjModel*, const mjData* d, int body,
                                    const Eigen::Vector3d& pb) {
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * body);
    return Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body) + R * pb;
  }

 private:
  void position(const Eigen::VectorXd& q) const {
    for (int i = 0; i < n_; ++i) d_->qpos[arm_.qadr[i]] = q[i];
    mj_kinematics(m_, d_.get());
    mj_comPos(m_, d_.get());
  }
  double energy(const Eigen::VectorXd& qd) const {
    mj_crb(m_, d_.get());
    std::vector<mjtNum> v(m_->nv, 0.0), Mv(m_->nv);
    for (int i = 0; i < n_; ++i) v[arm_.dadr[i]] = qd[i];
    mj_mulM(m_, d_.get(), Mv.data(), v.data());
    double T = 0;
    for (int i = 0; i < m_->nv; ++i) T += 0.5 * v[i] * Mv[i];
    return T;
  }
  // qfrc_bias at q̇ = 0: the gravity torques.
  Eigen::VectorXd bias() const {
    mju_zero(d_->qvel, m_->nv);
    mj_comVel(m_, d_.get());
    std::vector<mjtNum> b(m_->nv);
    mj_rne(m_, d_.get(), 0, b.data());
    Eigen::VectorXd G(n_);
    for (int i = 0; i < n_; ++i) G[i] = b[arm_.dadr[i]];
    return G;
  }

  const MjArm& arm_;
  const mjModel* m_;
  MjDataPtr d_;
  int n_;
};

// ------------------------------------------------------------------------------------------
// The closed loop on MuJoCo
// ------------------------------------------------------------------------------------------

struct Push {
  const simulation::ForceDisturbance* spec = nullptr;
  int body = -1;  // MuJoCo body
  Eigen::Vector3d point_in_body = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  int tangent_joint = -1;
  bool fixed = false;
};

// What mjcb_passive (a global) needs: one loop at a time.
struct PassiveContext {
  const mjData* d = nullptr;
  const simulation::Scenario* sc = nullptr;
  const model::Chain* chain = nullptr;
  const MjArm* arm = nullptr;
  simulation::StopModel stops;
  std::vector<Push> pushes;
  double substep_start = 0, substep_end = 0;  // the forces' time is clamped to [start, end)
  long calls = 0;                             // forward evaluations of the plant
};
PassiveContext* g_context = nullptr;

// ecpd's plant forces (simulation/closed_loop.cpp): stops −k x − c ẋ while penetrating, pushing
// only; friction −(b q̇ + f tanh(q̇ / 0.01)) when the scenario enables it; the pushes at
// body-fixed points, their world direction fixed. Within a sub-step the time is kept below its
// end, so a force switched off at a tick boundary is the left limit on the sub-step before.
void passiveForces(const mjModel* m, mjData* d) {
  PassiveContext* c = g_context;
  if (!c || d != c->d) return;
  ++c->calls;
  const int n = c->chain->dof();
  for (int i = 0; i < n; ++i) {
    const auto& joint = c->chain->joints[i];
    const double q = d->qpos[c->arm->qadr[i]], qd = d->qvel[c->arm->dadr[i]];
    double tau = 0.0;
    if (c->sc->joint_stops) {
      const double x = q > joint.limits.upper   ? q - joint.limits.upper
                       : q < joint.limits.lower ? q - joint.limits.lower
                                                : 0.0;
      if (x != 0.0) {
        const double t = -c->stops.stiffness * x - c->stops.damping * qd;
        tau += x > 0.0 ? std::min(t, 0.0) : std::max(t, 0.0);
      }
    }
    if (c->sc->joint_friction)
      tau -= joint.dynamics.damping * qd + joint.dynamics.friction * std::tanh(qd / 0.01);
    d->qfrc_passive[c->arm->dadr[i]] += tau;
  }
  const double t =
      std::clamp(d->time, c->substep_start, std::nextafter(c->substep_end, c->substep_start));
  const mjtNum zero[3] = {0, 0, 0};
  for (const Push& p : c->pushes) {
    const double magnitude = p.spec->magnitudeAt(t);
    if (magnitude == 0.0) continue;
    const Eigen::Vector3d f = magnitude * p.direction;
    const Eigen::Vector3d x = MjDynamics::worldPoint(m, d, p.body, p.point_in_body);
    mj_applyFT(m, d, f.data(), zero, x.data(), p.body, d->qfrc_passive);
  }
}

struct MjRun {
  std::vector<Eigen::VectorXd> q;  // at every tick
  double peak_energy_J = 0;        // max over ticks of L = T + U
  double peak_stop_energy_J = 0;   // max over ticks of Σ ½ k x² in the joint-limit stops
  double forward_per_tick = 0;
  double wall_s = 0;
  bool failed = false;
};

MjRun runOnMujoco(const simulation::Scenario& sc, const model::Chain& chain, MjArm& arm,
                  int substeps) {
  if (sc.mass_scale != 1.0 || sc.controller.rate_hz <= 0.0)
    throw std::runtime_error(sc.name +
                             ": the MuJoCo peer runs sampled scenarios with mass_scale 1");
  const auto start = std::chrono::steady_clock::now();
  mjModel* m = arm.m.get();
  const double dt = sc.outputPeriod(), h = dt / substeps;
  m->opt.timestep = h;
  MjDataPtr data(mj_makeData(m));
  mjData* d = data.get();
  const int n = chain.dof();
  for (int i = 0; i < n; ++i) {
    d->qpos[arm.qadr[i]] = sc.q0[i];
    d->qvel[arm.dadr[i]] = sc.qd0[i];
  }
  MjDynamics dynamics(arm);
  controller::Controller controller(simulation::controllerConfig(sc, chain), dynamics);
  controller.reset(sc.q0, sc.referenceAt(0.0));

  PassiveContext context;
  context.d = d;
  context.sc = &sc;
  context.chain = &chain;
  context.arm = &arm;
  for (const auto& spec : sc.disturbances) {
    Push p;
    p.spec = &spec;
    const model::LinkPlacement& at = chain.links.at(spec.link);
    if (at.body < 0) continue;  // a force on the base does nothing
    p.body = arm.body[at.body];
    p.point_in_body = at.X_body_link * spec.point;
    p.direction = spec.world_direction;
    p.tangent_joint = spec.tangent_of.empty() ? -1 : chain.jointIndex(spec.tangent_of);
    context.pushes.push_back(p);
  }
  g_context = &context;
  mjcb_passive = passiveForces;

  MjRun run;
  const long ticks = sc.ticks();
  Eigen::VectorXd q(n), qd(n);
  for (long k = 0; k <= ticks; ++k) {
    const double t = k * dt;
    for (int i = 0; i < n; ++i) {
      q[i] = d->qpos[arm.qadr[i]];
      qd[i] = d->qvel[arm.dadr[i]];
    }
    if (!q.allFinite() || !qd.allFinite()) {
      run.failed = true;
      break;
    }
    for (Push& p : context.pushes)
      if (p.tangent_joint >= 0 && !p.fixed && t >= p.spec->start) {
        p.direction = dynamics.tangent(q, p.body, p.point_in_body, p.tangent_joint);
        p.fixed = true;
      }
    const controller::ControlUpdate u = controller.tick(q, qd, sc.referenceAt(t));
    run.q.push_back(q);
    run.peak_energy_J = std::max(run.peak_energy_J, u.T + u.U);
    if (sc.joint_stops) {
      double stop_energy = 0.0;
      for (int i = 0; i < n; ++i) {
        const auto& lim = chain.joints[i].limits;
        const double x = q[i] - std::clamp(q[i], lim.lower, lim.upper);
        stop_energy += 0.5 * context.stops.stiffness * x * x;
      }
      run.peak_stop_energy_J = std::max(run.peak_stop_energy_J, stop_energy);
    }
    if (k == ticks) break;
    for (int i = 0; i < n; ++i) d->qfrc_applied[arm.dadr[i]] = u.tau[i];
    for (int s = 0; s < substeps; ++s) {
      d->time = t + s * h;
      context.substep_start = d->time;
      context.substep_end = s + 1 == substeps ? (k + 1) * dt : t + (s + 1) * h;
      mj_step(m, d);
    }
  }
  mjcb_passive = nullptr;
  g_context = nullptr;
  run.forward_per_tick = static_cast<double>(context.calls) / static_cast<double>(ticks);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

// ------------------------------------------------------------------------------------------
// Fixtures: the bundled arm, and per scenario its references
// ------------------------------------------------------------------------------------------

struct ArmFixture {
  ArmFixture()
      : chain(model::loadUrdfChain(bundledFile(kBundledUrdf), {})),
        model(chain),
        robot(model),
        arm(loadArm(bundledFile(kBundledUrdf), chain)) {
    ecpd::bench::RandomStates states = ecpd::bench::randomStates(robot.chain(), kStates);
    qs = std::move(states.qs);
    qds = std::move(states.qds);
    taus = std::move(states.taus);
    check();
  }

  // MuJoCo's arm against ecpd's at every state: M (mj_fullM), G, T, and q̈ from mj_forward.
  void check() {
    MjDynamics mj(arm);
    MjDataPtr d(mj_makeData(arm.m.get()));
    for (int s = 0; s < kStates; ++s) {
      const Eigen::MatrixXd M = robot.massMatrix(qs[s]);
      err_M = std::max(err_M, (mj.massMatrix(qs[s]) - M).norm() / M.norm());
      const Eigen::VectorXd G = robot.gravity(qs[s]);
      err_G = std::max(err_G, (mj.gravity(qs[s]) - G).norm() / G.norm());
      const double T = robot.kineticEnergy(qs[s], qds[s]);
      err_T = std::max(err_T, std::abs(mj.kineticEnergy(qs[s], qds[s]) - T) / T);
      set(d.get(), s);
      mj_forward(arm.m.get(), d.get());
      const Eigen::VectorXd qdd = robot.forwardDynamics(qs[s], qds[s], taus[s]);
      Eigen::VectorXd qdd_mj(7);
      for (int i = 0; i < 7; ++i) qdd_mj[i] = d->qacc[arm.dadr[i]];
      err_qdd = std::max(err_qdd, (qdd_mj - qdd).norm() / qdd.norm());
    }
    std::fprintf(stderr,
                 "MuJoCo's TALOS arm (%d hinges, %d bodies) against ecpd's at %d random states, "
                 "largest relative difference: M %.2e, G %.2e, T %.2e, qdd %.2e\n",
                 arm.m->njnt, arm.m->nbody, kStates, err_M, err_G, err_T, err_qdd);
    for (const auto& c : arm.changes)
      std::fprintf(stderr, "  URDF copy for MuJoCo: %s\n", c.c_str());
    if (err_M > 1e-9 || err_G > 1e-9 || err_T > 1e-9 || err_qdd > 1e-9) {
      std::fprintf(stderr, "MuJoCo's arm is not ecpd's: stopping\n");
      std::exit(1);
    }
  }

  void set(mjData* d, int s) const {
    for (int i = 0; i < 7; ++i) {
      d->qpos[arm.qadr[i]] = qs[s][i];
      d->qvel[arm.dadr[i]] = qds[s][i];
      d->qfrc_applied[arm.dadr[i]] = taus[s][i];
    }
  }

  static constexpr int kStates = 64;
  model::Chain chain;
  model::RobotModel model;
  model::RobotWorkspace robot;
  MjArm arm;
  std::vector<Eigen::VectorXd> qs, qds, taus;
  double err_M = 0, err_G = 0, err_T = 0, err_qdd = 0;
};

ArmFixture& armFixture() {
  static ArmFixture f;
  return f;
}

void BM_MjForward(benchmark::State& st) {
  auto& f = armFixture();
  mjModel* m = f.arm.m.get();
  MjDataPtr d(mj_makeData(m));
  ecpd::bench::atEachStateInTurn(st, ArmFixture::kStates, [&](int i) {
    f.set(d.get(), i);
    mj_forward(m, d.get());
    benchmark::DoNotOptimize(d->qacc);
  });
  st.counters["rel_err_M"] = f.err_M;
  st.counters["rel_err_qdd"] = f.err_qdd;
}
BENCHMARK(BM_MjForward);

void BM_EcpdForwardDynamics(benchmark::State& st) {
  auto& f = armFixture();
  ecpd::bench::atEachStateInTurn(st, ArmFixture::kStates, [&](int i) {
    benchmark::DoNotOptimize(f.robot.forwardDynamics(f.qs[i], f.qds[i], f.taus[i]));
  });
}
BENCHMARK(BM_EcpdForwardDynamics);

// One scenario of the comparison: the file read once by ecpd's loader for both sides.
struct ScenarioFixture {
  ScenarioFixture(const std::string& file, std::vector<std::string> overrides_)
      : overrides(std::move(overrides_)),
        sc(simulation::loadScenario(bundledFile(file), overrides)),
        chain(simulation::controllerModel(sc)->chain()),
        arm(loadArm(sc.urdf, chain)) {}

  // The scenario with more --set overrides (the fixture's own first).
  simulation::Scenario with(const std::vector<std::string>& more) const {
    std::vector<std::string> all = overrides;
    all.insert(all.end(), more.begin(), more.end());
    return simulation::loadScenario(sc.source, all);
  }

  const std::vector<Eigen::VectorXd>& ecpdReference() {
    if (ecpd_ref.empty()) {
      const simulation::Scenario tight =
          with({"integrator.method=arkode-erk", "integrator.rtol=1e-12", "integrator.atol=1e-14"});
      const simulation::RunResult r = simulation::runScenario(tight, {}, false);
      for (const auto& row : r.trace) ecpd_ref.push_back(row.q);
      ecpd_ref_peak = r.summary.peak_energy_J;
    }
    return ecpd_ref;
  }
  const std::vector<Eigen::VectorXd>& mujocoReference() {
    if (mj_ref.empty()) {
      MjRun r = runOnMujoco(sc, chain, arm, 64);
      mj_ref = std::move(r.q);
      mj_ref_peak = r.peak_energy_J;
    }
    return mj_ref;
  }

  std::vector<std::string> overrides;
  simulation::Scenario sc;
  model::Chain chain;
  MjArm arm;
  std::vector<Eigen::VectorXd> ecpd_ref, mj_ref;
  double ecpd_ref_peak = 0, mj_ref_peak = 0;
};

double maxError(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return worst;
}

void accuracy(benchmark::State& st, ScenarioFixture& f, const std::vector<Eigen::VectorXd>& q,
              double peak) {
  st.counters["max_err_rad"] = maxError(q, f.ecpdReference());
  st.counters["max_err_vs_mj64_rad"] = maxError(q, f.mujocoReference());
  st.counters["peak_energy_J"] = peak;
  st.counters["peak_vs_ref"] = peak / f.ecpd_ref_peak;
}

void mujocoLoop(benchmark::State& st, ScenarioFixture& f, int substeps) {
  MjRun run;
  for (auto _ : st) run = runOnMujoco(f.sc, f.chain, f.arm, substeps);
  st.counters["wall_s"] = run.wall_s;
  st.counters["forward_per_tick"] = run.forward_per_tick;
  st.counters["peak_stop_energy_J"] = run.peak_stop_energy_J;
  st.counters["failed"] = run.failed;
  accuracy(st, f, run.q, run.peak_energy_J);
}

void ecpdLoop(benchmark::State& st, ScenarioFixture& f, const std::vector<std::string>& overrides) {
  const simulation::Scenario sc = f.with(overrides);
  simulation::RunResult run;
  for (auto _ : st) run = simulation::runScenario(sc, {}, false);
  std::vector<Eigen::VectorXd> q;
  for (const auto& row : run.trace) q.push_back(row.q);
  st.SetLabel(integrators::toString(sc.method));
  st.counters["wall_s"] = run.summary.wall_s;
  st.counters["rhs_per_tick"] =
      static_cast<double>(run.summary.integrator.rhs_evaluations) / static_cast<double>(sc.ticks());
  st.counters["failed"] = run.summary.failure.empty() ? 0 : 1;
  st.counters["peak_stop_energy_J"] = run.summary.peak_stop_energy_J;
  accuracy(st, f, q, run.summary.peak_energy_J);
}

// The two references against each other (and their peak energies); the time is that of ecpd's
// (arkode-erk at rtol 1e-12, atol 1e-14), MuJoCo's (RK4 with 64 sub-steps per tick) is not timed.
void references(benchmark::State& st, ScenarioFixture& f) {
  for (auto _ : st) benchmark::DoNotOptimize(f.ecpdReference());
  st.counters["max_err_rad"] = maxError(f.mujocoReference(), f.ecpdReference());
  st.counters["peak_energy_J"] = f.ecpd_ref_peak;
  st.counters["peak_energy_mj64_J"] = f.mj_ref_peak;
  st.counters["peak_mj64_vs_ref"] = f.mj_ref_peak / f.ecpd_ref_peak;
}

// (a) the thesis's experiment as written (chaotic: compare peak energies); (b) the PD baseline
// at 15 N (the non-chaotic accuracy comparison), as written and (c) without the joint-limit
// stops, which it grazes: a smooth right-hand side, where RK4 shows its order.
struct Case {
  const char* file;
  std::vector<std::string> overrides;
  const char* suffix;
};
const Case kCases[] = {{"scenarios/sim-adaptive-30N.yaml", {}, ""},
                       {"scenarios/sim-pd-15N.yaml", {}, ""},
                       {"scenarios/sim-pd-15N.yaml", {"model.joint_stops=none"}, "-nostops"}};

void registerClosedLoops() {
  for (const Case& c : kCases) {
    auto fixture = std::make_shared<ScenarioFixture>(c.file, c.overrides);
    const std::string name = "ClosedLoop/" + fixture->sc.name + c.suffix + "/";
    auto reg = [&](const std::string& what, auto fn) {
      benchmark::RegisterBenchmark((name + what).c_str(), fn)
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    };
    reg("references", [fixture](benchmark::State& st) { references(st, *fixture); });
    reg("mujoco-rk4x4", [fixture](benchmark::State& st) { mujocoLoop(st, *fixture, 4); });
    // MuJoCo's cost for a smaller error: RK4's fourth order (16× fewer radians for 4× the work)
    reg("mujoco-rk4x16", [fixture](benchmark::State& st) { mujocoLoop(st, *fixture, 16); });
    reg("ecpd-as-written", [fixture](benchmark::State& st) { ecpdLoop(st, *fixture, {}); });
    reg("ecpd-arkode-erk", [fixture](benchmark::State& st) {
      ecpdLoop(st, *fixture, {"integrator.method=arkode-erk"});
    });
    // one decade tighter than the bundled scenarios' rtol 1e-8 / atol 1e-10
    reg("ecpd-arkode-erk-rtol1e-9", [fixture](benchmark::State& st) {
      ecpdLoop(st, *fixture,
               {"integrator.method=arkode-erk", "integrator.rtol=1e-9", "integrator.atol=1e-11"});
    });
  }
}

}  // namespace

int main(int argc, char** argv) {
  registerClosedLoops();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
