#include "simulation/closed_loop.h"

#include <fmt/format.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "common/errors.h"
#include "controller/controller.h"
#include "integrators/simbody_integrator.h"
#include "model/robot_model.h"
#include "model/simbody_system.h"
#include "model/urdf_chain.h"

namespace ecpd::simulation {
namespace {

// Coulomb friction is smoothed with tanh(q̇ / v_s) so that the right-hand side stays smooth
// enough for error control; v_s = 0.01 rad/s.
constexpr double kCoulombSmoothing = 0.01;

// The closed loop as an ODE in y = (q, q̇).
class ClosedLoopOde : public integrators::OdeSystem {
 public:
  ClosedLoopOde(const Scenario& sc, model::RobotWorkspace& plant,
                model::RobotWorkspace& controller_model, controller::Controller& controller,
                const StopModel& stops, bool integrate_budget, bool locate_crossings)
      : sc_(sc),
        plant_(plant),
        controller_model_(controller_model),
        controller_(controller),
        stops_(stops),
        n_(plant.dof()),
        budget_(integrate_budget),
        locate_crossings_(locate_crossings) {
    for (const auto& d : sc.disturbances) {
      Applied a;
      a.spec = &d;
      a.force = plant.model().pointOnBody(d.link, d.point);
      a.direction = d.world_direction;
      applied_.push_back(a);
    }
    holdReference(sc.q_ref);
    tau_held_ = Eigen::VectorXd::Zero(n_);
    kp_held_ = Eigen::VectorXd::Zero(n_);
    kd_held_ = Eigen::VectorXd::Zero(n_);
    tau_cmd_held_ = Eigen::VectorXd::Zero(n_);
  }

  // (q, q̇), then — sampled control — the budget's quadratures ∫ P dt, one per BudgetTerm.
  int size() const override { return 2 * n_ + (budget_ ? kBudgetTerms : 0); }
  bool budgeted() const { return budget_; }
  // g = L − L_lim, when the crossings are to be located.
  int eventCount() const override { return locate_crossings_ ? 1 : 0; }

  // Called several times per step: the state goes into the members q_ and qd_, and every
  // intermediate into a member, so that a right-hand side allocates nothing in the sampled case.
  void derivative(double t, const double* y, double* ydot) override {
    q_ = Eigen::Map<const Eigen::VectorXd>(y, n_);
    qd_ = Eigen::Map<const Eigen::VectorXd>(y + n_, n_);
    appliedForces(t, q_, qd_, tau_, forces_, budget_ ? &law_ : nullptr);  // reused by the budget
    plant_.forwardDynamics(q_, qd_, tau_, forces_, qdd_);
    std::copy(y + n_, y + 2 * n_, ydot);
    std::copy(qdd_.data(), qdd_.data() + n_, ydot + n_);
    if (budget_) powers(q_, qd_, qdd_, forces_, law_, ydot + 2 * n_);
  }

  // The budget's powers (W) at (t, q, q̇); see BudgetTerm. q̈ gives the continuous-time law's
  // K̇_p along the motion; `law` is that law's update at (q, q̇) (unused when sampled).
  void powers(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
              const std::vector<model::PointForce>& forces, const controller::ControlUpdate& law,
              double* P) {
    controller_model_.gravityInto(q, G_ctrl_);
    const bool same_model = &plant_ == &controller_model_;
    if (!same_model) plant_.gravityInto(q, G_plant_);
    controller::wrappedError(q, q_ref_clamped_, controller_.config().wraps, qe_);  // positionError
    P[kGravity] = same_model ? 0.0 : qd.dot(G_ctrl_ - G_plant_);
    P[kExternal] = forces.empty() ? 0.0 : qd.dot(plant_.generalizedForce(q, forces));
    P[kFriction] = 0.0;
    P[kStops] = 0.0;
    for (int i = 0; i < n_; ++i) {
      P[kFriction] += qd[i] * frictionTorque(i, qd[i]);
      P[kStops] += qd[i] * stopTorque(i, q[i], qd[i]);
    }
    if (controller_.sampled()) {
      // τ_now = −K_p q_e − K_d q̇ + G: what the law would command now, against the held τ_cmd.
      double damping = 0.0, sampling = 0.0, saturation = 0.0;
      for (int i = 0; i < n_; ++i) {
        const double kd_qd = kd_held_[i] * qd[i];
        const double tau_now = -kp_held_[i] * qe_[i] - kd_qd + G_ctrl_[i];
        damping -= qd[i] * kd_qd;
        sampling += qd[i] * (tau_cmd_held_[i] - tau_now);
        saturation += qd[i] * (tau_held_[i] - tau_cmd_held_[i]);
      }
      P[kDamping] = damping;
      P[kSampling] = sampling;
      P[kSaturation] = saturation;
      P[kGainRate] = 0.0;  // the gains are held over the tick; their jump is dV_gain
      return;
    }
    const Eigen::VectorXd& qe = qe_;
    // The continuous-time law: no hold, and gains that are functions of the state. K̇_p is the
    // derivative of K_p(q, q̇) along the motion (q̇, q̈), by a central difference over ±h in time
    // (h = 1e-6 s: the state moves by ~1e-6 of its scale, so truncation is ~1e-12 and the
    // consistent-energy solve's rounding ~1e-10 relative).
    P[kDamping] = -qd.dot(law.kd.cwiseProduct(qd));
    P[kSampling] = 0.0;
    P[kSaturation] = qd.dot(law.tau - law.tau_cmd);
    const double h = 1e-6;
    const Eigen::VectorXd q_plus = q + h * qd, q_minus = q - h * qd;
    const Eigen::VectorXd kp_plus = controller_.evaluate(q_plus, qd + h * qdd, q_ref_held_).kp;
    const Eigen::VectorXd kp_minus = controller_.evaluate(q_minus, qd - h * qdd, q_ref_held_).kp;
    P[kGainRate] = 0.5 * qe.dot(((kp_plus - kp_minus) / (2 * h)).cwiseProduct(qe));
  }

  // Everything but gravity that acts on the plant at (t, q, q̇): the controller's torque (held
  // over the tick, or the continuous-time law's), friction, the stops, and the pushes. The
  // one definition both the SUNDIALS right-hand side and Simbody's own integrators use.
  void appliedForces(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::VectorXd& tau,
                     std::vector<model::PointForce>& forces,
                     controller::ControlUpdate* law = nullptr) {
    if (controller_.sampled()) {
      tau = tau_held_;
    } else {
      const controller::ControlUpdate& u = controller_.evaluate(q, qd, q_ref_held_);
      tau = u.tau;
      if (law) *law = u;  // in place: the sizes stay
    }
    addPassiveTorques(q, qd, tau);
    pointForcesInto(t, forces);  // reuses the vector's storage
  }

  // cvode-bdf's Jacobian on the sampled loop with the URDF friction: the torque is held over
  // the tick, so the stiff terms are the passive torques' (the Coulomb friction's slope, up to
  // 100 N·m·s/rad at rest, ~5·10⁴ s⁻¹ through the wrist's M⁻¹, and the stops'). The
  // approximation is ∂q/∂q̇ = I and ∂q̈/∂(q_j, q̇_j) = M⁻¹ e_j ∂τ_p,j/∂(q_j, q̇_j); the slower
  // terms (gravity, Coriolis, ∂M⁻¹/∂q) are left out. Measured on hw-adaptive-gradual: 480,666
  // right-hand sides against 897,304 with difference quotients (ARCHITECTURE.md, Performance).
  bool hasJacobian() const override { return controller_.sampled() && sc_.joint_friction; }
  // Its (q, q̇) blocks only, the budget's quadratures left at 0: the Newton matrices are solved
  // by the 7×7 velocity block (integrators::SecondOrderNewtonSolver).
  int secondOrderJacobian() const override { return n_; }
  void jacobian(double, const double* y, double* jac) override {
    const Eigen::Map<const Eigen::VectorXd> q(y, n_);
    const Eigen::MatrixXd W = plant_.massMatrix(q).llt().solve(Eigen::MatrixXd::Identity(n_, n_));
    const int rows = size();
    for (int j = 0; j < n_; ++j) {
      jac[(n_ + j) * rows + j] = 1.0;
      double d_q = 0.0, d_qd = 0.0;
      passiveTorqueSlopes(j, y[j], y[n_ + j], d_q, d_qd);
      for (int i = 0; i < n_; ++i) {
        jac[j * rows + n_ + i] = W(i, j) * d_q;
        jac[(n_ + j) * rows + n_ + i] = W(i, j) * d_qd;
      }
    }
  }

  // g = L − L_lim with the gains held over the tick (sampled) or the law's (continuous).
  void events(double t, const double* y, double* g) override {
    const Eigen::Map<const Eigen::VectorXd> q(y, n_), qd(y + n_, n_);
    g[0] = energy(t, q, qd) - sc_.controller.law.energy_limit;
  }

  double energy(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    return energyAgainst(q_ref_held_, q, qd);
  }
  // The reference over the segment about to be integrated: constant between switches, and
  // held up to the segment's end even when a step falls exactly there (that step belongs to
  // the next segment, as the next tick's gain change does).
  void holdReference(const Eigen::VectorXd& q_ref) {
    q_ref_held_ = q_ref;
    controller_.clampReference(q_ref, q_ref_clamped_);  // in place: at every tick
  }
  // L with the held gains against a given reference (a tick's end sees the reference it held).
  double energyAgainst(const Eigen::VectorXd& q_ref, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& qd) {
    if (!controller_.sampled()) {
      // The law's T is the plant's when they share the model (no mass_scale): not computed twice.
      const controller::ControlUpdate& u = controller_.evaluate(q, qd, q_ref);
      return (&plant_ == &controller_model_ ? u.T : plant_.kineticEnergy(q, qd)) + u.U;
    }
    const Eigen::VectorXd qe = controller_.positionError(q, q_ref);
    return plant_.kineticEnergy(q, qd) + 0.5 * qe.dot(kp_held_.cwiseProduct(qe));
  }

  // Friction (URDF <dynamics>, when enabled) and the joint-limit stops, added to tau.
  void addPassiveTorques(const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::VectorXd& tau) const {
    for (int i = 0; i < n_; ++i) tau[i] += frictionTorque(i, qd[i]) + stopTorque(i, q[i], qd[i]);
  }

  // ∂τ_p,i/∂q_i and ∂τ_p,i/∂q̇_i of joint i's passive torque (friction + stop; the stop's
  // where it pushes, 0 where it is clipped).
  void passiveTorqueSlopes(int i, double q, double qd, double& d_q, double& d_qd) const {
    d_q = 0.0;
    d_qd = 0.0;
    if (sc_.joint_friction) {
      const model::JointDynamics& d = plant_.chain().joints[i].dynamics;
      const double th = std::tanh(qd / kCoulombSmoothing);
      d_qd -= d.damping + d.friction * (1.0 - th * th) / kCoulombSmoothing;
    }
    if (stopTorque(i, q, qd) != 0.0) {
      d_q -= stops_.stiffness;
      d_qd -= stops_.damping;
    }
  }

  double frictionTorque(int i, double qd) const {
    if (!sc_.joint_friction) return 0.0;
    const model::JointDynamics& d = plant_.chain().joints[i].dynamics;
    return -(d.damping * qd + d.friction * std::tanh(qd / kCoulombSmoothing));
  }

  double stopEnergy(const Eigen::VectorXd& q) const {
    if (!sc_.joint_stops) return 0.0;
    double e = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double x = penetration(i, q[i]);
      e += 0.5 * stops_.stiffness * x * x;
    }
    return e;
  }

  std::vector<model::PointForce> pointForces(double t) const {
    std::vector<model::PointForce> out;
    pointForcesInto(t, out);
    return out;
  }
  void pointForcesInto(double t, std::vector<model::PointForce>& out) const {
    out.clear();
    for (const auto& a : applied_) {
      const double m = a.spec->magnitudeAt(t);
      if (m == 0.0) continue;
      model::PointForce f = a.force;
      f.force_world = m * a.direction;
      out.push_back(f);
    }
  }

  // The tangent direction of `tangent_of` forces is fixed when they begin (CONTRACT.md): the
  // joint's column of the point's Jacobian, a_J × (p − o_J), normalised.
  void fixDirections(double t, const Eigen::VectorXd& q) {
    for (auto& a : applied_) {
      if (a.spec->tangent_of.empty() || a.fixed || t < a.spec->start) continue;
      const int j = plant_.chain().jointIndex(a.spec->tangent_of);
      const Eigen::Vector3d col = plant_.pointJacobian(q, a.spec->link, a.spec->point).col(j);
      if (col.norm() < 1e-9)
        throw InputError(
            fmt::format("{}: the force on '{}' acts on the axis of '{}' at t = {} s: "
                        "its tangent is undefined",
                        sc_.source, a.spec->link, a.spec->tangent_of, t));
      a.direction = col.normalized();
      a.fixed = true;
    }
  }

  void hold(const controller::ControlUpdate& u) {
    tau_held_ = u.tau;
    tau_cmd_held_ = u.tau_cmd;
    kp_held_ = u.kp;
    kd_held_ = u.kd;
  }

 private:
  struct Applied {
    const ForceDisturbance* spec = nullptr;
    model::PointForce force;
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    bool fixed = false;
  };

  double penetration(int i, double q) const {
    const auto& lim = plant_.chain().joints[i].limits;
    if (q > lim.upper) return q - lim.upper;
    if (q < lim.lower) return q - lim.lower;
    return 0.0;
  }

  double stopTorque(int i, double q, double qd) const {
    if (!sc_.joint_stops) return 0.0;
    const double x = penetration(i, q);
    if (x == 0.0) return 0.0;
    // Spring-damper against the penetration; it may push out, never pull in.
    const double tau = -stops_.stiffness * x - stops_.damping * qd;
    return x > 0.0 ? std::min(tau, 0.0) : std::max(tau, 0.0);
  }

  const Scenario& sc_;
  model::RobotWorkspace& plant_;             // the plant's workspace
  model::RobotWorkspace& controller_model_;  // the controller's (the same object when equal)
  controller::Controller& controller_;
  StopModel stops_;
  int n_;
  bool budget_;
  bool locate_crossings_;
  std::vector<Applied> applied_;
  Eigen::VectorXd tau_held_, tau_cmd_held_, kp_held_, kd_held_, q_ref_held_;
  Eigen::VectorXd q_ref_clamped_;  // q_ref_held_ clamped to the joint limits, as the law does
  // Scratch of derivative() and powers() (sized once, reused).
  Eigen::VectorXd q_, qd_, tau_, qdd_, G_ctrl_, G_plant_, qe_;
  std::vector<model::PointForce> forces_;
  controller::ControlUpdate law_;
};

std::vector<double> switchTimesOf(const Scenario& sc) {
  std::vector<double> times;
  for (const auto& d : sc.disturbances)
    for (double t : d.switchTimes()) times.push_back(t);
  for (const auto& s : sc.reference_steps) times.push_back(s.t);
  std::sort(times.begin(), times.end());
  return times;
}

// The continuous-time law's right-hand side is smooth from t to the next switch after it (or
// the run's end): the output instants between are not events, and the integrator may step
// across them (Integrator::advanceTo's smooth_until).
double smoothUntil(const std::vector<double>& switches, double t, double t_final) {
  const auto next = std::upper_bound(switches.begin(), switches.end(), t);
  return next == switches.end() ? t_final : std::min(*next, t_final);
}

void summarize(const Scenario& sc, const model::Chain& chain, RunResult& run, bool started_above) {
  RunSummary& s = run.summary;
  const int n = chain.dof();
  s.max_abs_error_rad = Eigen::VectorXd::Zero(n);
  s.peak_torque_Nm = Eigen::VectorXd::Zero(n);
  // One pass over the rows (they are in a file: trace.h), allocating nothing per row: the peaks,
  // and the settle joint's error (the short way round for a continuous joint, as the
  // controller's) for the settle time below.
  const int j = sc.settle ? chain.jointIndex(sc.settle->joint) : -1;
  struct SettleSample {
    double t, error, q_ref;
  };
  std::vector<SettleSample> settle;
  if (j >= 0) settle.reserve(run.trace.size());
  Eigen::VectorXd qe(n);
  for (const auto& row : run.trace) {
    s.peak_energy_J = std::max(s.peak_energy_J, row.L);
    s.peak_kinetic_J = std::max(s.peak_kinetic_J, row.T);
    s.peak_potential_J = std::max(s.peak_potential_J, row.U);
    s.peak_stop_energy_J = std::max(s.peak_stop_energy_J, row.stop_energy);
    controller::wrappedError(row.q, row.q_ref, sc.wraps, qe);
    s.max_abs_error_rad = s.max_abs_error_rad.cwiseMax(qe.cwiseAbs());
    s.peak_torque_Nm = s.peak_torque_Nm.cwiseMax(row.tau.cwiseAbs());
    if (j >= 0) settle.push_back({row.t, qe[j], row.q_ref[j]});
  }
  // Time above the limit from the located crossings (alternately up and down).
  std::sort(s.limit_crossings_s.begin(), s.limit_crossings_s.end());
  bool above = started_above;
  double since = 0.0;
  const double t_end = run.trace.empty() ? 0.0 : run.trace.back().t;
  for (double t : s.limit_crossings_s) {
    if (above)
      s.time_over_limit_s += t - since;
    else if (!s.first_limit_crossing_s)
      s.first_limit_crossing_s = t;
    above = !above;
    since = t;
  }
  if (above) s.time_over_limit_s += t_end - since;
  if (started_above && !s.first_limit_crossing_s) s.first_limit_crossing_s = 0.0;

  if (j >= 0 && !settle.empty()) {
    const double from = sc.lastDisturbanceEnd();
    const double onset = sc.disturbances.empty() ? 0.0 : sc.disturbances.front().start;
    double deflection = 0.0;
    for (const auto& row : settle)
      if (row.t >= onset) deflection = std::max(deflection, std::abs(row.error));
    // The last time the joint is outside its band, after the last disturbance ended.
    std::optional<double> last_outside;
    bool any = false;
    for (const auto& row : settle) {
      if (row.t < from) continue;
      any = true;
      const double band = sc.settle->relative_to == SettleRelativeTo::Deflection
                              ? sc.settle->band * deflection
                              : sc.settle->band * (row.q_ref != 0.0 ? std::abs(row.q_ref) : 1.0);
      if (std::abs(row.error) > band) last_outside = row.t;
    }
    if (any) {
      if (!last_outside)
        s.settle_time_s = 0.0;
      else if (*last_outside < t_end)
        s.settle_time_s = *last_outside - from;
      // else: still outside at the end: never settled (null).
    }
  }
}

}  // namespace

controller::ControllerConfig controllerConfig(const Scenario& sc, const model::Chain& chain) {
  controller::ControllerConfig c = sc.controller;
  const int n = chain.dof();
  c.effort_limit.resize(n);
  c.lower.resize(n);
  c.upper.resize(n);
  for (int i = 0; i < n; ++i) {
    c.effort_limit[i] = chain.joints[i].limits.effort;
    c.lower[i] = chain.joints[i].limits.lower;
    c.upper[i] = chain.joints[i].limits.upper;
    c.wraps.push_back(chain.joints[i].type == model::JointType::Continuous);
  }
  return c;
}

const char* budgetTermName(int term) {
  static const char* names[kBudgetTerms] = {"damping",  "gravity_model", "sampling", "saturation",
                                            "external", "friction",      "stops",    "gain_rate"};
  return term >= 0 && term < kBudgetTerms ? names[term] : "?";
}

RunResult runScenario(const Scenario& sc, const StopModel& stops, bool power_budget,
                      bool locate_crossings) {
  const auto wall_start = std::chrono::steady_clock::now();
  // The controller's model and the plant share the armature; mass_scale scales the plant's
  // link masses only (the rotors are the actuators', not the links').
  const std::shared_ptr<const model::RobotModel> nominal_model = controllerModel(sc);
  const std::shared_ptr<const model::RobotModel> plant_model = plantModel(sc);
  model::RobotWorkspace nominal(*nominal_model);
  std::unique_ptr<model::RobotWorkspace> scaled;
  if (plant_model != nominal_model) scaled = std::make_unique<model::RobotWorkspace>(*plant_model);
  model::RobotWorkspace& plant = scaled ? *scaled : nominal;
  const int n = nominal.dof();
  nominal_model->checkJointVector(sc.q0, "initial.q");

  controller::Controller controller(controllerConfig(sc, nominal.chain()), nominal);
  const bool simbody_method = sc.method == integrators::Method::SimbodyRkm ||
                              sc.method == integrators::Method::SimbodyCpodes;
  // The budget's quadratures ride along as extra ODE states, but not with Simbody's
  // integrators, which integrate Simbody's (q, u) and nothing else.
  const bool budgeted = power_budget && !simbody_method;
  ClosedLoopOde ode(sc, plant, nominal, controller, stops, budgeted, locate_crossings);
  const double dt = sc.outputPeriod();
  std::unique_ptr<integrators::Integrator> integrator;
  if (simbody_method) {
    integrator = integrators::makeSimbodyIntegrator(
        sc.method, plant,
        [&ode](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, Eigen::VectorXd& tau,
               std::vector<model::PointForce>& forces) {
          ode.appliedForces(t, q, qd, tau, forces);
        },
        ode, sc.tolerances);
  } else {
    integrator = integrators::makeOdeIntegrator(sc.method, ode, sc.tolerances, dt);
  }

  RunResult run;
  run.joints = nominal.chain().jointNames();
  run.budgeted = budgeted;
  std::vector<double> y(ode.size(), 0.0);  // (q, q̇, budget quadratures)
  Eigen::Map<Eigen::VectorXd>(y.data(), n) = sc.q0;
  Eigen::Map<Eigen::VectorXd>(y.data() + n, n) = sc.qd0;
  controller.reset(sc.q0, sc.referenceAt(0.0));

  const std::vector<double> switches = switchTimesOf(sc);
  const long ticks = sc.ticks();
  const double t_final = static_cast<double>(ticks) * dt;
  std::vector<integrators::EventCrossing> crossings;
  Eigen::VectorXd kp_before = sc.controller.law.kp0;
  double V_before = 0.0, L_before_tick = 0.0;
  bool started_above = false;
  integrator->reset(0.0, y);
  run.trace.reserve(static_cast<std::size_t>(ticks) + 1);
  // A tick's row is appended once its integration has given dV_reference, dV_flow and the
  // budget: at the next tick, or after the loop.
  // The loop's vectors keep their storage from tick to tick: a row allocates nothing.
  TraceRow row;
  Eigen::VectorXd q(n), qd(n), kp_dot(n);
  std::vector<double> quadratures_before, stops_here;
  std::vector<model::PointForce> pushes;
  for (long k = 0; k <= ticks; ++k) {
    if (k > 0) {
      run.trace.push_back(row);
      // What the next tick adds up or may leave unset starts from zero again.
      row.dV_flow = 0.0;
      row.dV_reference = 0.0;
      std::fill(std::begin(row.budget), std::end(row.budget), 0.0);
    }
    const double t = k * dt;
    q = Eigen::Map<const Eigen::VectorXd>(y.data(), n);
    qd = Eigen::Map<const Eigen::VectorXd>(y.data() + n, n);
    ode.fixDirections(t, q);
    // Valid until the controller is asked again (by the integration below).
    const controller::ControlUpdate& u = controller.tick(q, qd, sc.referenceAt(t));
    if (controller.sampled()) ode.hold(u);
    row.t = t;
    row.q = q;
    row.qd = qd;
    row.q_ref = u.q_ref;
    row.tau = u.tau;
    row.tau_cmd = u.tau_cmd;
    row.kp = u.kp;
    row.kd = u.kd;
    row.T = &plant == &nominal ? u.T : plant.kineticEnergy(q, qd);  // the plant's T
    row.U = u.U;
    row.L = row.T + row.U;
    row.L_ctrl = u.L_ctrl;
    row.r = u.r;
    row.r_T = u.r_T;
    row.a = u.a;
    row.b = u.b;
    row.s = u.s;
    // V = ½ q̇_eᵀ M q̇_e + ½ q_eᵀ K_p q_e (eq. 4.7) with q̇_r = 0: the energy L itself.
    row.V = row.L;
    if (k == 0)
      kp_dot.setZero();
    else
      kp_dot = (u.kp - kp_before) / dt;
    row.Vdot_formula =
        -qd.dot(u.kd.cwiseProduct(qd)) + 0.5 * u.qe.dot(kp_dot.cwiseProduct(u.qe));  // (4.10)
    // Backward difference over the last tick, the gain change at this tick included, as the
    // formula's K̇_p is.
    row.Vdot_measured = k == 0 ? 0.0 : (row.V - V_before) / dt;
    row.dV_gain = k == 0 || !controller.sampled()
                      ? 0.0
                      : 0.5 * u.qe.dot((u.kp - kp_before).cwiseProduct(u.qe));
    ode.pointForcesInto(t, pushes);
    row.P_ext = pushes.empty() ? 0.0 : qd.dot(plant.generalizedForce(q, pushes));
    row.stop_energy = ode.stopEnergy(q);
    // A change of the held gains makes L jump at the tick: a crossing located at the tick.
    const bool above = row.L > sc.controller.law.energy_limit;
    if (k == 0)
      started_above = above;
    else if (above != (L_before_tick > sc.controller.law.energy_limit))
      run.summary.limit_crossings_s.push_back(t);
    kp_before = u.kp;
    V_before = row.V;
    if (k == ticks) break;
    quadratures_before.assign(y.begin() + 2 * n, y.end());

    // Integrate to the next tick, restarting at it and at every switch on the way.
    const double t_next = (k + 1) * dt;
    stops_here.assign(1, t);
    for (double s : switches)
      if (s > t && s < t_next) stops_here.push_back(s);
    stops_here.push_back(t_next);
    try {
      for (std::size_t i = 0; i + 1 < stops_here.size(); ++i) {
        // The right-hand side jumps at a tick (the held torque) and at a switch: the state
        // carries on, so a one-step method keeps its step size (Integrator::restartAfterJump).
        if (controller.sampled() || i > 0 ||
            std::binary_search(switches.begin(), switches.end(), t))
          integrator->restartAfterJump(stops_here[i], y);
        if (i > 0) {
          const Eigen::Map<const Eigen::VectorXd> q_s(y.data(), n), qd_s(y.data() + n, n);
          ode.fixDirections(stops_here[i], q_s);
          if (ode.budgeted())  // V jumps with q_ref at a reference step inside the tick
            row.dV_reference += ode.energyAgainst(sc.referenceAt(stops_here[i]), q_s, qd_s) -
                                ode.energy(stops_here[i], q_s, qd_s);
        }
        ode.holdReference(sc.referenceAt(stops_here[i]));
        crossings.clear();
        y = integrator->advanceTo(stops_here[i + 1], &crossings,
                                  controller.sampled()
                                      ? stops_here[i + 1]
                                      : smoothUntil(switches, stops_here[i], t_final));
        for (const auto& c : crossings) run.summary.limit_crossings_s.push_back(c.t);
      }
    } catch (const integrators::IntegrationFailure& e) {
      run.summary.failure = e.what();
      break;
    } catch (
        const NumericalError& e) {  // the motion diverged: a non-finite state reached the model
      run.summary.failure =
          fmt::format("{}: the state became non-finite between t = {} s and {} s ({})",
                      integrators::toString(sc.method), t, t_next, e.what());
      break;
    }
    if (!std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); })) {
      run.summary.failure = fmt::format("{}: the state became non-finite between t = {} s and {} s",
                                        integrators::toString(sc.method), t, t_next);
      break;
    }
    // The energy the tick ends with: against the reference it held (a step at t_next is the
    // next tick's, like its gain change).
    L_before_tick = ode.energy(t_next, Eigen::Map<const Eigen::VectorXd>(y.data(), n),
                               Eigen::Map<const Eigen::VectorXd>(y.data() + n, n));
    // V's change over the tick with the gains held, and the budget that should account for
    // it (the quadratures' increments).
    if (ode.budgeted()) {
      row.dV_flow = L_before_tick - row.V;
      for (int b = 0; b < kBudgetTerms; ++b) row.budget[b] = y[2 * n + b] - quadratures_before[b];
    }
  }
  run.trace.push_back(row);
  run.trace.seal();
  summarize(sc, nominal.chain(), run, started_above);
  if (!locate_crossings) {  // the crossings at the ticks alone would give a wrong time over the limit
    run.summary.limit_crossings_s.clear();
    run.summary.time_over_limit_s = std::numeric_limits<double>::quiet_NaN();
    run.summary.first_limit_crossing_s.reset();
  }
  run.summary.integrator = integrator->statistics();
  run.summary.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

}  // namespace ecpd::simulation
